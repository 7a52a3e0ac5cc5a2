#include "reactive.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "pairs_triads.h"
#include "sorted_ranges.h"
#include "surge/particle_flags.h"
#include "system_state.h"

namespace surge::detail {
namespace {

std::uint64_t pairKey(std::uint32_t a, std::uint32_t b) {
  return (std::uint64_t{std::min(a, b)} << 32) | std::max(a, b);
}

std::array<std::uint32_t, 3> triadKey(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  std::array<std::uint32_t, 3> key = {a, b, c};
  std::sort(key.begin(), key.end());
  return key;
}

struct Connectivity {
  const SystemState& s;
  bool connectable(std::uint32_t i) const {
    const std::uint32_t f = s.particles.flags[i];
    if (f & kZombieParticle) return false;
    if (f & kConnectableFlags) return true;
    const std::int32_t g = s.particles.group[i];
    return g != kNoGroup && (s.groups[static_cast<std::size_t>(g)].groupFlags & kRigidParticleGroup);
  }
  float strength(std::uint32_t i) const {
    const std::int32_t g = s.particles.group[i];
    return g == kNoGroup ? 1.0f : s.groups[static_cast<std::size_t>(g)].strength;
  }
};

void addPairs(SystemState& s, const Connectivity& link) {
  const ParticleStore& p = s.particles;
  ReactiveScratch& scratch = s.reactive;
  scratch.existingPairs.clear();
  for (std::size_t k = 0; k < s.pairs.size(); ++k) scratch.existingPairs.push_back(pairKey(s.pairs.a[k], s.pairs.b[k]));
  std::sort(scratch.existingPairs.begin(), scratch.existingPairs.end());
  scratch.newPairs.clear();
  for (std::size_t t = 0; t < s.tiles.size(); ++t) {  // Buffers past the tiles are stale.
    const ContactBuffer& contacts = s.tileContacts[t];
    for (std::size_t k = 0; k < contacts.size(); ++k) {
      const std::uint32_t a = contacts.a[k], b = contacts.b[k];
      const std::uint32_t united = p.flags[a] | p.flags[b];
      if (isPaddingContact(a, b) || !(united & kReactiveParticle) || !(united & kPairFlags)) continue;
      if (!link.connectable(a) || !link.connectable(b)) continue;
      const std::uint64_t key = pairKey(a, b);
      if (std::binary_search(scratch.existingPairs.begin(), scratch.existingPairs.end(), key)) continue;
      scratch.newPairs.push_back(key);
    }
  }
  std::sort(scratch.newPairs.begin(), scratch.newPairs.end());
  scratch.newPairs.erase(std::unique(scratch.newPairs.begin(), scratch.newPairs.end()), scratch.newPairs.end());
  for (const std::uint64_t key : scratch.newPairs) {
    const auto a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key);
    const float dx = p.positionX[b] - p.positionX[a], dy = p.positionY[b] - p.positionY[a];
    s.pairs.a.push_back(a);
    s.pairs.b.push_back(b);
    s.pairs.flags.push_back(p.flags[a] | p.flags[b]);
    s.pairs.strength.push_back(std::min(link.strength(a), link.strength(b)));
    s.pairs.restLength.push_back(std::sqrt(dx * dx + dy * dy));
  }
}

void addTriads(SystemState& s, const Connectivity& link) {
  const ParticleStore& p = s.particles;
  ReactiveScratch& scratch = s.reactive;
  const std::size_t n = p.size();
  const float reach = 4.0f * s.substep.diameter;
  // The connectable particles near a connectable reactive one, in index order.
  scratch.near.assign(n, 0);
  scratch.gathered.clear();
  bool anyElastic = false;
  for (const std::uint32_t r : scratch.reactiveIndices) {
    if (!link.connectable(r)) continue;
    const Vec2 lo = {p.positionX[r] - reach, p.positionY[r] - reach}, hi = {p.positionX[r] + reach, p.positionY[r] + reach};
    scratch.ranges.clear();
    sortedRangesInBox(s, lo, hi, scratch.ranges);
    for (const IndexRange range : scratch.ranges) {
      for (std::uint32_t i = range.begin; i < range.end; ++i) {
        if (scratch.near[i] || !link.connectable(i)) continue;
        if (!(p.positionX[i] >= lo.x && p.positionX[i] <= hi.x && p.positionY[i] >= lo.y && p.positionY[i] <= hi.y))
          continue;
        scratch.near[i] = 1;
        scratch.gathered.push_back(i);
        anyElastic = anyElastic || (p.flags[i] & kElasticParticle);
      }
    }
  }
  if (!anyElastic || scratch.gathered.size() < 3) return;
  std::sort(scratch.gathered.begin(), scratch.gathered.end());
  const std::size_t m = scratch.gathered.size();
  scratch.x.resize(m), scratch.y.resize(m), scratch.flags.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    const std::uint32_t i = scratch.gathered[k];
    scratch.x[k] = p.positionX[i], scratch.y[k] = p.positionY[i], scratch.flags[k] = p.flags[i];
  }
  scratch.triads.clear();
  appendElasticTriads(scratch.x.data(), scratch.y.data(), scratch.flags.data(), {0, static_cast<std::uint32_t>(m), 1.0f},
                      kMaxTriadDiameters * s.substep.diameter, scratch.triads);
  std::vector<std::array<std::uint32_t, 3>>& existing = scratch.existingTriads;
  existing.clear();
  for (std::size_t k = 0; k < s.triads.size(); ++k) existing.push_back(triadKey(s.triads.a[k], s.triads.b[k], s.triads.c[k]));
  std::sort(existing.begin(), existing.end());
  const ParticleTriads& made = scratch.triads;
  for (std::size_t k = 0; k < made.size(); ++k) {
    const std::uint32_t a = scratch.gathered[made.a[k]], b = scratch.gathered[made.b[k]], c = scratch.gathered[made.c[k]];
    if (!((p.flags[a] | p.flags[b] | p.flags[c]) & kReactiveParticle)) continue;
    if (std::binary_search(existing.begin(), existing.end(), triadKey(a, b, c))) continue;
    ParticleTriads& t = s.triads;
    t.a.push_back(a), t.b.push_back(b), t.c.push_back(c);
    t.flags.push_back(made.flags[k]);
    t.strength.push_back(std::min({link.strength(a), link.strength(b), link.strength(c)}));
    t.restAX.push_back(made.restAX[k]), t.restAY.push_back(made.restAY[k]);
    t.restBX.push_back(made.restBX[k]), t.restBY.push_back(made.restBY[k]);
    t.restCX.push_back(made.restCX[k]), t.restCY.push_back(made.restCY[k]);
  }
}

}  // namespace

bool updateReactivePairsAndTriads(SystemState& s) {
  ParticleStore& p = s.particles;
  ReactiveScratch& scratch = s.reactive;
  scratch.reactiveIndices.clear();
  for (std::uint32_t i = 0; i < p.size(); ++i)
    if (p.flags[i] & kReactiveParticle) scratch.reactiveIndices.push_back(i);
  if (scratch.reactiveIndices.empty()) return false;
  const Connectivity link{s};
  addPairs(s, link);
  addTriads(s, link);
  ++s.linksAdded;
  for (const std::uint32_t r : scratch.reactiveIndices) p.flags[r] &= ~static_cast<std::uint32_t>(kReactiveParticle);
  return true;
}

}  // namespace surge::detail
