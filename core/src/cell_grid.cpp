#include "cell_grid.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "surge/parallel/parallel_for.h"
#include "kernels/kernel_table.h"

namespace surge::detail {
namespace {

constexpr std::size_t kChunk = 16384;

// No member initialisers: a trivial type keeps many chunk results on reduceChunks' stack.
struct Bounds {
  float minX, minY, maxX, maxY;

  static Bounds empty() {
    constexpr float inf = std::numeric_limits<float>::infinity();
    return {inf, inf, -inf, -inf};
  }
};

float clampCell(float c) { return std::min(std::max(c, -kMaxCellCoordinate), kMaxCellCoordinate); }

}  // namespace

CellGrid computeCellGrid(std::span<const float> x, std::span<const float> y, float cellSize) {
  CellGrid grid;
  grid.inverseCellSize = 1.0f / cellSize;
  if (x.empty()) return grid;
  // min/max are exact, so the result is the same for any chunking; chunks keep it parallel.
  const Bounds bounds = parallel::reduceChunks(
      x.size(), kChunk, Bounds::empty(),
      [&](std::size_t begin, std::size_t end) {
        Bounds b = Bounds::empty();
        for (std::size_t i = begin; i < end; ++i) {
          b.minX = std::min(b.minX, x[i]), b.maxX = std::max(b.maxX, x[i]);
          b.minY = std::min(b.minY, y[i]), b.maxY = std::max(b.maxY, y[i]);
        }
        return b;
      },
      [](Bounds a, Bounds b) {
        return Bounds{std::min(a.minX, b.minX), std::min(a.minY, b.minY), std::max(a.maxX, b.maxX),
                      std::max(a.maxY, b.maxY)};
      });
  const float s = grid.inverseCellSize;
  const float lowest = std::min(std::floor(bounds.minX * s), std::floor(bounds.minY * s));
  const float highest = std::max(std::floor(bounds.maxX * s), std::floor(bounds.maxY * s));
  grid.beyondExtent = lowest < -kMaxCellCoordinate || highest > kMaxCellCoordinate;
  const auto minColumn = static_cast<std::int64_t>(clampCell(std::floor(bounds.minX * s)));
  const auto maxColumn = static_cast<std::int64_t>(clampCell(std::floor(bounds.maxX * s)));
  const auto minRow = static_cast<std::int64_t>(clampCell(std::floor(bounds.minY * s)));
  const auto maxRow = static_cast<std::int64_t>(clampCell(std::floor(bounds.maxY * s)));
  grid.minColumn = static_cast<std::int32_t>(minColumn);
  grid.minRow = static_cast<std::int32_t>(minRow);
  grid.rowStride = static_cast<std::uint64_t>(maxColumn - minColumn + 1) + 2;
  grid.maxKey = static_cast<std::uint64_t>(maxRow - minRow) * grid.rowStride + grid.rowStride - 2;
  grid.keyBits = grid.maxKey == 0 ? 0 : static_cast<int>(std::bit_width(grid.maxKey));
  // Walks look up to key + rowStride + 1, which must stay below the sentinel; narrow keys are
  // computed in int32 lanes, so they must also stay below 2^31.
  grid.narrowKeys = grid.maxKey + 2 * grid.rowStride + 2 < std::uint64_t{0x7FFFFFFFu};
  return grid;
}

std::uint32_t stopParticlesAtGridEdge(float cellSize, std::span<float> x, std::span<float> y, std::span<float> vx,
                                      std::span<float> vy) {
  const float s = 1.0f / cellSize;
  const float edge = kMaxCellCoordinate * cellSize;
  std::uint32_t moved = 0;
  // Rare (a particle thrown across 2^30 diameters), so one plain pass.
  auto stop = [&](float& position, float& velocity) {
    const float cell = std::floor(position * s);
    if (cell >= -kMaxCellCoordinate && cell <= kMaxCellCoordinate) return false;
    position = std::copysign(edge, position);
    if (velocity * position > 0.0f) velocity = 0.0f;
    return true;
  };
  for (std::size_t i = 0; i < x.size(); ++i) {
    const bool movedX = stop(x[i], vx[i]);
    const bool movedY = stop(y[i], vy[i]);
    moved += (movedX || movedY) ? 1u : 0u;
  }
  return moved;
}

std::uint64_t cellKeyOf(const CellGrid& grid, float x, float y) {
  const float s = grid.inverseCellSize;
  const auto column = static_cast<std::int64_t>(clampCell(std::floor(x * s)));
  const auto row = static_cast<std::int64_t>(clampCell(std::floor(y * s)));
  return static_cast<std::uint64_t>(row - grid.minRow) * grid.rowStride +
         static_cast<std::uint64_t>(column - grid.minColumn + 1);
}

bool computeCellKeys(const KernelTable& kernels, const CellGrid& grid, std::span<const float> x,
                     std::span<const float> y, CellKeys& keys) {
  const std::size_t n = x.size();
  keys.order.resize(n);
  std::uint32_t* order = keys.order.data();
  if (grid.narrowKeys) {
    keys.narrow.resize(n + 1);
    keys.narrow[n] = static_cast<std::uint32_t>(keySentinel(grid));
  } else {
    keys.wide.resize(n + 1);
    keys.wide[n] = keySentinel(grid);
  }
  const std::size_t chunks = parallel::chunkCount(n, kChunk);
  // Per-chunk "sorted" flags, combined in chunk order.
  const int sorted = parallel::reduceChunks(
      n, kChunk, 1,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) order[i] = static_cast<std::uint32_t>(i);
        int chunkSorted = 1;
        if (grid.narrowKeys) {
          std::uint32_t* out = keys.narrow.data();
          kernels.narrowCellKeys(grid, x.data(), y.data(), begin, end, out);
          for (std::size_t j = begin + 1; j < end; ++j) chunkSorted &= out[j - 1] <= out[j];
        } else {
          std::uint64_t* out = keys.wide.data();
          for (std::size_t i = begin; i < end; ++i) out[i] = cellKeyOf(grid, x[i], y[i]);
          for (std::size_t j = begin + 1; j < end; ++j) chunkSorted &= out[j - 1] <= out[j];
        }
        return chunkSorted;
      },
      [](int a, int b) { return a & b; });
  if (!sorted) return false;
  // Chunk seams: every chunk's keys exist now.
  for (std::size_t c = 1; c < chunks; ++c) {
    const std::size_t i = c * kChunk;
    const bool ordered = grid.narrowKeys ? keys.narrow[i - 1] <= keys.narrow[i] : keys.wide[i - 1] <= keys.wide[i];
    if (!ordered) return false;
  }
  return true;
}

}  // namespace surge::detail
