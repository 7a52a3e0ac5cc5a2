#pragma once
// Particle-particle contacts as SoA arrays. Each tile of the grid owns one buffer, so
// tiles write without sharing; the contact list is the buffers joined in tile order, in
// the batched solve layout described below.

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "aligned_array.h"

namespace surge::detail {

struct ContactBuffer {
  AlignedArray<std::uint32_t> a, b;      // Particle indices, a < b.
  AlignedArray<float> weight;            // 1 - d / D.
  AlignedArray<float> normalX, normalY;  // Unit vector from a to b.
  // Solve layout only, and only in scenes with wall particles: each side's share of the
  // pair's exchange by inverse mass (1 and 1, 2 and 0 against a wall, 0 and 0 for two walls).
  AlignedArray<float> shareA, shareB;
  std::size_t realCount = 0;  // Solve layout: contacts other than padding.

  std::size_t size() const { return a.size(); }
  void clear() { a.clear(), b.clear(), weight.clear(), normalX.clear(), normalY.clear(), realCount = 0; }
  void reserve(std::size_t n) { a.reserve(n), b.reserve(n), weight.reserve(n), normalX.reserve(n), normalY.reserve(n); }
  void reserveShares(std::size_t n) { shareA.reserve(n), shareB.reserve(n); }
};

/// One tile's contact search output before batching, in search order (by a, then b):
/// indices, with the top bit set for a wall particle when the scene has walls, and the
/// offset (dx, dy) = position of b - position of a. Scratch of the contact stage.
struct SearchHits {
  AlignedArray<std::uint32_t> a, b;
  AlignedArray<float> dx, dy;

  std::size_t size() const { return a.size(); }
  void clear() { a.clear(), b.clear(), dx.clear(), dy.clear(); }
  void resize(std::size_t n) { a.resize(n), b.resize(n), dx.resize(n), dy.resize(n); }
  void reserve(std::size_t n) { a.reserve(n), b.reserve(n), dx.reserve(n), dy.reserve(n); }
  void reserveExact(std::size_t n) { a.reserveExact(n), b.reserveExact(n), dx.reserveExact(n), dy.reserveExact(n); }
};

/// Contacts are solved in batches of kSolveBatch drawn from kSolveBatch segments of the
/// tile's contact list: slot i * kSolveBatch + s holds contact i of segment s. A batch's
/// impulses are computed together from the same velocities, then applied in slot order;
/// batches run one after the other (Gauss-Seidel from batch to batch). Contacts of one
/// batch lie far apart in the tile, so they rarely share a particle: this keeps
/// LiquidFun's in-place damping (a plain sequential sweep is one long dependency chain
/// through shared particles, ~4x slower) and lets the kernel run wide. The batch size is
/// fixed, not the SIMD width, so scalar and SIMD builds compute the same thing.
inline constexpr std::size_t kSolveBatch = 16;

/// Unused slots of the last rows are padding contacts with a == b (the tile's first
/// particle, so tiles never share it) and zero weight and normal: they add zero.
inline bool isPaddingContact(std::uint32_t a, std::uint32_t b) { return a == b; }

/// A run of whole grid rows: particles [begin, end) in sorted order. Contacts found from a
/// tile's particles touch only that tile and the first row of the next tile, so even tiles
/// never share a particle with each other, nor odd tiles: that is what lets each parity run
/// in parallel with a fixed, thread-count-independent order.
struct Tile {
  std::uint32_t begin = 0;
  std::uint32_t end = 0;
};

}  // namespace surge::detail
