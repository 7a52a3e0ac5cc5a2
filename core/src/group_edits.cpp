// joinGroups and splitGroup: LiquidFun's group surgery on Surge's group records (member
// slots in creation order, each particle's group slot) and its pairs and triads.

#include <algorithm>
#include <numeric>
#include <string>
#include <vector>

#include "close_parts.h"
#include "pairs_triads.h"
#include "surge/particle_system.h"
#include "system_state.h"

namespace surge {
namespace {

using detail::SystemState;

std::uint32_t liveGroup(const SystemState& s, GroupHandle g, const char* where) {
  const std::uint32_t index = s.groupHandles.find(g.slot, g.generation);
  if (index == detail::kNoIndex || !s.groups[index].alive)
    throw Error(ErrorCode::kInvalidHandle, std::string(where) + ": invalid or stale group handle");
  return index;
}

// The members' particle indices, in creation order.
std::vector<std::uint32_t> memberIndices(const SystemState& s, const detail::GroupRecord& g) {
  std::vector<std::uint32_t> indices;
  indices.reserve(g.memberSlots.size());
  for (const std::uint32_t slot : g.memberSlots) indices.push_back(s.particleHandles.find(slot, s.particleHandles.generation(slot)));
  return indices;
}

// The particles of `indices` copied to contiguous arrays, for the range-based makers.
struct Gathered {
  std::vector<float> x, y;
  std::vector<std::uint32_t> flags;
};

Gathered gather(const SystemState& s, const std::vector<std::uint32_t>& indices, auto&& flagsOf) {
  Gathered g;
  for (const std::uint32_t i : indices) {
    g.x.push_back(s.particles.positionX[i]), g.y.push_back(s.particles.positionY[i]);
    g.flags.push_back(flagsOf(i));
  }
  return g;
}

}  // namespace

void ParticleSystem::joinGroups(GroupHandle a, GroupHandle b) {
  SystemState& s = *state_;
  detail::requireBetweenSteps(s, "joinGroups");
  const std::uint32_t ga = liveGroup(s, a, "joinGroups"), gb = liveGroup(s, b, "joinGroups");
  if (ga == gb) throw Error(ErrorCode::kInvalidArgument, "joinGroups: a group cannot join itself");
  detail::GroupRecord& into = s.groups[ga];
  detail::GroupRecord& from = s.groups[gb];
  // Cross pairs and triads first, from the union with a's particles first.
  std::vector<std::uint32_t> indices = memberIndices(s, into);
  const std::size_t firstOfB = indices.size();
  for (const std::uint32_t i : memberIndices(s, from)) indices.push_back(i);
  const Gathered u = gather(s, indices, [&](std::uint32_t i) { return s.particles.flags[i]; });
  const detail::GroupRange range{0, static_cast<std::uint32_t>(indices.size()), std::min(into.strength, from.strength)};
  const float diameter = 2.0f * s.def.radius;
  detail::ParticlePairs pairs;
  detail::ParticleTriads triads;
  // Bounded over the union, the pairs each group has already included: twice createGroup's
  // bound leaves room for a group squeezed since its creation.
  constexpr std::uint32_t kJoinBound = 2 * detail::kMaxPairsPerParticle;
  if (!detail::appendPairs(u.x.data(), u.y.data(), u.flags.data(), range, diameter, detail::kPairFlags, pairs,
                           kJoinBound))
    throw Error(ErrorCode::kInvalidArgument,
                "joinGroups: a particle would be paired (spring or barrier) with more than " +
                    std::to_string(kJoinBound) +
                    " particles of the two groups closer than a diameter; they overlap too densely to join");
  detail::appendElasticTriads(u.x.data(), u.y.data(), u.flags.data(), range, detail::kMaxTriadDiameters * diameter, triads);
  const auto inB = [&](std::uint32_t k) { return k >= firstOfB; };
  ++s.linksAdded;
  s.sleep.wakeUp();  // New springs and triads act from the next step.
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (inB(pairs.a[k]) == inB(pairs.b[k])) continue;  // Within one group: it has them already.
    s.pairs.a.push_back(indices[pairs.a[k]]), s.pairs.b.push_back(indices[pairs.b[k]]);
    s.pairs.flags.push_back(pairs.flags[k]), s.pairs.strength.push_back(pairs.strength[k]);
    s.pairs.restLength.push_back(pairs.restLength[k]);
  }
  for (std::size_t k = 0; k < triads.size(); ++k) {
    const int fromB = int{inB(triads.a[k])} + int{inB(triads.b[k])} + int{inB(triads.c[k])};
    if (fromB == 0 || fromB == 3) continue;
    detail::ParticleTriads& t = s.triads;
    t.a.push_back(indices[triads.a[k]]), t.b.push_back(indices[triads.b[k]]), t.c.push_back(indices[triads.c[k]]);
    t.flags.push_back(triads.flags[k]), t.strength.push_back(triads.strength[k]);
    t.restAX.push_back(triads.restAX[k]), t.restAY.push_back(triads.restAY[k]);
    t.restBX.push_back(triads.restBX[k]), t.restBY.push_back(triads.restBY[k]);
    t.restCX.push_back(triads.restCX[k]), t.restCY.push_back(triads.restCY[k]);
  }
  // b's particles get rest offsets in a's frame, from their current positions.
  const Transform frame{{static_cast<float>(into.frameX), static_cast<float>(into.frameY)},
                        static_cast<float>(into.frameAngle)};
  for (std::size_t k = firstOfB; k < indices.size(); ++k) {
    const std::uint32_t i = indices[k];
    s.particles.group[i] = static_cast<std::int32_t>(ga);
    s.restOffsets[s.particles.slot[i]] = frame.applyInverse({s.particles.positionX[i], s.particles.positionY[i]});
  }
  into.memberSlots.insert(into.memberSlots.end(), from.memberSlots.begin(), from.memberSlots.end());
  into.flags |= from.flags, into.groupFlags |= from.groupFlags;
  into.depthStale = true;
  from.alive = false;
  from.memberSlots.clear();
  s.groupHandles.release(gb);
  --s.liveGroupCount;
}

std::vector<GroupHandle> ParticleSystem::splitGroup(GroupHandle group) {
  SystemState& s = *state_;
  detail::requireBetweenSteps(s, "splitGroup");
  const std::uint32_t g = liveGroup(s, group, "splitGroup");
  const std::vector<std::uint32_t> indices = memberIndices(s, s.groups[g]);
  if (indices.empty()) return {};  // An empty group (kParticleGroupCanBeEmpty) has no parts.
  const bool solid = (s.groups[g].groupFlags & kSolidParticleGroup) != 0;
  // The parts of the members (by position in creation order); a part's root is its earliest.
  const Gathered u = gather(s, indices, [&](std::uint32_t i) {
    return std::uint32_t{solid || (s.particles.flags[i] & detail::kConnectableFlags) != 0};
  });
  const std::vector<std::uint32_t> parent = detail::closeParts(u.x, u.y, u.flags, 2.0f * s.def.radius);
  const auto root = [&](std::uint32_t k) { return parent[k]; };
  std::vector<std::uint32_t> size(indices.size(), 0);
  for (std::uint32_t k = 0; k < indices.size(); ++k) ++size[root(k)];
  std::uint32_t largest = 0;  // Roots are parts' first members: ties go to the earliest.
  for (std::uint32_t k = 0; k < indices.size(); ++k)
    if (root(k) == k && size[k] > size[largest]) largest = k;
  const detail::GroupRecord original = s.groups[g];
  std::vector<GroupHandle> made;
  std::vector<std::int32_t> groupOfRoot(indices.size(), -1);
  groupOfRoot[largest] = static_cast<std::int32_t>(g);
  s.groups[g].memberSlots.clear();
  for (std::uint32_t k = 0; k < indices.size(); ++k) {
    const std::uint32_t r = root(k);
    if (groupOfRoot[r] < 0) {
      const std::uint32_t slot = s.groupHandles.acquire(0);
      if (slot >= s.groups.size()) s.groups.resize(slot + 1);
      s.groupHandles.setIndex(slot, slot);
      detail::GroupRecord& record = s.groups[slot];
      record = detail::GroupRecord{original.flags, original.groupFlags, original.strength, original.userData, {}, true};
      record.depthStale = true;
      ++s.liveGroupCount;
      groupOfRoot[r] = static_cast<std::int32_t>(slot);
      made.push_back({slot, s.groupHandles.generation(slot)});
    }
    detail::GroupRecord& owner = s.groups[static_cast<std::size_t>(groupOfRoot[r])];
    owner.memberSlots.push_back(original.memberSlots[k]);
    s.particles.group[indices[k]] = groupOfRoot[r];
    // A new group's frame is the world's (LiquidFun's): its particles sit where they are.
    if (groupOfRoot[r] != static_cast<std::int32_t>(g))
      s.restOffsets[original.memberSlots[k]] = {s.particles.positionX[indices[k]], s.particles.positionY[indices[k]]};
  }
  s.groups[g].depthStale = true;
  if (!made.empty()) s.sleep.wakeUp();  // Parts of a rigid or solid group move apart from here on.
  return made;
}

}  // namespace surge
