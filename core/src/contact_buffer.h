#pragma once
// Particle-particle contacts as SoA arrays. Each tile of the grid owns one buffer, so
// tiles write without sharing; the contact list is the buffers joined in tile order, in
// the batched solve layout described below.

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "aligned_array.h"

namespace surge::detail {

struct WallShares;

struct ContactBuffer {
  AlignedArray<std::uint32_t> a, b;      // Particle indices, a < b.
  AlignedArray<float> weight;            // 1 - d / D.
  AlignedArray<float> normalX, normalY;  // Unit vector from a to b.
  // Solve layout only, and only in scenes with wall particles: one word per batch of
  // kSolveBatch slots, bit s set when slot s's a is a wall particle, bit kSolveBatch + s
  // when its b is (see wallBit); padding has none. The solve needs each side's share of
  // the exchange (wallShares): as bits, a pass reads one word per batch, a 32nd of the
  // memory of two float shares per contact that every momentum-exchanging pass would stream.
  AlignedArray<std::uint32_t> wallBits;
  std::size_t realCount = 0;  // Solve layout: contacts other than padding.
  // Particles whose search hit a bound of contacts.h (kMaxContactsPerParticle).
  std::size_t cappedParticles = 0;

  std::size_t size() const { return a.size(); }
  void clear() {
    a.clear(), b.clear(), weight.clear(), normalX.clear(), normalY.clear(), wallBits.clear();
    realCount = 0, cappedParticles = 0;
  }
  void reserve(std::size_t n) { a.reserve(n), b.reserve(n), weight.reserve(n), normalX.reserve(n), normalY.reserve(n); }
  void reserveWallBits(std::size_t n) { wallBits.reserve(batchCount(n)); }
  static std::size_t batchCount(std::size_t n);

  /// Each side's share of real contact c's exchange (wallSharesOf).
  WallShares wallShares(std::size_t c) const;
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
  std::size_t capacity() const { return a.capacity(); }
};

/// Contacts are solved in batches of kSolveBatch drawn from kSolveBatch segments of the
/// tile's contact list: slot i * kSolveBatch + s holds contact i of segment s. A batch's
/// impulses are computed together from the same velocities, then applied in slot order;
/// batches run one after the other (Gauss-Seidel from batch to batch). Contacts of one
/// batch lie far apart in the tile, so they rarely share a particle: this keeps
/// LiquidFun's in-place damping (a plain sequential sweep is one long dependency chain
/// through shared particles) and lets the kernel run wide. The batch size is
/// fixed, not the SIMD width, so scalar and SIMD builds compute the same thing.
inline constexpr std::size_t kSolveBatch = 16;

/// Unused slots of the last rows are padding contacts with a == b (the tile's first
/// particle, so tiles never share it) and zero weight and normal: they add zero.
inline bool isPaddingContact(std::uint32_t a, std::uint32_t b) { return a == b; }

/// Bit of slot c's a (wallB false) or b (wallB true) in its batch's wall-bits word.
inline std::uint32_t wallBit(std::size_t c, bool wallB) {
  return 1u << (c % kSolveBatch + (wallB ? kSolveBatch : 0));
}

/// Each side's share of a pair's exchange by inverse mass: 1 and 1 between movable
/// particles, 2 for the partner of a wall particle (inverse mass 0) and 0 for the wall.
struct WallShares {
  float a, b;
};

/// The shares of the slot whose wall bits are bit 0 (a) and bit kSolveBatch (b) of
/// `bits`, looked up without a branch (material kernels visit contacts in no pattern a
/// branch predictor could follow; a table is also quicker than int-to-float arithmetic).
inline WallShares wallSharesOf(std::uint32_t bits) {
  static constexpr WallShares kShares[4] = {{1.0f, 1.0f}, {0.0f, 2.0f}, {2.0f, 0.0f}, {0.0f, 0.0f}};
  return kShares[(bits & 1u) | ((bits >> (kSolveBatch - 1)) & 2u)];
}

inline std::size_t ContactBuffer::batchCount(std::size_t n) { return (n + kSolveBatch - 1) / kSolveBatch; }
inline WallShares ContactBuffer::wallShares(std::size_t c) const {
  return wallSharesOf(wallBits[c / kSolveBatch] >> (c % kSolveBatch));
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
