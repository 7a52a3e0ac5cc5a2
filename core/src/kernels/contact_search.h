#pragma once
// The tiled contact search of contacts.h, defined over a lane set: included by the
// translation units that instantiate it (kernels/kernel_table_of.h, the kernel tests).

#include <algorithm>
#include <limits>

#include "../contacts.h"
#include "surge/particle_flags.h"
#include "surge/simd/interleave.h"
#include "surge/simd/prefetch.h"
#include "surge/simd/sorted_search.h"
#include "surge/simd/wide.h"

namespace surge::detail {
namespace contact_search {

// Appends contacts through raw pointers, kept here rather than read back from the buffer
// after every store. Capacity is ensured per candidate range with one vector width of
// slack, because compressed stores write whole vectors.
struct ContactWriter {
  SearchHits& hits;
  std::size_t count = 0;
  std::int32_t* a = nullptr;
  std::int32_t* b = nullptr;
  float* dx = nullptr;
  float* dy = nullptr;
  explicit ContactWriter(SearchHits& out) : hits(out) { point(); }
  void ensure(std::size_t extra) {
    if (count + extra <= hits.a.capacity()) return;
    hits.resize(count);
    hits.reserve(count + extra);
    point();
  }
  void point() {
    a = reinterpret_cast<std::int32_t*>(hits.a.data()), b = reinterpret_cast<std::int32_t*>(hits.b.data());
    dx = hits.dx.data(), dy = hits.dy.data();
  }
};

// The top bit of a searched contact's index marks a wall particle (indices stay below
// kMaxParticleCount, so a vector's lanes past the last index do not reach that bit either),
// so the finish pass finds the wall shares without gathering flags.
inline constexpr std::int32_t kWallTag = std::numeric_limits<std::int32_t>::min();

// Appends the lanes of `hit` as contacts (a, b, offset). a is the same in every lane, so
// it is stored whole rather than compressed. d^2 is not stored: the finish pass recomputes
// it from the offset, the same bits.
template <class Lanes, class M>
inline void appendHits(ContactWriter& out, M hit, typename Lanes::I a, typename Lanes::I b, typename Lanes::F dx,
                       typename Lanes::F dy) {
  const std::size_t n = out.count;
  Lanes::storeUnaligned(out.a + n, a);
  Lanes::compressStore(out.b + n, hit, b);
  Lanes::compressStore(out.dx + n, hit, dx);
  out.count = n + Lanes::compressStore(out.dy + n, hit, dy);
}

// Whether a is a wall particle, in a scene with wall flags.
inline bool isWall(const ContactInputs& in, std::uint32_t a) {
  return in.wallFlags != nullptr && (in.wallFlags[a] & kWallParticle) != 0;
}

// Index i as the search emits it: with the wall tag if i is a wall particle.
inline std::int32_t taggedIndex(std::uint32_t i, bool wall) { return static_cast<std::int32_t>(i) | (wall ? kWallTag : 0); }

// b with the wall tag where `flags` has the wall bit.
template <class Lanes>
inline typename Lanes::I tagWalls(typename Lanes::I b, typename Lanes::I flags) {
  using I = typename Lanes::I;
  return Lanes::select(Lanes::noBitsSet(flags, static_cast<std::int32_t>(kWallParticle)), b, b | I(kWallTag));
}

// Emits a's contacts among candidates [from, to): b and the offset (dx, dy);
// finishTileContacts turns those into weight and unit normal in a dense pass, so the sparse
// pass does no square root or division. With wall flags, indices carry the wall tag.
template <class Lanes>
inline void emitRange(std::uint32_t a, std::uint32_t from, std::uint32_t to, const ContactInputs& in,
                      float diameterSquared, ContactWriter& out) {
  const auto* flags = reinterpret_cast<const std::int32_t*>(in.wallFlags);
  const bool aIsWall = isWall(in, a);
  const bool skipWalls = in.skipWallPairs && aIsWall;
  using F = typename Lanes::F;
  using I = typename Lanes::I;
  constexpr std::size_t W = Lanes::width;
  if (from >= to) return;
  out.ensure(to - from + W);
  const F ax = Lanes::splat(in.x[a]);
  const F ay = Lanes::splat(in.y[a]);
  const F limit = Lanes::splat(diameterSquared);
  const I lane = Lanes::laneIndex();
  const I first = Lanes::splatInt(taggedIndex(a, aIsWall));
  const I end = Lanes::splatInt(static_cast<std::int32_t>(to));
  for (std::uint32_t j0 = from; j0 < to; j0 += W) {
    const F dx = Lanes::loadUnaligned(in.x + j0) - ax;
    const F dy = Lanes::loadUnaligned(in.y + j0) - ay;
    const F d2 = dx * dx + dy * dy;
    I b = lane + Lanes::splatInt(static_cast<std::int32_t>(j0));
    auto hit = (d2 < limit) & Lanes::lessThan(b, end);
    if (flags != nullptr) {
      const I partnerFlags = Lanes::loadUnaligned(flags + j0);
      // a is a wall: drop wall partners.
      if (skipWalls) hit = hit & Lanes::noBitsSet(partnerFlags, static_cast<std::int32_t>(kWallParticle));
      b = tagWalls<Lanes>(b, partnerFlags);
    }
    appendHits<Lanes>(out, hit, first, b, dx, dy);
  }
}

// The common case of emitRange for a whole cell: when a cell's two candidate ranges fit in
// one vector together, they are loaded once, joined lane by lane ([cellBegin, sameEnd)
// first, then [lowerFrom, lowerTo)), and each particle of the cell takes one pass over
// them, keeping only partners after itself. Emits the same contacts in the same order as
// the two emitRange calls per particle.
template <class Lanes>
inline void emitCell(std::uint32_t cellBegin, std::uint32_t cellEnd, std::uint32_t sameEnd, std::uint32_t lowerFrom,
                     std::uint32_t lowerTo, const ContactInputs& in, float diameterSquared, ContactWriter& out) {
  using F = typename Lanes::F;
  using I = typename Lanes::I;
  constexpr std::size_t W = Lanes::width;
  const auto sameCount = static_cast<std::int32_t>(sameEnd - cellBegin);
  const auto candidateCount = sameCount + static_cast<std::int32_t>(lowerTo - lowerFrom);
  out.ensure((cellEnd - cellBegin) * W + W);
  const I lane = Lanes::laneIndex();
  const auto fromSame = Lanes::lessThan(lane, Lanes::splatInt(sameCount));
  const auto isCandidate = Lanes::lessThan(lane, Lanes::splatInt(candidateCount));
  const I partner = Lanes::select(fromSame, lane + Lanes::splatInt(static_cast<std::int32_t>(cellBegin)),
                                  lane + Lanes::splatInt(static_cast<std::int32_t>(lowerFrom) - sameCount));
  const I pick = Lanes::select(fromSame, lane, lane + Lanes::splatInt(static_cast<std::int32_t>(W) - sameCount));
  const F bx = Lanes::permuteTwo(Lanes::loadUnaligned(in.x + cellBegin), Lanes::loadUnaligned(in.x + lowerFrom), pick);
  const F by = Lanes::permuteTwo(Lanes::loadUnaligned(in.y + cellBegin), Lanes::loadUnaligned(in.y + lowerFrom), pick);
  auto movablePartner = isCandidate;
  I taggedPartner = partner;
  if (in.wallFlags != nullptr) {
    const auto* flags = reinterpret_cast<const std::int32_t*>(in.wallFlags);
    const I partnerFlags =
        Lanes::permuteTwo(Lanes::loadUnaligned(flags + cellBegin), Lanes::loadUnaligned(flags + lowerFrom), pick);
    movablePartner = isCandidate & Lanes::noBitsSet(partnerFlags, static_cast<std::int32_t>(kWallParticle));
    taggedPartner = tagWalls<Lanes>(partner, partnerFlags);
  }
  const F limit = Lanes::splat(diameterSquared);
  for (std::uint32_t a = cellBegin; a < cellEnd; ++a) {
    const F dx = bx - Lanes::splat(in.x[a]);
    const F dy = by - Lanes::splat(in.y[a]);
    const F d2 = dx * dx + dy * dy;
    const I first = Lanes::splatInt(static_cast<std::int32_t>(a));
    const bool aIsWall = isWall(in, a);
    const auto hit = (d2 < limit) & Lanes::lessThan(first, partner) &
                     (aIsWall && in.skipWallPairs ? movablePartner : isCandidate);
    const I taggedFirst = Lanes::splatInt(taggedIndex(a, aIsWall));
    appendHits<Lanes>(out, hit, taggedFirst, taggedPartner, dx, dy);
  }
}

// How far ahead the finish pass prefetches its output, in cache lines (bench/README.md
// gives the distances tried).
inline constexpr std::size_t kWritePrefetch = 8 * simd::kPerCacheLine<float>;

// Weight and unit normal of `count` contacts (a multiple of kSolveBatch, with room) from
// the offset, written to out[0 ..); with `walls`, the wall bits of their batches to
// outWallBits[0 ..), from the wall tag the indices carry, which is stripped here. Padding
// contacts (a == b) get zero weight and normal. Coincident particles get the normal +x
// instead of 0/0. Element-wise arithmetic only, so any width gives the same bits; d^2 is
// computed as the search computed it.
template <class Lanes>
inline void finishContacts(std::size_t count, const std::int32_t* inA, const std::int32_t* inB, const float* inDx,
                           const float* inDy, float inverseDiameter, bool walls, std::uint32_t* outA,
                           std::uint32_t* outB, float* outW, float* outNx, float* outNy, std::uint32_t* outWallBits) {
  using F = typename Lanes::F;
  using I = typename Lanes::I;
  constexpr std::size_t W = Lanes::width;
  const F one = Lanes::splat(1.0f), zero = Lanes::splat(0.0f);
  const F invD = Lanes::splat(inverseDiameter);
  const I index = Lanes::splatInt(std::numeric_limits<std::int32_t>::max());
  for (std::size_t k = 0; k < count; k += W) {
    if (k % simd::kPerCacheLine<float> == 0) {
      // The output was last touched a substep ago and has left this core's cache: without
      // the prefetch, each store that starts a line waits for it. Near a block's end this
      // reaches into the next block's output, which follows in the same arrays.
      const std::size_t ahead = k + kWritePrefetch;
      simd::prefetchForWrite(outA, ahead), simd::prefetchForWrite(outB, ahead), simd::prefetchForWrite(outW, ahead);
      simd::prefetchForWrite(outNx, ahead), simd::prefetchForWrite(outNy, ahead);
    }
    const I taggedA = Lanes::loadAligned(inA + k), taggedB = Lanes::loadAligned(inB + k);
    const I a = taggedA & index, b = taggedB & index;
    const auto real = Lanes::lessThan(a, b);  // Padding has a == b.
    const F dx = Lanes::loadAligned(inDx + k), dy = Lanes::loadAligned(inDy + k);
    const F d2 = dx * dx + dy * dy;
    const F d = Lanes::sqrt(d2);
    const auto separated = d2 > zero;
    const F inverse = one / Lanes::select(separated, d, one);
    Lanes::storeUnaligned(reinterpret_cast<std::int32_t*>(outA) + k, a);
    Lanes::storeUnaligned(reinterpret_cast<std::int32_t*>(outB) + k, b);
    Lanes::storeUnaligned(outW + k, Lanes::select(real, one - d * invD, zero));
    Lanes::storeUnaligned(outNx + k, Lanes::select(real, Lanes::select(separated, dx * inverse, one), zero));
    Lanes::storeUnaligned(outNy + k, Lanes::select(real, Lanes::select(separated, dy * inverse, zero), zero));
    if (walls) {
      // The tag is the sign bit. A batch's word is built from its vectors in lane order.
      const std::size_t slot = k % kSolveBatch;
      const std::uint32_t wallA = Lanes::bits(Lanes::lessThan(taggedA, I(0)));
      const std::uint32_t wallB = Lanes::bits(Lanes::lessThan(taggedB, I(0)));
      const std::uint32_t word = (wallA << slot) | (wallB << (slot + kSolveBatch));
      std::uint32_t& batchBits = outWallBits[k / kSolveBatch];
      batchBits = slot == 0 ? word : batchBits | word;
    }
  }
}

// Turns the search output (tagged indices and offset per contact, in search order) into
// the batched solve layout with weight w = 1 - d/D, unit normal and wall shares: pads it
// to whole rows of kSolveBatch with padding contacts, then takes 16 rows at a time,
// interleaves their kSolveBatch segments (slot i * 16 + s takes contact s * rows + i) into
// a small buffer while in cache, and finishes them from there (the sparse search does no
// square root or division, and each contact is read and written once here).
template <class Lanes>
void finishTileContacts(SearchHits& c, float inverseDiameter, ContactBuffer& out, std::uint32_t paddingIndex,
                        bool walls) {
  static_assert(kSolveBatch == simd::kInterleaveSegments, "the solve layout is a 16-segment interleave");
  constexpr std::size_t kBlockRows = 16, kBlock = kBlockRows * kSolveBatch;
  const std::size_t n = c.size();
  const std::size_t rows = (n + kSolveBatch - 1) / kSolveBatch;
  const std::size_t slots = rows * kSolveBatch;
  c.resize(slots);
  for (std::size_t k = n; k < slots; ++k) {
    c.a[k] = c.b[k] = paddingIndex;
    c.dx[k] = c.dy[k] = 0.0f;
  }
  out.a.resize(slots), out.b.resize(slots), out.weight.resize(slots);
  out.normalX.resize(slots), out.normalY.resize(slots);
  if (walls) {
    out.wallBits.resize(rows);
  } else {
    out.wallBits.clear();
  }
  alignas(simd::kAlignment) std::int32_t blockA[kBlock], blockB[kBlock];
  alignas(simd::kAlignment) float blockDx[kBlock], blockDy[kBlock];
  const auto* inA = reinterpret_cast<const std::int32_t*>(c.a.data());
  const auto* inB = reinterpret_cast<const std::int32_t*>(c.b.data());
  for (std::size_t first = 0; first < rows; first += kBlockRows) {
    const std::size_t count = std::min(kBlockRows, rows - first);
    simd::interleaveBlock(inA, rows, first, count, blockA);
    simd::interleaveBlock(inB, rows, first, count, blockB);
    simd::interleaveBlock(c.dx.data(), rows, first, count, blockDx);
    simd::interleaveBlock(c.dy.data(), rows, first, count, blockDy);
    const std::size_t at = first * kSolveBatch;
    finishContacts<Lanes>(count * kSolveBatch, blockA, blockB, blockDx, blockDy, inverseDiameter, walls,
                          out.a.data() + at, out.b.data() + at, out.weight.data() + at, out.normalX.data() + at,
                          out.normalY.data() + at, walls ? out.wallBits.data() + first : nullptr);
  }
}

template <class Lanes, class Key>
void findTileContactsTyped(const Key* keys, std::uint64_t rowStride, const ContactInputs& in, Tile tile,
                           SearchHits& out, ContactBuffer& solveOut) {
  out.clear();
  solveOut.clear();
  if (tile.begin == tile.end) return;
  const float diameterSquared = in.diameter * in.diameter;
  ContactWriter writer{out};
  // keys[count] is a sentinel above every key + 2 rowStride, so the walks stop. The range
  // ends only move forward within a tile; all particles of a cell share them.
  std::uint32_t sameEnd = tile.begin, lowerFrom = tile.begin, lowerTo = tile.begin;
  std::size_t capped = 0;
  for (std::uint32_t cellBegin = tile.begin; cellBegin < tile.end;) {
    const Key key = keys[cellBegin];
    const auto stride = static_cast<Key>(rowStride);
    const auto cellEnd = static_cast<std::uint32_t>(simd::firstGreater(keys, cellBegin + 1, key));
    sameEnd = static_cast<std::uint32_t>(simd::firstGreater(keys, std::max(sameEnd, cellEnd), key + 1));
    lowerFrom = static_cast<std::uint32_t>(simd::firstGreater(keys, lowerFrom, key + stride - 2));
    lowerTo = static_cast<std::uint32_t>(simd::firstGreater(keys, std::max(lowerTo, lowerFrom), key + stride + 1));
    if (sameEnd - cellBegin + (lowerTo - lowerFrom) <= Lanes::width) {
      emitCell<Lanes>(cellBegin, cellEnd, sameEnd, lowerFrom, lowerTo, in, diameterSquared, writer);
    } else {
      // The bounds of contacts.h: the first candidates of each range, the first contacts.
      const std::uint32_t lowerScanned = std::min(lowerTo, lowerFrom + kMaxCandidatesPerRange);
      for (std::uint32_t a = cellBegin; a < cellEnd; ++a) {
        const std::size_t before = writer.count;
        const std::uint32_t sameScanned = std::min(sameEnd, a + 1 + kMaxCandidatesPerRange);
        emitRange<Lanes>(a, a + 1, sameScanned, in, diameterSquared, writer);
        emitRange<Lanes>(a, lowerFrom, lowerScanned, in, diameterSquared, writer);
        const bool scanCut = sameScanned < sameEnd || lowerScanned < lowerTo;
        const bool tooMany = writer.count - before > kMaxContactsPerParticle;
        if (tooMany) writer.count = before + kMaxContactsPerParticle;
        if (scanCut || tooMany) ++capped;
      }
    }
    cellBegin = cellEnd;
  }
  out.resize(writer.count);
  solveOut.cappedParticles = capped;
  if (writer.count == 0) return;
  finishTileContacts<Lanes>(out, 1.0f / in.diameter, solveOut, tile.begin, in.wallFlags != nullptr);
  solveOut.realCount = writer.count;
}

}  // namespace contact_search

template <class Lanes>
void findTileContacts(const CellGrid& grid, const CellKeys& keys, const ContactInputs& in, Tile tile,
                      SearchHits& scratch, ContactBuffer& out) {
  if (grid.narrowKeys) {
    contact_search::findTileContactsTyped<Lanes>(keys.narrow.data(), grid.rowStride, in, tile, scratch, out);
  } else {
    contact_search::findTileContactsTyped<Lanes>(keys.wide.data(), grid.rowStride, in, tile, scratch, out);
  }
}

}  // namespace surge::detail
