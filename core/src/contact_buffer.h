#pragma once
// Particle-particle contacts as SoA arrays. Each tile of the grid owns one buffer, so
// tiles write without sharing; the contact list is the buffers joined in tile order.

#include <cstdint>

#include "aligned_array.h"

namespace surge::detail {

struct ContactBuffer {
  AlignedArray<std::uint32_t> a, b;    // Particle indices, a < b.
  AlignedArray<float> weight;          // 1 - d / D.
  AlignedArray<float> normalX, normalY;  // Unit vector from a to b.

  std::size_t size() const { return a.size(); }
  void clear() {
    a.clear(), b.clear(), weight.clear(), normalX.clear(), normalY.clear();
  }
  void reserve(std::size_t n) {
    a.reserve(n), b.reserve(n), weight.reserve(n), normalX.reserve(n), normalY.reserve(n);
  }
};

/// A run of whole grid rows: particles [begin, end) in sorted order. Contacts found from a
/// tile's particles touch only that tile and the first row of the next tile, so even tiles
/// never share a particle with each other, nor odd tiles: that is what lets each parity run
/// in parallel with a fixed, thread-count-independent order.
struct Tile {
  std::uint32_t begin = 0;
  std::uint32_t end = 0;
};

}  // namespace surge::detail
