#pragma once
// Waves of links (elastic triads, springs): an order in which a serial sweep over the links
// can run a vector of them at once and still give its bits.
//
// The serial solve (Gauss-Seidel, LiquidFun's) visits the links in order, each reading and
// changing the velocities of its particles. A link's wave is one more than the latest wave
// of an earlier link sharing a particle with it. So the links of a wave share no particle,
// and running the waves in order, the links of a wave in any order (all at once), each
// particle meets its links in their original order with the same velocities: the same bits
// as the serial sweep. Sorting the links by wave (stably) is such an order too, so the
// serial path and the vector path both run the sorted links.

#include <cstdint>
#include <span>
#include <vector>

#include "aligned_array.h"

namespace surge::detail {

struct LinkWaves {
  std::vector<std::uint32_t> ends;   // End of each wave, in links sorted by wave.
  std::uint64_t builtAt = ~std::uint64_t{0};  // SystemState::linksAdded when built.
  std::size_t builtForCount = 0;     // The link count then (removals shrink it).
  /// Whether the links changed since the waves were built: added (linksAdded moved on) or
  /// removed (the count shrank); reorders rename particles but keep which links share one.
  bool stale(std::uint64_t linksAdded, std::size_t count) const { return builtAt != linksAdded || builtForCount != count; }
  void markBuilt(std::uint64_t linksAdded, std::size_t count) { builtAt = linksAdded, builtForCount = count; }
  AlignedArray<std::uint32_t> order;  // order[j]: the link at j of the wave order.
  // Scratch of the build.
  AlignedArray<std::uint32_t> waveOf, lastWave, selected, columnA, columnB;
  AlignedArray<float> values;  // Of permuteTriads.
};

/// Waves of the links whose k-th particle is columns[k][i] (a link's particles differ, as a
/// triangle's corners and a pair's ends do: a kernel gathers them all before it writes any,
/// where a serial sweep over a link naming one particle twice would read its own write);
/// fills waves.ends and
/// waves.order, the stable sort of the links by wave (order[j] = the link now at j).
/// particleCount bounds every index.
void buildLinkWaves(std::span<const std::span<const std::uint32_t>> columns, std::size_t particleCount,
                    LinkWaves& waves);

}  // namespace surge::detail
