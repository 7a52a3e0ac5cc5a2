#pragma once
// The vector kernel of computeCellKeys (cell_grid.h), defined over a lane set.

#include <cstddef>
#include <cstdint>

#include "../cell_grid.h"
#include "surge/simd/wide.h"

namespace surge::detail {

template <class Lanes>
void computeNarrowCellKeys(const CellGrid& grid, const float* x, const float* y, std::size_t begin, std::size_t end,
                           std::uint32_t* out) {
  using F = typename Lanes::F;
  using I = typename Lanes::I;
  const F scale = Lanes::splat(grid.inverseCellSize);
  const F lo = Lanes::splat(-kMaxCellCoordinate), hi = Lanes::splat(kMaxCellCoordinate);
  // In narrow mode every key and offset fits int32 arithmetic modulo 2^32.
  const I stride = Lanes::splatInt(static_cast<std::int32_t>(grid.rowStride));
  const I rowBase = Lanes::splatInt(grid.minRow);
  const I columnBase = Lanes::splatInt(grid.minColumn - 1);
  std::size_t i = begin;
  alignas(simd::kAlignment) std::int32_t lanes[Lanes::width];
  for (; i + Lanes::width <= end; i += Lanes::width) {
    const F cx = Lanes::min(Lanes::max(Lanes::floor(Lanes::loadUnaligned(x + i) * scale), lo), hi);
    const F cy = Lanes::min(Lanes::max(Lanes::floor(Lanes::loadUnaligned(y + i) * scale), lo), hi);
    const I key = (Lanes::toInt(cy) - rowBase) * stride + (Lanes::toInt(cx) - columnBase);
    Lanes::storeAligned(lanes, key);
    for (std::size_t k = 0; k < Lanes::width; ++k) out[i + k] = static_cast<std::uint32_t>(lanes[k]);
  }
  for (; i < end; ++i) out[i] = static_cast<std::uint32_t>(cellKeyOf(grid, x[i], y[i]));
}

}  // namespace surge::detail
