#pragma once
// The vector kernels of resortChangedKeys (resort.h), defined over a lane set: each
// works on one chunk of the input.

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>

#include "../resort.h"
#include "surge/simd/wide.h"

namespace surge::detail {
namespace resort_kernels {

// (key, position) order, the stable sort's order.
inline bool pairBefore(std::uint32_t keyA, std::uint32_t positionA, std::uint32_t keyB, std::uint32_t positionB) {
  return keyA < keyB || (keyA == keyB && positionA < positionB);
}

// Lanes compare int32: flipping the top bit maps unsigned order onto signed order.
constexpr std::int32_t kSignFlip = static_cast<std::int32_t>(0x80000000u);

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
      // Named masks: one expression for the lane masks and the scalar path's bools.
      const auto keyBelow = Lanes::lessThan(flipped, below);
      const auto keyEqual = Lanes::lessThan(flipped, belowOrEqual);
      const auto indexBelow = Lanes::lessThan(index, positionLimit);
      take = take & (keyBelow | (keyEqual & indexBelow));
    }
    const auto taken = static_cast<std::size_t>(std::countr_one(Lanes::bits(take)));
    Lanes::storeFirst(outKey, taken, k);
    Lanes::storeFirst(outIndex, taken, index);
    outKey += taken, outIndex += taken, s += taken;
    if (taken < W) break;
  }
  return s;
}

}  // namespace resort_kernels

template <class Lanes>
void splitResortChunk(const std::uint32_t* keys, const std::uint32_t* previous, std::size_t begin, std::size_t end,
                ResortScratch& s, ResortChunk& chunk) {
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

template <class Lanes>
void mergeResortChunk(std::size_t begin, const ResortChunk& chunk, ResortScratch& s, std::uint32_t* order) {
  const auto* stayKey = reinterpret_cast<const std::int32_t*>(s.stayKeys.data() + begin);
  const auto* stayIndex = reinterpret_cast<const std::int32_t*>(s.stayIndices.data() + begin);
  const std::size_t at = chunk.stayBefore + chunk.movedFrom;
  auto* outKey = reinterpret_cast<std::int32_t*>(s.sortedKeys.data() + at);
  auto* outIndex = reinterpret_cast<std::int32_t*>(order + at);
  std::size_t next = 0;
  for (std::size_t m = chunk.movedFrom; m < chunk.movedTo; ++m) {
    const std::uint32_t key = s.movedKeys[m], position = s.movedIndices[m];
    next = resort_kernels::copyRun<Lanes>(stayKey, stayIndex, next, chunk.stay, key, position, false, outKey, outIndex);
    *outKey++ = static_cast<std::int32_t>(key), *outIndex++ = static_cast<std::int32_t>(position);
  }
  resort_kernels::copyRun<Lanes>(stayKey, stayIndex, next, chunk.stay, 0, 0, true, outKey, outIndex);
}


}  // namespace surge::detail
