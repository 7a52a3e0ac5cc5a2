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

#include "kernels/kernel_table.h"
#include "kernels/resort_kernels.h"
#include "surge/parallel/parallel_for.h"

namespace surge::detail {
namespace {

// Pairs of sorted (keys, positions)[0, count) that come before (key, position).
std::size_t countBefore(const std::uint32_t* keys, const std::uint32_t* positions, std::size_t count,
                        std::uint32_t key, std::uint32_t position) {
  std::size_t low = 0, high = count;
  while (low < high) {
    const std::size_t mid = low + (high - low) / 2;
    if (resort_kernels::pairBefore(keys[mid], positions[mid], key, position)) {
      low = mid + 1;
    } else {
      high = mid;
    }
  }
  return low;
}

}  // namespace

bool resortChangedKeys(const KernelTable& kernels, AlignedArray<std::uint32_t>& keys, std::span<const std::uint32_t> previous,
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
    kernels.splitResortChunk(keys.data(), previous.data(), begin, end, s, s.chunks[c]);
  });
  std::size_t movedTotal = 0, stayTotal = 0;
  for (ResortChunk& chunk : s.chunks) {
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
    ResortChunk& chunk = s.chunks[c];
    chunk.movedTo = nextFrom;
    if (chunk.stay != 0) {
      const std::size_t first = c * kResortChunk;
      nextFrom = countBefore(s.movedKeys.data(), s.movedIndices.data(), movedTotal, s.stayKeys[first],
                             s.stayIndices[first]);
    }
    chunk.movedFrom = c == 0 ? 0 : nextFrom;
  }
  parallel::forEachChunk(n, kResortChunk, [&](std::size_t begin, std::size_t, std::size_t c) {
    kernels.mergeResortChunk(begin, s.chunks[c], s, order.data());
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

}  // namespace surge::detail
