#pragma once
// Particle-particle contacts as SoA arrays. Each tile of the grid owns one buffer, so
// tiles write without sharing; the contact list is the buffers joined in tile order.

#include <algorithm>
#include <cstddef>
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

/// Visits contacts [0, n) in a fixed interleaved order: the range is cut into
/// kContactStreams equal segments, visited round-robin (c0, c1, c2, c3, c0+1, ...). A
/// Gauss-Seidel sweep in plain order is one long dependency chain through the shared
/// particle of neighbouring contacts; segments far apart touch different particles, so
/// the processor overlaps their chains. The order depends on n only.
inline constexpr std::size_t kContactStreams = 4;

template <class F>
inline void forEachContactInterleaved(std::size_t n, F&& visit) {
  const std::size_t segment = (n + kContactStreams - 1) / kContactStreams;
  std::size_t begin[kContactStreams];
  std::size_t end[kContactStreams];
  for (std::size_t s = 0; s < kContactStreams; ++s) {
    begin[s] = std::min(n, s * segment);
    end[s] = std::min(n, begin[s] + segment);
  }
  // Segments differ in length by at most one, and only the last ones are shorter.
  const std::size_t full = end[kContactStreams - 1] - begin[kContactStreams - 1];
  for (std::size_t i = 0; i < full; ++i)
    for (std::size_t s = 0; s < kContactStreams; ++s) visit(begin[s] + i);
  for (std::size_t i = full; i < segment; ++i)
    for (std::size_t s = 0; s < kContactStreams; ++s)
      if (begin[s] + i < end[s]) visit(begin[s] + i);
}

/// A run of whole grid rows: particles [begin, end) in sorted order. Contacts found from a
/// tile's particles touch only that tile and the first row of the next tile, so even tiles
/// never share a particle with each other, nor odd tiles: that is what lets each parity run
/// in parallel with a fixed, thread-count-independent order.
struct Tile {
  std::uint32_t begin = 0;
  std::uint32_t end = 0;
};

}  // namespace surge::detail
