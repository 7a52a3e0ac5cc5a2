#include "close_parts.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace surge::detail {
namespace {

constexpr float kMaxCell = 1073741824.0f;  // 2^30: far or non-finite positions share border cells.

std::int64_t cellOf(float v, float inverseCell) {
  float c = std::floor(v * inverseCell);
  if (!(c > -kMaxCell)) c = -kMaxCell;  // Also NaN.
  if (!(c < kMaxCell)) c = kMaxCell;
  return static_cast<std::int64_t>(c);
}

struct Entry {
  std::int64_t column, row;
  std::uint32_t index;
  friend bool operator<(const Entry& a, const Entry& b) {
    if (a.row != b.row) return a.row < b.row;
    if (a.column != b.column) return a.column < b.column;
    return a.index < b.index;
  }
};

}  // namespace

std::vector<std::uint32_t> closeParts(std::span<const float> x, std::span<const float> y,
                                      std::span<const std::uint32_t> connects, float diameter) {
  const std::size_t n = x.size();
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  const auto root = [&](std::uint32_t k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  };
  const auto unite = [&](std::uint32_t a, std::uint32_t b) {
    const std::uint32_t ra = root(a), rb = root(b);
    if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
  };
  if (!(diameter > 0.0f) || !std::isfinite(diameter)) return parent;  // Every point alone.
  const float inverseCell = 2.0f / diameter;
  const float diameterSquared = diameter * diameter;
  std::vector<Entry> cells;
  for (std::uint32_t k = 0; k < n; ++k)
    if (connects[k]) cells.push_back({cellOf(x[k], inverseCell), cellOf(y[k], inverseCell), k});
  std::sort(cells.begin(), cells.end());
  // Runs of one cell: [start[c], start[c + 1]).
  std::vector<std::size_t> start;
  for (std::size_t i = 0; i < cells.size(); ++i)
    if (i == 0 || cells[i].row != cells[i - 1].row || cells[i].column != cells[i - 1].column) start.push_back(i);
  start.push_back(cells.size());
  const std::size_t cellCount = start.size() - 1;
  for (std::size_t c = 0; c < cellCount; ++c)
    for (std::size_t i = start[c] + 1; i < start[c + 1]; ++i) unite(cells[start[c]].index, cells[i].index);
  const auto findCell = [&](std::int64_t column, std::int64_t row) -> std::size_t {
    const Entry probe{column, row, 0};
    const auto it = std::lower_bound(cells.begin(), cells.end(), probe);
    if (it == cells.end() || it->row != row || it->column != column) return cellCount;
    return static_cast<std::size_t>(std::upper_bound(start.begin(), start.end(), std::size_t(it - cells.begin())) -
                                    start.begin()) - 1;
  };
  // Cells up to two apart can hold points closer than D; half the 5 x 5 stencil.
  for (std::size_t c = 0; c < cellCount; ++c) {
    const Entry& here = cells[start[c]];
    for (std::int64_t dy = 0; dy <= 2; ++dy) {
      for (std::int64_t dx = -2; dx <= 2; ++dx) {
        if (dy == 0 && dx <= 0) continue;
        const std::size_t other = findCell(here.column + dx, here.row + dy);
        if (other == cellCount || root(here.index) == root(cells[start[other]].index)) continue;
        bool joined = false;
        for (std::size_t i = start[c]; i < start[c + 1] && !joined; ++i) {
          for (std::size_t j = start[other]; j < start[other + 1] && !joined; ++j) {
            const float ex = x[cells[j].index] - x[cells[i].index], ey = y[cells[j].index] - y[cells[i].index];
            if (ex * ex + ey * ey < diameterSquared) unite(cells[i].index, cells[j].index), joined = true;
          }
        }
      }
    }
  }
  for (std::uint32_t k = 0; k < n; ++k) parent[k] = root(k);
  return parent;
}

}  // namespace surge::detail
