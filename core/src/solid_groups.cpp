#include "solid_groups.h"

#include <algorithm>
#include <limits>

#include "particle_store.h"

namespace surge::detail {
namespace {

// Below this weight from its own group a particle is on the group's surface (LiquidFun's).
constexpr float kSurfaceWeight = 0.8f;

bool inStaleGroup(std::int32_t g, std::span<const std::uint8_t> stale) {
  return g != kNoGroup && static_cast<std::size_t>(g) < stale.size() && stale[static_cast<std::size_t>(g)] != 0;
}

}  // namespace

void computeSolidDepth(std::span<const ContactBuffer> tileContacts, std::span<const std::int32_t> group,
                       std::span<const std::uint8_t> stale, float diameter, std::span<float> depth,
                       DepthScratch& scratch) {
  const std::size_t n = group.size();
  scratch.groupWeight.resize(n);
  scratch.a.clear(), scratch.b.clear(), scratch.step.clear();
  float* groupWeight = scratch.groupWeight.data();
  for (std::size_t i = 0; i < n; ++i) groupWeight[i] = 0.0f;
  // The contacts inside stale groups, in tile order.
  for (const ContactBuffer& c : tileContacts) {
    for (std::size_t k = 0; k < c.size(); ++k) {
      const std::uint32_t a = c.a[k], b = c.b[k];
      if (isPaddingContact(a, b) || group[a] != group[b] || !inStaleGroup(group[a], stale)) continue;
      groupWeight[a] += c.weight[k], groupWeight[b] += c.weight[k];
      scratch.a.push_back(a), scratch.b.push_back(b), scratch.step.push_back(1.0f - c.weight[k]);
    }
  }
  constexpr float kUnreached = std::numeric_limits<float>::max();
  for (std::size_t i = 0; i < n; ++i) {
    if (inStaleGroup(group[i], stale)) depth[i] = groupWeight[i] < kSurfaceWeight ? 0.0f : kUnreached;
  }
  // Bellman-Ford relaxation, sweeping forwards then backwards so fronts travel both ways;
  // it ends when a sweep changes nothing (at most one sweep per particle).
  const std::size_t m = scratch.a.size();
  auto relax = [&](std::size_t k) {
    const std::uint32_t a = scratch.a[k], b = scratch.b[k];
    const float viaB = depth[b] + scratch.step[k], viaA = depth[a] + scratch.step[k];
    bool changed = false;
    if (viaB < depth[a]) depth[a] = viaB, changed = true;
    if (viaA < depth[b]) depth[b] = viaA, changed = true;
    return changed;
  };
  for (std::size_t sweep = 0; sweep < n; ++sweep) {
    bool changed = false;
    if (sweep % 2 == 0) {
      for (std::size_t k = 0; k < m; ++k) changed |= relax(k);
    } else {
      for (std::size_t k = m; k-- > 0;) changed |= relax(k);
    }
    if (!changed) break;
  }
  // A particle cut off from every surface (no contacts) counts as surface.
  for (std::size_t i = 0; i < n; ++i) {
    if (inStaleGroup(group[i], stale)) depth[i] = depth[i] < kUnreached ? depth[i] * diameter : 0.0f;
  }
}

}  // namespace surge::detail
