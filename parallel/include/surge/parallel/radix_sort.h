#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace surge::parallel {

/// Stable radix sort of (key, value) pairs, reusing its scratch memory between
/// calls: LSD passes over 8-bit digits, except that large inputs begin with one
/// MSD pass and finish each bucket in cache (see radix_sort.cpp).
///
/// Keys are ordered by their low `keyBits` bits; higher bits are ignored for the
/// order but carried along unchanged (callers normally keep them zero). Equal keys
/// keep their input order. A stable sort has exactly one correct result, and the
/// work is divided by the data (fixed-size chunks, digit buckets), so the output is
/// identical for any thread count. Parallelism is that of the calling TBB arena:
/// call `sort` inside `Executor::run` to choose the thread count.
///
/// Scratch memory grows to the largest size sorted and is then reused, so a call
/// allocates only when its size exceeds every earlier call's (or when a thread of
/// the arena first helps with a large sort: each gets a cache-sized buffer). One
/// sorter must not be used by two threads at once.
class RadixSorter {
 public:
  /// Keys per chunk of parallel work. Fixed, so chunk boundaries (and hence the
  /// work done) never depend on the thread count.
  static constexpr std::size_t kChunkSize = 16384;
  /// Inputs up to this size are insertion-sorted: the passes' fixed costs
  /// (clearing and scanning histograms) would dominate.
  static constexpr std::size_t kInsertionSortLimit = 64;
  /// Widest digit of one pass; key bits are split into as few passes as this
  /// allows, of nearly equal width. (8, not 11: a 2048-way scatter costs more than
  /// the pass it saves.)
  static constexpr int kMaxDigitBits = 8;
  /// From this size on, one MSD pass splits the input into buckets that are then
  /// finished in cache; below it, LSD passes over the whole input. With more than one
  /// thread each LSD pass makes every thread read what the others wrote, while a bucket
  /// stays with one thread. On one thread the bucket path is also the faster in the
  /// particle step, where the scratch is cold (117k keys on the 100k water box), though
  /// LSD passes win up to ~2^19 keys when everything is in cache (radix_sort_bench); the
  /// step is what this is tuned for (bench/README.md). So the strategy depends on the size
  /// only, never on the thread count.
  static constexpr std::size_t kBucketSortMinSize = std::size_t{1} << 15;
  /// From this size on (4 MB of 32-bit pairs, twice this machine's L2 per core) the
  /// caller's arrays are cold when a bucket is written back, so each bucket prefetches
  /// its final place for writing and counts all its lower digits in one read. Smaller
  /// sorts, such as the step's (117k keys), gain nothing from it and count digit by digit
  /// (figures: bench/README.md).
  static constexpr std::size_t kColdBucketsMinSize = std::size_t{1} << 19;
  /// Buckets whose working set (packed pairs, a packed buffer and the final
  /// place) exceeds this many bytes are finished by chunked passes instead.
  static constexpr std::size_t kBucketCacheBytes = std::size_t{512} << 10;

  /// Creates a sorter with no scratch memory yet.
  RadixSorter();
  /// Releases the scratch memory.
  ~RadixSorter();
  /// Takes over the other sorter's scratch memory.
  RadixSorter(RadixSorter&&) noexcept;
  /// Takes over the other sorter's scratch memory.
  RadixSorter& operator=(RadixSorter&&) noexcept;
  RadixSorter(const RadixSorter&) = delete;
  RadixSorter& operator=(const RadixSorter&) = delete;

  /// Sorts `keys` by their low `keyBits` bits, stably, applying the same
  /// permutation to `values`; the result is left in place.
  /// @throws std::invalid_argument if keyBits is outside [0, 32], the spans differ
  ///         in size, or they hold more than 2^32 - 1 elements.
  void sort(std::span<std::uint32_t> keys, std::span<std::uint32_t> values, int keyBits);

  /// As above for 64-bit keys; keyBits must be in [0, 64].
  void sort(std::span<std::uint64_t> keys, std::span<std::uint32_t> values, int keyBits);

  /// Bytes of scratch memory held (it only grows, so sorts after the first allocate nothing).
  std::size_t reservedBytes() const;

 private:
  /// Grow-only block of raw memory; its contents do not survive a growth.
  class ScratchBlock {
   public:
    /// Returns storage for at least `bytes` bytes, allocating only to grow.
    void* reserve(std::size_t bytes);
    std::size_t capacity() const { return capacity_; }

   private:
    struct Release {
      void operator()(void* memory) const noexcept;
    };
    std::unique_ptr<void, Release> memory_;
    std::size_t capacity_ = 0;
  };

  /// What one fixed chunk of keys looked like before sorting.
  struct ChunkSurvey {
    std::uint64_t orBits;   ///< OR of the chunk's masked keys.
    std::uint64_t andBits;  ///< AND of the chunk's masked keys.
    bool sorted;            ///< Non-decreasing, including the step from the previous chunk.
  };

  template <class Key>
  void sortPairs(std::span<Key> keys, std::span<std::uint32_t> values, int keyBits);

  ScratchBlock pairsA_;  // ping-pong buffers of packed (key, value)
  ScratchBlock pairsB_;
  std::vector<std::uint32_t> digitTable_;  // per chunk: digit counts, then write cursors
  std::vector<ChunkSurvey> surveys_;
  std::vector<ScratchBlock> bucketBuffers_;  // one per arena thread, for in-cache buckets
};

/// True if `keys` is non-decreasing. Checked in parallel over fixed chunks, with
/// an early exit once any chunk finds a descent.
bool isSorted(std::span<const std::uint32_t> keys);

/// True if `keys` is non-decreasing (64-bit keys).
bool isSorted(std::span<const std::uint64_t> keys);

}  // namespace surge::parallel
