#include "sorted_ranges.h"

#include <algorithm>
#include <cmath>

#include "system_state.h"

namespace surge::detail {

namespace {

// The first of keys[from, count) for which `before` is false (keys sorted, `before` true on a
// prefix): doubling steps from `from`, then a binary search of the last step. A box's row
// ranges lie a row of particles apart and span a few columns, so each search starts where
// the last ended and costs the log of that distance, not of the whole array.
template <class Key, class Before>
const Key* gallop(const Key* keys, std::size_t from, std::size_t count, Before before) {
  std::size_t step = 1, low = from;
  while (low + step < count && before(keys[low + step])) low += step, step *= 2;
  if (low < count && before(keys[low])) {
    return std::partition_point(keys + low + 1, keys + std::min(count, low + step), before);
  }
  return keys + low;
}

template <class Key>
void appendRowRanges(const Key* keys, std::size_t count, const CellGrid& grid, std::int64_t rowLo,
                     std::int64_t rowHi, std::int64_t columnLo, std::int64_t columnHi, std::vector<IndexRange>& out) {
  std::size_t from = 0;
  for (std::int64_t row = rowLo; row <= rowHi; ++row) {
    const auto base = static_cast<std::uint64_t>(row - grid.minRow) * grid.rowStride;
    const auto first = static_cast<Key>(base + static_cast<std::uint64_t>(columnLo - grid.minColumn + 1));
    const auto last = static_cast<Key>(base + static_cast<std::uint64_t>(columnHi - grid.minColumn + 1));
    const Key* begin = gallop(keys, from, count, [first](Key k) { return k < first; });
    const Key* end = gallop(keys, static_cast<std::size_t>(begin - keys), count, [last](Key k) { return k <= last; });
    if (begin != end) out.push_back({static_cast<std::uint32_t>(begin - keys), static_cast<std::uint32_t>(end - keys)});
    from = static_cast<std::size_t>(end - keys);
  }
}

}  // namespace

void sortedRangesInBox(const SystemState& s, Vec2 lo, Vec2 hi, std::vector<IndexRange>& out) {
  const std::size_t count = s.particles.size();
  if (count == 0 || !(lo.x <= hi.x) || !(lo.y <= hi.y)) return;  // Also refuses NaN boxes.
  const CellGrid& g = s.grid;
  const auto cell = [&](float v) {
    return static_cast<std::int64_t>(
        std::clamp(std::floor(v * g.inverseCellSize), -kMaxCellCoordinate, kMaxCellCoordinate));
  };
  const std::int64_t maxRow = g.minRow + static_cast<std::int64_t>(g.maxKey / g.rowStride);
  const std::int64_t maxColumn = g.minColumn + static_cast<std::int64_t>(g.rowStride) - 3;
  const std::int64_t rowLo = std::max<std::int64_t>(cell(lo.y), g.minRow);
  const std::int64_t rowHi = std::min<std::int64_t>(cell(hi.y), maxRow);
  const std::int64_t columnLo = std::max<std::int64_t>(cell(lo.x), g.minColumn);
  const std::int64_t columnHi = std::min<std::int64_t>(cell(hi.x), maxColumn);
  if (rowLo > rowHi || columnLo > columnHi) return;
  if (g.narrowKeys) {
    appendRowRanges(s.keys.narrow.data(), count, g, rowLo, rowHi, columnLo, columnHi, out);
  } else {
    appendRowRanges(s.keys.wide.data(), count, g, rowLo, rowHi, columnLo, columnHi, out);
  }
}

}  // namespace surge::detail
