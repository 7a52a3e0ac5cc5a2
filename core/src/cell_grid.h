#pragma once
// Grid cells of one particle diameter, keyed row-major over the particles' bounding box:
//   key = (row - minRow) * rowStride + (column - minColumn + 1),  rowStride = columns + 2.
// The +1 and +2 keep a cell's left and right neighbours inside the same row, so the three
// cells below a cell (column - 1 .. column + 1 of the next row) are one contiguous key range,
// and so are a cell and its right neighbour. There is no domain limit: keys are 64-bit and
// narrowed to 32 bits only when the box is small enough.

#include <cstdint>
#include <span>

#include "aligned_array.h"

namespace surge::detail {

struct CellGrid {
  float inverseCellSize = 1.0f;
  std::int32_t minRow = 0;
  std::int32_t minColumn = 0;
  std::uint64_t rowStride = 3;
  std::uint64_t maxKey = 0;
  int keyBits = 0;
  bool narrowKeys = true;  // Keys fit uint32 with room for the search sentinel.
  bool beyondExtent = false;  // Some position lies beyond kMaxCellCoordinate cells.
};

/// Cell coordinates are clamped to this magnitude (kGridExtent, surge/limits.h): the step
/// stops particles there (stopParticlesAtGridEdge), so no two far-away particles share a
/// border cell for longer than a substep.
inline constexpr float kMaxCellCoordinate = 1073741824.0f;  // 2^30

/// Keys of all particles, in the width the grid chose, plus a sentinel after the last.
struct CellKeys {
  AlignedArray<std::uint32_t> narrow;
  AlignedArray<std::uint64_t> wide;
  AlignedArray<std::uint32_t> order;  // Sort values: old index of each sorted position.
};

/// Bounding box of the positions -> grid. Deterministic (fixed-chunk reduction).
CellGrid computeCellGrid(std::span<const float> x, std::span<const float> y, float cellSize);

struct KernelTable;

/// Writes every particle's key (narrow or wide as the grid says) and resets `order` to the
/// identity, with the narrow-key kernel of `kernels`. Returns true when the keys are already
/// in non-decreasing order.
bool computeCellKeys(const KernelTable& kernels, const CellGrid& grid, std::span<const float> x,
                     std::span<const float> y, CellKeys& keys);

/// Narrow keys of particles [begin, end) into out[begin, end) (grid.narrowKeys): the vector
/// kernel of computeCellKeys (kernels/cell_keys.h).
template <class Lanes>
void computeNarrowCellKeys(const CellGrid& grid, const float* x, const float* y, std::size_t begin, std::size_t end,
                           std::uint32_t* out);

/// Moves every particle beyond +-kMaxCellCoordinate cells back to that line and stops its
/// motion away from the origin there; returns how many it moved.
std::uint32_t stopParticlesAtGridEdge(float cellSize, std::span<float> x, std::span<float> y, std::span<float> vx,
                                      std::span<float> vy);

/// Key of one position (the reference for the vector kernel).
std::uint64_t cellKeyOf(const CellGrid& grid, float x, float y);

/// The value past the last key, larger than any key + 2 rowStride, so neighbour walks stop.
inline std::uint64_t keySentinel(const CellGrid& grid) {
  return grid.narrowKeys ? std::uint64_t{0xFFFFFFFFu} : ~std::uint64_t{0};
}

}  // namespace surge::detail
