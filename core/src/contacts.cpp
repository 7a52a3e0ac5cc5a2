#include "contacts.h"

#include <algorithm>

#include "surge/simd/wide.h"

namespace surge::detail {
namespace {

template <class Key>
std::uint64_t rowOf(const Key* keys, std::size_t i, std::uint64_t rowStride) {
  return static_cast<std::uint64_t>(keys[i]) / rowStride;
}

template <class Key>
void buildTilesTyped(const Key* keys, std::uint64_t rowStride, std::size_t count, std::uint32_t target,
                     std::vector<Tile>& tiles) {
  tiles.clear();
  std::size_t begin = 0;
  while (begin < count) {
    std::size_t end = std::min(count, begin + target);
    // Extend to the end of the row so a tile holds whole rows.
    if (end < count) {
      const std::uint64_t row = rowOf(keys, end - 1, rowStride);
      while (end < count && rowOf(keys, end, rowStride) == row) ++end;
    }
    tiles.push_back({static_cast<std::uint32_t>(begin), static_cast<std::uint32_t>(end)});
    begin = end;
  }
}

// Tests particle a against candidates [from, to) and emits contacts.
// Appends contacts through raw pointers; capacity is ensured per range (worst case: all hit).
struct ContactWriter {
  ContactBuffer& buffer;
  std::size_t count = 0;
  void ensure(std::size_t extra) {
    if (count + extra <= buffer.a.capacity()) return;
    buffer.a.resize(count), buffer.b.resize(count), buffer.weight.resize(count);
    buffer.normalX.resize(count), buffer.normalY.resize(count);
    buffer.reserve(count + extra);
  }
  void finish() {
    buffer.a.resize(count), buffer.b.resize(count), buffer.weight.resize(count);
    buffer.normalX.resize(count), buffer.normalY.resize(count);
  }
};

template <class Lanes>
inline void testRange(std::uint32_t a, std::uint32_t from, std::uint32_t to, const ContactInputs& in,
                      float diameterSquared, float inverseDiameter, ContactWriter& out, float* weight) {
  if (from >= to) return;
  out.ensure(to - from);
  std::uint32_t* outA = out.buffer.a.data();
  std::uint32_t* outB = out.buffer.b.data();
  float* outWeight = out.buffer.weight.data();
  float* outNormalX = out.buffer.normalX.data();
  float* outNormalY = out.buffer.normalY.data();
  std::size_t n = out.count;
  using F = typename Lanes::F;
  using I = typename Lanes::I;
  constexpr std::size_t W = Lanes::width;
  const F ax = Lanes::splat(in.x[a]);
  const F ay = Lanes::splat(in.y[a]);
  const F limit = Lanes::splat(diameterSquared);
  const I lane = Lanes::laneIndex();
  const I end = Lanes::splatInt(static_cast<std::int32_t>(to));
  alignas(simd::kAlignment) float weights[W], normalsX[W], normalsY[W];
  for (std::uint32_t j0 = from; j0 < to; j0 += W) {
    const F dx = Lanes::loadUnaligned(in.x + j0) - ax;
    const F dy = Lanes::loadUnaligned(in.y + j0) - ay;
    const F d2 = dx * dx + dy * dy;
    const auto inRange = Lanes::lessThan(lane + Lanes::splatInt(static_cast<std::int32_t>(j0)), end);
    std::uint32_t hits = Lanes::bits((d2 < limit) & inRange);
    if (hits == 0) continue;
    const F d = Lanes::sqrt(d2);
    // Coincident particles get a fixed normal (+x) instead of 0/0: finite, equal and opposite.
    const auto separated = d2 > Lanes::splat(0.0f);
    const F inverse = Lanes::splat(1.0f) / Lanes::select(separated, d, Lanes::splat(1.0f));
    Lanes::storeAligned(weights, Lanes::splat(1.0f) - d * Lanes::splat(inverseDiameter));
    Lanes::storeAligned(normalsX, Lanes::select(separated, dx * inverse, Lanes::splat(1.0f)));
    Lanes::storeAligned(normalsY, Lanes::select(separated, dy * inverse, Lanes::splat(0.0f)));
    while (hits != 0) {
      const unsigned k = static_cast<unsigned>(__builtin_ctz(hits));
      hits &= hits - 1;
      const std::uint32_t b = j0 + k;
      outA[n] = a;
      outB[n] = b;
      outWeight[n] = weights[k];
      outNormalX[n] = normalsX[k];
      outNormalY[n] = normalsY[k];
      ++n;
      weight[a] += weights[k];
      weight[b] += weights[k];
    }
  }
  out.count = n;
}

template <class Lanes, class Key>
void findTileContactsTyped(const Key* keys, std::uint64_t rowStride, const ContactInputs& in, Tile tile,
                           ContactBuffer& out, float* weight) {
  out.clear();
  if (tile.begin == tile.end) return;
  ContactWriter writer{out};
  const float diameterSquared = in.diameter * in.diameter;
  const float inverseDiameter = 1.0f / in.diameter;
  std::uint32_t sameEnd = tile.begin + 1;
  std::uint32_t lowerFrom = tile.begin;
  std::uint32_t lowerTo = tile.begin;
  for (std::uint32_t a = tile.begin; a < tile.end; ++a) {
    const std::uint64_t key = keys[a];
    // keys[count] is a sentinel above every key + 2 rowStride, so the walks stop.
    while (keys[sameEnd] <= key + 1) ++sameEnd;
    while (keys[lowerFrom] < key + rowStride - 1) ++lowerFrom;
    if (lowerTo < lowerFrom) lowerTo = lowerFrom;
    while (keys[lowerTo] <= key + rowStride + 1) ++lowerTo;
    if (sameEnd < a + 1) sameEnd = a + 1;
    testRange<Lanes>(a, a + 1, sameEnd, in, diameterSquared, inverseDiameter, writer, weight);
    testRange<Lanes>(a, lowerFrom, lowerTo, in, diameterSquared, inverseDiameter, writer, weight);
  }
  writer.finish();
}

}  // namespace

void buildTiles(const CellGrid& grid, const CellKeys& keys, std::size_t count, std::uint32_t target,
                std::vector<Tile>& tiles) {
  if (grid.narrowKeys) {
    buildTilesTyped(keys.narrow.data(), grid.rowStride, count, target, tiles);
  } else {
    buildTilesTyped(keys.wide.data(), grid.rowStride, count, target, tiles);
  }
}

template <class Lanes>
void findTileContacts(const CellGrid& grid, const CellKeys& keys, std::size_t, const ContactInputs& in, Tile tile,
                      ContactBuffer& out, float* weight) {
  if (grid.narrowKeys) {
    findTileContactsTyped<Lanes>(keys.narrow.data(), grid.rowStride, in, tile, out, weight);
  } else {
    findTileContactsTyped<Lanes>(keys.wide.data(), grid.rowStride, in, tile, out, weight);
  }
}

template void findTileContacts<simd::ScalarLanes>(const CellGrid&, const CellKeys&, std::size_t,
                                                  const ContactInputs&, Tile, ContactBuffer&, float*);
#if SURGE_SIMD
template void findTileContacts<simd::WideLanes>(const CellGrid&, const CellKeys&, std::size_t, const ContactInputs&,
                                                Tile, ContactBuffer&, float*);
#endif

}  // namespace surge::detail
