#include "contacts.h"

#include <algorithm>

#include "surge/particle_flags.h"
#include "surge/simd/sorted_search.h"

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
    // Extend to the end of the row so a tile holds whole rows (keys[count] is a sentinel
    // above every key, so the search stops there at the latest).
    if (end < count) {
      const std::uint64_t row = rowOf(keys, end - 1, rowStride);
      const auto lastKeyOfRow = static_cast<Key>((row + 1) * rowStride - 1);
      end = std::min(count, simd::firstGreater(keys, end, lastKeyOfRow));
    }
    tiles.push_back({static_cast<std::uint32_t>(begin), static_cast<std::uint32_t>(end)});
    begin = end;
  }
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


void computeWallBits(ContactBuffer& contacts, const std::uint32_t* flags) {
  const std::size_t n = contacts.size();
  contacts.wallBits.resize(ContactBuffer::batchCount(n));
  std::fill(contacts.wallBits.data(), contacts.wallBits.data() + contacts.wallBits.size(), 0u);
  for (std::size_t c = 0; c < n; ++c) {
    if (isPaddingContact(contacts.a[c], contacts.b[c])) continue;  // As the finish pass: no bits.
    if (flags[contacts.a[c]] & kWallParticle) contacts.wallBits[c / kSolveBatch] |= wallBit(c, false);
    if (flags[contacts.b[c]] & kWallParticle) contacts.wallBits[c / kSolveBatch] |= wallBit(c, true);
  }
}

void accumulateWallPairWeights(const ContactBuffer& contacts, const std::uint32_t* flags, float* weight) {
  const std::size_t n = contacts.size();
  for (std::size_t c = 0; c < n; ++c) {
    const std::uint32_t a = contacts.a[c], b = contacts.b[c];
    if (isPaddingContact(a, b) || !(flags[a] & kWallParticle) || !(flags[b] & kWallParticle)) continue;
    weight[a] += contacts.weight[c];
    weight[b] += contacts.weight[c];
  }
}

void accumulateWeights(const ContactBuffer& contacts, float* weight) {
  const std::size_t n = contacts.size();
  const std::uint32_t* a = contacts.a.data();
  const std::uint32_t* b = contacts.b.data();
  const float* w = contacts.weight.data();
  for (std::size_t c = 0; c < n; ++c) {
    weight[a[c]] += w[c];
    weight[b[c]] += w[c];
  }
}

}  // namespace surge::detail
