#include "sorted_ranges.h"

#include <algorithm>
#include <cmath>

#include "system_state.h"

namespace surge::detail {

namespace {

template <class Key>
void appendRowRanges(const Key* keys, std::size_t count, const CellGrid& grid, std::int64_t rowLo,
                     std::int64_t rowHi, std::int64_t columnLo, std::int64_t columnHi, std::vector<IndexRange>& out) {
  for (std::int64_t row = rowLo; row <= rowHi; ++row) {
    const auto base = static_cast<std::uint64_t>(row - grid.minRow) * grid.rowStride;
    const auto first = static_cast<Key>(base + static_cast<std::uint64_t>(columnLo - grid.minColumn + 1));
    const auto last = static_cast<Key>(base + static_cast<std::uint64_t>(columnHi - grid.minColumn + 1));
    const Key* begin = std::lower_bound(keys, keys + count, first);
    const Key* end = std::upper_bound(begin, keys + count, last);
    if (begin != end) out.push_back({static_cast<std::uint32_t>(begin - keys), static_cast<std::uint32_t>(end - keys)});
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
