#pragma once
// Re-sorting cell keys when most particles stayed in their cell.
//
// After a substep's sort the particles are in key order. A substep later only a few of them
// (about 5% on the 100k water box) are in another cell, so the new keys, read in the current
// particle order, are sorted except at those particles. resortChangedKeys sorts only the
// changed keys and merges them into the unchanged ones, which are already in order: the
// result is exactly the stable sort of all keys (the order of equal keys is the input
// order), so the step's bits do not depend on which sort ran.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "aligned_array.h"
#include "surge/parallel/radix_sort.h"

namespace surge::detail {

struct KernelTable;

/// One chunk of resortChangedKeys' input.
struct ResortChunk {
  std::size_t stay = 0, moved = 0;         // Counts in this chunk of the input.
  std::size_t stayBefore = 0;              // Unchanged keys in the chunks before.
  std::size_t movedFrom = 0, movedTo = 0;  // Changed keys (sorted) merged by this chunk.
};

/// Working memory of resortChangedKeys, reused across calls (grows only).
struct ResortScratch {
  AlignedArray<std::uint32_t> stayKeys, stayIndices;    // Unchanged keys, per chunk of the input.
  AlignedArray<std::uint32_t> movedKeys, movedIndices;  // Changed keys (per chunk, then joined).
  AlignedArray<std::uint32_t> sortedKeys;               // Output, then swapped with the keys.
  std::vector<ResortChunk> chunks;
};

/// Keys per chunk of the scan and the merge: fixed, so the work never depends on the thread
/// count (the result is unique anyway).
inline constexpr std::size_t kResortChunk = 16384;

/// Sorts `keys` (size n + 1, the last a sentinel that is kept) stably by value, writing to
/// order[i] the input position of the key now at i, when keys[i] == previous[i] for all but
/// at most n / maxMovedFraction of the positions and those unchanged keys are in
/// non-decreasing order (as the previous sort left them). Returns false, changing nothing,
/// when more keys changed; the caller then sorts them all. `keys` is swapped with
/// scratch.sortedKeys. previous.size() must be n (or more: only [0, n) is read). The vector
/// work is done by the chunk kernels of `kernels` (below).
bool resortChangedKeys(const KernelTable& kernels, AlignedArray<std::uint32_t>& keys, std::span<const std::uint32_t> previous,
                       std::span<std::uint32_t> order, int keyBits, std::size_t maxMovedFraction,
                       parallel::RadixSorter& sorter, ResortScratch& scratch);

/// Chunk [begin, end) of the split: its unchanged (key, position) pairs to the stay lists
/// and the changed ones to the moved lists, from `begin` on, in input order.
template <class Lanes>
void splitResortChunk(const std::uint32_t* keys, const std::uint32_t* previous, std::size_t begin, std::size_t end,
                      ResortScratch& scratch, ResortChunk& chunk);

/// The merge of one chunk (starting at input position `begin`) into sortedKeys and order.
template <class Lanes>
void mergeResortChunk(std::size_t begin, const ResortChunk& chunk, ResortScratch& scratch,
                      std::uint32_t* order);

}  // namespace surge::detail
