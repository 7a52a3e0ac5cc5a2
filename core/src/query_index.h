#pragma once
// The grid the queries (queryAABB, queryShape, rayCast) search: the particles' current
// positions keyed by cell (the step's cell grid and keys, a diameter per cell) and sorted as
// a permutation, so a query visits only the rows of cells it overlaps. Built on the first
// query after the positions changed (SystemState::positionsVersion): queries between two
// steps share one build, and the particle arrays are not reordered.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <span>
#include <utility>

#include "cell_grid.h"
#include "surge/math.h"

namespace surge::detail {

struct SystemState;

struct QueryIndex {
  std::uint64_t builtAt = ~std::uint64_t{0};  // The positionsVersion it was built from.
  std::size_t count = 0;                       // Particles indexed.
  CellGrid grid;
  CellKeys keys;        // Narrow or wide keys, sorted; keys.order: the particle of each.
  std::mutex building;  // Queries are const: two threads may ask for the index at once.
};

/// The index of the current positions, built first if they changed since the last build.
const QueryIndex& queryIndex(SystemState& s);

/// Cell coordinate (row or column) of a coordinate, clamped as cellKeyOf clamps, so a
/// particle in a border cell is found from beyond it.
inline std::int64_t queryCell(const QueryIndex& q, double v) {
  const double edge = kMaxCellCoordinate;
  return static_cast<std::int64_t>(std::clamp(std::floor(v * q.grid.inverseCellSize), -edge, edge));
}

/// Calls visit(particle index) for every particle in rows rowLo..rowHi whose column lies in
/// columns(row) (a pair, inclusive), row by row: a superset of what a query wants (callers
/// check positions). When the rows outnumber the particles, every particle instead (a scan
/// is then cheaper). visit returns false to stop early.
template <class Columns, class Visit>
void forEachInRows(const QueryIndex& q, std::int64_t rowLo, std::int64_t rowHi, Columns&& columns, Visit&& visit) {
  if (q.count == 0) return;
  const CellGrid& g = q.grid;
  const std::int64_t lastRow = g.minRow + static_cast<std::int64_t>(g.maxKey / g.rowStride);
  const std::int64_t lastColumn = g.minColumn + static_cast<std::int64_t>(g.rowStride) - 3;
  rowLo = std::max<std::int64_t>(rowLo, g.minRow), rowHi = std::min<std::int64_t>(rowHi, lastRow);
  if (rowLo > rowHi) return;
  const std::uint32_t* order = q.keys.order.data();
  if (static_cast<std::uint64_t>(rowHi - rowLo) >= q.count) {
    for (std::size_t k = 0; k < q.count; ++k)
      if (!visit(order[k])) return;
    return;
  }
  for (std::int64_t row = rowLo; row <= rowHi; ++row) {
    const auto [wantLo, wantHi] = columns(row);
    const std::int64_t columnLo = std::max<std::int64_t>(wantLo, g.minColumn);
    const std::int64_t columnHi = std::min<std::int64_t>(wantHi, lastColumn);
    if (columnLo > columnHi) continue;
    const std::uint64_t base = static_cast<std::uint64_t>(row - g.minRow) * g.rowStride;
    const std::uint64_t first = base + static_cast<std::uint64_t>(columnLo - g.minColumn + 1);
    const std::uint64_t last = base + static_cast<std::uint64_t>(columnHi - g.minColumn + 1);
    auto visitRange = [&](auto keys) {
      const auto begin = std::lower_bound(keys.begin(), keys.end(), first);
      const auto end = std::upper_bound(begin, keys.end(), last);
      for (auto it = begin; it != end; ++it)
        if (!visit(order[it - keys.begin()])) return false;
      return true;
    };
    const bool more = g.narrowKeys ? visitRange(std::span(q.keys.narrow.data(), q.count))
                                   : visitRange(std::span(q.keys.wide.data(), q.count));
    if (!more) return;
  }
}

/// forEachInRows over the cells the box [lower, upper] overlaps.
template <class Visit>
void forEachInBox(const QueryIndex& q, Vec2 lower, Vec2 upper, Visit&& visit) {
  const std::pair columns{queryCell(q, lower.x), queryCell(q, upper.x)};
  forEachInRows(q, queryCell(q, lower.y), queryCell(q, upper.y), [&](std::int64_t) { return columns; }, visit);
}

}  // namespace surge::detail
