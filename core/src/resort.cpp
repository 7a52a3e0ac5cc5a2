#include "resort.h"

// How it works (all passes over fixed chunks of the input, so the work does not depend on
// the thread count):
//  1. Split: each chunk compresses its unchanged (key, position) pairs into its own range of
//     stayKeys/stayIndices and its changed ones into movedKeys/movedIndices, in input order.
//  2. The changed pairs are joined in chunk order and radix-sorted (stable: equal keys keep
//     input order), so both lists are sorted by (key, position), the stable sort's order.
//  3. Merge: chunk c merges its unchanged pairs with the changed ones that sort from its first
//     unchanged pair up to the next chunk's (found by binary search), into its own range of
//     the output. Runs of unchanged pairs are copied a vector at a time.
//  4. The output is checked to be sorted; it always is when the unchanged keys were in order.

#include <algorithm>
#include <bit>
#include <cstring>

#include "surge/parallel/parallel_for.h"
#include "surge/simd/wide.h"

namespace surge::detail {
namespace {

// (key, position) order, the stable sort's order.
inline bool pairBefore(std::uint32_t keyA, std::uint32_t positionA, std::uint32_t keyB, std::uint32_t positionB) {
  return keyA < keyB || (keyA == keyB && positionA < positionB);
}

// Pairs of sorted (keys, positions)[0, count) that come before (key, position).
std::size_t countBefore(const std::uint32_t* keys, const std::uint32_t* positions, std::size_t count,
                        std::uint32_t key, std::uint32_t position) {
  std::size_t low = 0, high = count;
  while (low < high) {
    const std::size_t mid = low + (high - low) / 2;
    if (pairBefore(keys[mid], positions[mid], key, position)) {
      low = mid + 1;
    } else {
      high = mid;
    }
  }
  return low;
}

// Lanes compare int32: flipping the top bit maps unsigned order onto signed order.
constexpr std::int32_t kSignFlip = static_cast<std::int32_t>(0x80000000u);

template <class Lanes>
void splitChunk(const std::uint32_t* keys, const std::uint32_t* previous, std::size_t begin, std::size_t end,
                ResortScratch& s, ResortScratch::Chunk& chunk) {
  using I = typename Lanes::I;
  constexpr std::size_t W = Lanes::width;
  // Compressed stores write whole vectors: at most to begin + (i - begin) + W <= end.
  auto* stayKey = reinterpret_cast<std::int32_t*>(s.stayKeys.data() + begin);
  auto* stayIndex = reinterpret_cast<std::int32_t*>(s.stayIndices.data() + begin);
  auto* movedKey = reinterpret_cast<std::int32_t*>(s.movedKeys.data() + begin);
  auto* movedIndex = reinterpret_cast<std::int32_t*>(s.movedIndices.data() + begin);
  const auto* key = reinterpret_cast<const std::int32_t*>(keys);
  const auto* before = reinterpret_cast<const std::int32_t*>(previous);
  const I lane = Lanes::laneIndex();
  std::size_t stay = 0, moved = 0;
  std::size_t i = begin;
  for (; i + W <= end; i += W) {
    const I k = Lanes::loadUnaligned(key + i);
    const auto same = Lanes::noBitsSet(k ^ Lanes::loadUnaligned(before + i), -1);
    const auto changed = !same;
    const I position = lane + Lanes::splatInt(static_cast<std::int32_t>(i));
    Lanes::compressStore(stayKey + stay, same, k);
    stay += Lanes::compressStore(stayIndex + stay, same, position);
    Lanes::compressStore(movedKey + moved, changed, k);
    moved += Lanes::compressStore(movedIndex + moved, changed, position);
  }
  for (; i < end; ++i) {
    const auto position = static_cast<std::int32_t>(i);
    if (key[i] == before[i]) {
      stayKey[stay] = key[i], stayIndex[stay] = position, ++stay;
    } else {
      movedKey[moved] = key[i], movedIndex[moved] = position, ++moved;
    }
  }
  chunk.stay = stay, chunk.moved = moved;
}

// Copies unchanged pairs [s, count) to out while they come before (key, position) (all of
// them when `all`); returns the new s. The unchanged pairs are sorted, so those that come
// before are a prefix: each vector copies that prefix, and the first short one ends the run.
template <class Lanes>
std::size_t copyRun(const std::int32_t* stayKey, const std::int32_t* stayIndex, std::size_t s, std::size_t count,
                    std::uint32_t key, std::uint32_t position, bool all, std::int32_t*& outKey,
                    std::int32_t*& outIndex) {
  using I = typename Lanes::I;
  constexpr std::size_t W = Lanes::width;
  if constexpr (W == 1) {
    // One key at a time, the plain loop is the fast one: runs are long, so its branch is
    // predicted, where the vector form's bookkeeping costs more than it saves.
    while (s < count && (all || pairBefore(static_cast<std::uint32_t>(stayKey[s]),
                                           static_cast<std::uint32_t>(stayIndex[s]), key, position))) {
      *outKey++ = stayKey[s], *outIndex++ = stayIndex[s], ++s;
    }
    return s;
  }
  const I lane = Lanes::laneIndex();
  const I flip = Lanes::splatInt(kSignFlip);
  // k < key, and k < key + 1 (k <= key; key is below the sentinel 2^32 - 1, so no wrap).
  const I below = Lanes::splatInt(static_cast<std::int32_t>(key) ^ kSignFlip);
  const I belowOrEqual = Lanes::splatInt(static_cast<std::int32_t>(key + 1u) ^ kSignFlip);
  const I positionLimit = Lanes::splatInt(static_cast<std::int32_t>(position));
  while (s < count) {
    const I k = Lanes::loadUnaligned(stayKey + s);
    const I index = Lanes::loadUnaligned(stayIndex + s);
    auto take = Lanes::lessThan(lane, Lanes::splatInt(static_cast<std::int32_t>(std::min(count - s, W))));
    if (!all) {
      const I flipped = k ^ flip;
      take = take & (Lanes::lessThan(flipped, below) |
                     (Lanes::lessThan(flipped, belowOrEqual) & Lanes::lessThan(index, positionLimit)));
    }
    const auto taken = static_cast<std::size_t>(std::countr_one(Lanes::bits(take)));
    Lanes::storeFirst(outKey, taken, k);
    Lanes::storeFirst(outIndex, taken, index);
    outKey += taken, outIndex += taken, s += taken;
    if (taken < W) break;
  }
  return s;
}

template <class Lanes>
void mergeChunk(std::size_t begin, const ResortScratch::Chunk& chunk, ResortScratch& s, std::uint32_t* order) {
  const auto* stayKey = reinterpret_cast<const std::int32_t*>(s.stayKeys.data() + begin);
  const auto* stayIndex = reinterpret_cast<const std::int32_t*>(s.stayIndices.data() + begin);
  const std::size_t at = chunk.stayBefore + chunk.movedFrom;
  auto* outKey = reinterpret_cast<std::int32_t*>(s.sortedKeys.data() + at);
  auto* outIndex = reinterpret_cast<std::int32_t*>(order + at);
  std::size_t next = 0;
  for (std::size_t m = chunk.movedFrom; m < chunk.movedTo; ++m) {
    const std::uint32_t key = s.movedKeys[m], position = s.movedIndices[m];
    next = copyRun<Lanes>(stayKey, stayIndex, next, chunk.stay, key, position, false, outKey, outIndex);
    *outKey++ = static_cast<std::int32_t>(key), *outIndex++ = static_cast<std::int32_t>(position);
  }
  copyRun<Lanes>(stayKey, stayIndex, next, chunk.stay, 0, 0, true, outKey, outIndex);
}

}  // namespace

template <class Lanes>
bool resortChangedKeys(AlignedArray<std::uint32_t>& keys, std::span<const std::uint32_t> previous,
                       std::span<std::uint32_t> order, int keyBits, std::size_t maxMovedFraction,
                       parallel::RadixSorter& sorter, ResortScratch& s) {
  const std::size_t n = order.size();
  if (keys.size() != n + 1 || previous.size() < n || n == 0) return false;
  const std::size_t chunkTotal = parallel::chunkCount(n, kResortChunk);
  s.chunks.resize(chunkTotal);
  for (auto* list : {&s.stayKeys, &s.stayIndices, &s.movedKeys, &s.movedIndices}) list->resize(n);
  s.sortedKeys.resize(n + 1);

  // 1. Split.
  parallel::forEachChunk(n, kResortChunk, [&](std::size_t begin, std::size_t end, std::size_t c) {
    splitChunk<Lanes>(keys.data(), previous.data(), begin, end, s, s.chunks[c]);
  });
  std::size_t movedTotal = 0, stayTotal = 0;
  for (ResortScratch::Chunk& chunk : s.chunks) {
    chunk.stayBefore = stayTotal;
    stayTotal += chunk.stay, movedTotal += chunk.moved;
  }
  if (movedTotal * maxMovedFraction > n) return false;

  // 2. Join the changed pairs in chunk order (each moves to a lower or equal place), sort.
  std::size_t joined = 0;
  for (std::size_t c = 0; c < chunkTotal; ++c) {
    const std::size_t from = c * kResortChunk, count = s.chunks[c].moved;
    std::memmove(s.movedKeys.data() + joined, s.movedKeys.data() + from, count * sizeof(std::uint32_t));
    std::memmove(s.movedIndices.data() + joined, s.movedIndices.data() + from, count * sizeof(std::uint32_t));
    joined += count;
  }
  sorter.sort(std::span(s.movedKeys.data(), movedTotal), std::span(s.movedIndices.data(), movedTotal), keyBits);

  // 3. Which changed pairs each chunk merges: those before the next chunk's first unchanged
  //    pair and not before its own (the first chunk also takes all before its own).
  std::size_t nextFrom = movedTotal;
  for (std::size_t c = chunkTotal; c-- > 0;) {
    ResortScratch::Chunk& chunk = s.chunks[c];
    chunk.movedTo = nextFrom;
    if (chunk.stay != 0) {
      const std::size_t first = c * kResortChunk;
      nextFrom = countBefore(s.movedKeys.data(), s.movedIndices.data(), movedTotal, s.stayKeys[first],
                             s.stayIndices[first]);
    }
    chunk.movedFrom = c == 0 ? 0 : nextFrom;
  }
  parallel::forEachChunk(n, kResortChunk, [&](std::size_t begin, std::size_t, std::size_t c) {
    mergeChunk<Lanes>(begin, s.chunks[c], s, order.data());
  });

  // 4. Sorted output means the unchanged keys were in order, so this is the stable sort.
  if (!parallel::isSorted(std::span<const std::uint32_t>(s.sortedKeys.data(), n))) {
    parallel::forEachChunk(n, kResortChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
      for (std::size_t i = begin; i < end; ++i) order[i] = static_cast<std::uint32_t>(i);
    });
    return false;
  }
  s.sortedKeys[n] = keys[n];  // The sentinel.
  keys.swap(s.sortedKeys);
  return true;
}

template bool resortChangedKeys<simd::ScalarLanes>(AlignedArray<std::uint32_t>&, std::span<const std::uint32_t>,
                                                   std::span<std::uint32_t>, int, std::size_t,
                                                   parallel::RadixSorter&, ResortScratch&);
#if SURGE_SIMD
template bool resortChangedKeys<simd::WideLanes>(AlignedArray<std::uint32_t>&, std::span<const std::uint32_t>,
                                                 std::span<std::uint32_t>, int, std::size_t, parallel::RadixSorter&,
                                                 ResortScratch&);
#endif

}  // namespace surge::detail
