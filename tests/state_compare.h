#pragma once
// Bitwise comparison of the whole state of two particle systems (and of two Box2D worlds'
// bodies), for the determinism tests. Every array is compared with memcmp in index order:
// the order is part of the state (the sort must be deterministic too), and memcmp tells
// +0 from -0 and one NaN from another where == on floats would not.

#include <box2d/b2_body.h>
#include <box2d/b2_world.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "surge/particle_system.h"
#include "system_state.h"
#include "test_access.h"

namespace surge::testing {

/// What the public API does not show of a system's state, as plain spans. The only place
/// this header reaches into the system's internals.
struct InternalState {
  std::span<const float> staticWeight, depth, staticPressure, lifetime;
  std::span<const std::uint32_t> pairFlags, triadFlags;
  std::span<const float> triadRest[6];
  std::vector<std::uint32_t> particleSlots;  // Per handle slot: index, generation (free slots too).
  std::vector<std::uint32_t> groupSlots;     // Per group slot: generation.
  std::vector<std::uint32_t> groupWords;     // Each group record: flags, strength, members ...
  bool staticWeightsValid = false, staticPressureValid = false;
};

inline InternalState internalState(const ParticleSystem& system) {
  const detail::SystemState& s = detail::TestAccess::state(system);
  InternalState out;
  out.staticWeight = s.particles.staticWeight.span();
  out.depth = s.particles.depth.span();
  out.staticPressure = s.particles.staticPressure.span();
  out.lifetime = s.particles.lifetime.span();
  out.pairFlags = s.pairs.flags.span();
  out.triadFlags = s.triads.flags.span();
  const detail::ParticleTriads& t = s.triads;
  const detail::AlignedArray<float>* rest[6] = {&t.restAX, &t.restAY, &t.restBX, &t.restBY, &t.restCX, &t.restCY};
  for (int k = 0; k < 6; ++k) out.triadRest[k] = rest[k]->span();
  for (std::uint32_t slot = 0; slot < s.particleHandles.slotCount(); ++slot) {
    out.particleSlots.push_back(s.particleHandles.indexOf(slot));
    out.particleSlots.push_back(s.particleHandles.generation(slot));
  }
  for (std::uint32_t slot = 0; slot < s.groupHandles.slotCount(); ++slot)
    out.groupSlots.push_back(s.groupHandles.generation(slot));
  for (const detail::GroupRecord& g : s.groups) {
    const std::uint64_t userData = g.userData;
    out.groupWords.insert(
        out.groupWords.end(),
        {g.flags, g.groupFlags, std::bit_cast<std::uint32_t>(g.strength), static_cast<std::uint32_t>(userData),
         static_cast<std::uint32_t>(userData >> 32), std::uint32_t{g.alive}, std::uint32_t{g.depthStale},
         static_cast<std::uint32_t>(g.memberSlots.size())});
    out.groupWords.insert(out.groupWords.end(), g.memberSlots.begin(), g.memberSlots.end());
  }
  // A stale cache holds no state: it is recomputed before use.
  out.staticWeightsValid = s.wallWeights.valid;
  out.staticPressureValid = s.staticPressure.valid;
  return out;
}

/// Collects the first difference between pairs of arrays.
class Differences {
 public:
  template <class T>
  void compare(const char* what, std::span<const T> a, std::span<const T> b) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (!first_.empty()) return;
    if (a.size() != b.size()) {
      first_ = std::string(what) + ": sizes " + std::to_string(a.size()) + " vs " + std::to_string(b.size());
      return;
    }
    if (a.empty() || std::memcmp(a.data(), b.data(), a.size_bytes()) == 0) return;
    std::size_t i = 0;
    while (std::memcmp(&a[i], &b[i], sizeof(T)) == 0) ++i;
    std::ostringstream out;
    out << what << " differs first at index " << i;
    if constexpr (std::is_same_v<T, float>) {
      out << ": " << a[i] << " vs " << b[i] << " (bits 0x" << std::hex << std::bit_cast<std::uint32_t>(a[i]) << " vs 0x"
          << std::bit_cast<std::uint32_t>(b[i]) << ")";
    } else if constexpr (std::is_integral_v<T>) {
      out << ": " << a[i] << " vs " << b[i];
    }
    first_ = out.str();
  }
  template <class T>
  void compare(const char* what, const std::vector<T>& a, const std::vector<T>& b) {
    compare(what, std::span<const T>(a), std::span<const T>(b));
  }
  void compare(const char* what, bool a, bool b) {
    if (first_.empty() && a != b)
      first_ = std::string(what) + ": " + (a ? "true" : "false") + " vs " + (b ? "true" : "false");
  }

  /// Empty while no difference was found.
  const std::string& first() const { return first_; }

 private:
  std::string first_;
};

/// Empty when `a` and `b` hold the same bits in every particle array (positions,
/// velocities, flags, weights, colours, user data, lifetimes, groups, depth, static pressure
/// and wall weights), the same handles (each index's handle, and the whole slot -> index
/// and generation table), groups, pairs and triads, and the same time; else the first
/// difference.
inline std::string firstStateDifference(const ParticleSystem& a, const ParticleSystem& b) {
  Differences d;
  d.compare("positionX", a.positionX(), b.positionX());
  d.compare("positionY", a.positionY(), b.positionY());
  d.compare("velocityX", a.velocityX(), b.velocityX());
  d.compare("velocityY", a.velocityY(), b.velocityY());
  d.compare("flags", a.flags(), b.flags());
  d.compare("weights", a.weights(), b.weights());
  d.compare("colors", a.colors(), b.colors());
  d.compare("userData", a.userData(), b.userData());
  d.compare("groupSlots", a.groupSlots(), b.groupSlots());
  if (!d.first().empty()) return d.first();
  auto handles = [](const ParticleSystem& s) {
    std::vector<ParticleHandle> out(s.particleCount());
    for (std::uint32_t i = 0; i < s.particleCount(); ++i) out[i] = s.handleAt(i);
    return out;
  };
  d.compare("handleAt", handles(a), handles(b));
  const ParticleSystem::PairView pa = a.pairs(), pb = b.pairs();
  d.compare("pairs.a", pa.a, pb.a);
  d.compare("pairs.b", pa.b, pb.b);
  d.compare("pairs.restLength", pa.restLength, pb.restLength);
  d.compare("pairs.strength", pa.strength, pb.strength);
  const ParticleSystem::TriadView ta = a.triads(), tb = b.triads();
  d.compare("triads.a", ta.a, tb.a);
  d.compare("triads.b", ta.b, tb.b);
  d.compare("triads.c", ta.c, tb.c);
  d.compare("triads.strength", ta.strength, tb.strength);
  const double time[2] = {a.time(), b.time()};
  d.compare("time", std::span<const double>(time, 1), std::span<const double>(time + 1, 1));
  const std::uint32_t groups[2] = {a.groupCount(), b.groupCount()};
  d.compare("groupCount", std::span<const std::uint32_t>(groups, 1), std::span<const std::uint32_t>(groups + 1, 1));
  if (!d.first().empty()) return d.first();

  const InternalState ia = internalState(a), ib = internalState(b);
  d.compare("lifetime", ia.lifetime, ib.lifetime);
  d.compare("depth", ia.depth, ib.depth);
  d.compare("staticPressureValid", ia.staticPressureValid, ib.staticPressureValid);
  if (ia.staticPressureValid) d.compare("staticPressure", ia.staticPressure, ib.staticPressure);
  d.compare("staticWeightsValid", ia.staticWeightsValid, ib.staticWeightsValid);
  if (ia.staticWeightsValid) d.compare("staticWeight", ia.staticWeight, ib.staticWeight);
  d.compare("particle handle table (index, generation per slot)", ia.particleSlots, ib.particleSlots);
  d.compare("group handle generations", ia.groupSlots, ib.groupSlots);
  d.compare("group records", ia.groupWords, ib.groupWords);
  d.compare("pairs.flags", ia.pairFlags, ib.pairFlags);
  d.compare("triads.flags", ia.triadFlags, ib.triadFlags);
  static constexpr const char* kRestNames[6] = {"triads.restAX", "triads.restAY", "triads.restBX",
                                                "triads.restBY", "triads.restCX", "triads.restCY"};
  for (int k = 0; k < 6; ++k) d.compare(kRestNames[k], ia.triadRest[k], ib.triadRest[k]);
  return d.first();
}

/// Empty when both worlds' bodies, in list order, have the same bits of position, angle,
/// linear and angular velocity and the same awake state; else the first difference.
inline std::string firstBodyDifference(const b2World& a, const b2World& b) {
  auto fields = [](const b2World& world) {
    std::vector<float> out;
    for (const b2Body* body = world.GetBodyList(); body != nullptr; body = body->GetNext()) {
      out.insert(out.end(),
                 {body->GetPosition().x, body->GetPosition().y, body->GetAngle(), body->GetLinearVelocity().x,
                  body->GetLinearVelocity().y, body->GetAngularVelocity(), body->IsAwake() ? 1.0f : 0.0f});
    }
    return out;
  };
  Differences d;
  d.compare("bodies (x, y, angle, vx, vy, w, awake; 7 per body)", fields(a), fields(b));
  return d.first();
}

}  // namespace surge::testing
