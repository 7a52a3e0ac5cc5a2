#pragma once
// The connected parts of a point set under "closer than a diameter" (splitGroup's parts),
// without listing the pairs: a pile of n points on one spot would have n^2 / 2 of them.

#include <cstdint>
#include <span>
#include <vector>

namespace surge::detail {

/// For each point, the first (lowest) index of its part: points k with connects[k] != 0 are
/// joined when closer than `diameter` (d^2 < D^2 in float), directly or through others;
/// every other point is a part of its own. Cells of half a diameter: a cell's points are all
/// closer than D (its diagonal is 0.71 D) and join at once, and two cells stop testing their
/// points at the first pair that joins them, so a pile costs O(n log n).
std::vector<std::uint32_t> closeParts(std::span<const float> x, std::span<const float> y,
                                      std::span<const std::uint32_t> connects, float diameter);

}  // namespace surge::detail
