#include "surge/parallel/radix_sort.h"

// How the sort works (all of it stable, so the result is unique):
//
//  1. Survey (parallel, fixed chunks): is the input already sorted, and which key
//     bits vary at all? Sorted input returns untouched; constant bits get no pass.
//  2. The varying bits are split into passes of at most kMaxDigitBits.
//  3. Large inputs: one MSD pass on the top digit (fixed chunks: per-chunk
//     histograms, serial prefix over (digit, chunk), parallel scatter into packed
//     scratch), then each bucket is finished by LSD passes on the lower digits as
//     its own task, while it sits in cache (in sorts from kColdBucketsMinSize keys,
//     one read counts every lower digit, and the bucket's final place is prefetched
//     for writing meanwhile). Buckets too big for cache are finished by the chunked
//     LSD passes instead.
//     Smaller inputs: chunked LSD passes over the whole array.
//
// Work is split by data (fixed chunks, digit buckets), never by thread count, and the
// strategy is chosen by size alone. Large inputs take the MSD pass because chunked LSD
// passes scale badly across threads (each pass reads what the other threads wrote), while
// a bucket finished in cache stays with one thread (figures: bench/README.md).

#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>

#include "surge/parallel/parallel_for.h"
#include "surge/parallel/tsan_sync.h"

namespace surge::parallel {
namespace {

constexpr std::size_t kCacheLineBytes = 64;
constexpr std::size_t kScratchAlignment = kCacheLineBytes;  // buffers start on a cache line
constexpr int kDigitBits = RadixSorter::kMaxDigitBits;
constexpr std::size_t kMaxRadix = std::size_t{1} << kDigitBits;
constexpr std::size_t kChunk = RadixSorter::kChunkSize;
constexpr int kMaxPasses = (64 + kDigitBits - 1) / kDigitBits;  // for 64-bit keys

// ---------------------------------------------------------------------------
// Data views

/// A (key, value) pair packed together, so scratch passes move one stream, not two.
template <class Key>
struct KeyValue {
  Key key;
  std::uint32_t value;
};

/// The caller's arrays: keys and values apart.
template <class Key>
struct SplitArrays {
  Key* keys;
  std::uint32_t* values;

  Key key(std::size_t i) const { return keys[i]; }
  KeyValue<Key> load(std::size_t i) const { return {keys[i], values[i]}; }
  void store(std::size_t i, KeyValue<Key> pair) const {
    keys[i] = pair.key;
    values[i] = pair.value;
  }
  SplitArrays at(std::size_t offset) const { return {keys + offset, values + offset}; }
};

/// Scratch: keys and values packed.
template <class Key>
struct PackedArray {
  KeyValue<Key>* pairs;

  Key key(std::size_t i) const { return pairs[i].key; }
  KeyValue<Key> load(std::size_t i) const { return pairs[i]; }
  void store(std::size_t i, KeyValue<Key> pair) const { pairs[i] = pair; }
  PackedArray at(std::size_t offset) const { return {pairs + offset}; }
};

template <class In, class Out>
void copyRange(const In& in, const Out& out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out.store(i, in.load(i));
}

template <class In, class Out>
void copyAll(const In& in, const Out& out, std::size_t n) {
  forEachChunk(n, kChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
    copyRange(in.at(begin), out.at(begin), end - begin);
  });
}

// ---------------------------------------------------------------------------
// Planning

/// One counting-sort pass over the digit (key >> shift) & (2^bits - 1).
struct DigitPass {
  int shift;
  int bits;

  std::size_t radix() const { return std::size_t{1} << bits; }
  template <class Key>
  std::size_t digit(Key key) const {
    return static_cast<std::size_t>(key >> shift) & (radix() - 1);
  }
};

/// The passes of a sort, least significant first.
struct PassPlan {
  DigitPass passes[kMaxPasses];
  int count = 0;
};

template <class Key>
constexpr Key lowBitMask(int bits) {
  return bits >= std::numeric_limits<Key>::digits ? ~Key{0} : (Key{1} << bits) - 1;
}

/// Splits the bits that differ between keys into the fewest passes of at most
/// kDigitBits, of nearly equal width (which balances their cost). Bits below the
/// lowest or above the highest varying bit cannot affect the order, and a pass
/// whose digit is the same for every key is dropped.
PassPlan planPasses(std::uint64_t varyingBits) {
  PassPlan plan;
  if (varyingBits == 0) return plan;
  const int low = std::countr_zero(varyingBits);
  const int width = std::bit_width(varyingBits) - low;
  const int passCount = (width + kDigitBits - 1) / kDigitBits;
  int shift = low;
  for (int p = 0; p < passCount; ++p) {
    const int bits = width / passCount + (p < width % passCount ? 1 : 0);
    if (((varyingBits >> shift) & lowBitMask<std::uint64_t>(bits)) != 0) {
      plan.passes[plan.count++] = DigitPass{shift, bits};
    }
    shift += bits;
  }
  return plan;
}

void validate(std::size_t keyCount, std::size_t valueCount, int keyBits, int maxKeyBits) {
  if (keyBits < 0 || keyBits > maxKeyBits) {
    throw std::invalid_argument("RadixSorter::sort: keyBits " + std::to_string(keyBits) + " is outside [0, " +
                                std::to_string(maxKeyBits) + "]");
  }
  if (keyCount != valueCount) {
    throw std::invalid_argument("RadixSorter::sort: " + std::to_string(keyCount) + " keys but " +
                                std::to_string(valueCount) + " values");
  }
  // Digit counts and cursors are 32-bit; 32-bit values could not index more anyway.
  if (keyCount > std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("RadixSorter::sort: more than 2^32 - 1 elements");
  }
}

// ---------------------------------------------------------------------------
// Survey

/// OR, AND and order of the masked keys in [begin, end). Branch-free so that the
/// compiler vectorises it: the whole input is read once.
template <class Key>
void surveyChunk(const Key* keys, std::size_t begin, std::size_t end, Key mask, std::uint64_t& orBits,
                 std::uint64_t& andBits, bool& sorted) {
  Key anyBits = keys[begin] & mask;
  Key allBits = anyBits;
  Key descents = 0;
  // Chunks after the first also check the step from the previous chunk.
  for (std::size_t i = begin == 0 ? 1 : begin; i < end; ++i) {
    const Key key = keys[i] & mask;
    anyBits |= key;
    allBits &= key;
    descents |= static_cast<Key>((keys[i - 1] & mask) > key);
  }
  orBits = anyBits;
  andBits = allBits;
  sorted = descents == 0;
}

// ---------------------------------------------------------------------------
// Counting-sort building blocks

/// Stable insertion sort by masked key; beats the radix passes on tiny inputs.
template <class Key>
void insertionSort(SplitArrays<Key> data, std::size_t n, Key mask) {
  for (std::size_t i = 1; i < n; ++i) {
    const KeyValue<Key> moving = data.load(i);
    const Key movingKey = moving.key & mask;
    std::size_t j = i;
    // Strictly greater: equal keys stay behind, which keeps the sort stable.
    for (; j > 0 && (data.keys[j - 1] & mask) > movingKey; --j) data.store(j, data.load(j - 1));
    data.store(j, moving);
  }
}

/// Below this many keys one histogram per digit: clearing and summing extra ones would
/// cost more than they save.
constexpr std::size_t kFewKeys = 2048;

/// Counts the digits of in[0, n) into counts[0, radix).
template <class In>
void countDigits(const In& in, std::size_t n, DigitPass pass, std::uint32_t* counts) {
  const std::size_t radix = pass.radix();
  if (n < kFewKeys) {
    std::fill_n(counts, radix, 0u);
    for (std::size_t i = 0; i < n; ++i) ++counts[pass.digit(in.key(i))];
    return;
  }
  // Four interleaved histograms: runs of equal digits (common in nearly sorted
  // input) would otherwise serialise on the store-to-load latency of one counter.
  constexpr int kLanes = 4;
  std::uint32_t lanes[kLanes][kMaxRadix];
  for (auto& lane : lanes) std::fill_n(lane, radix, 0u);
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    for (int lane = 0; lane < kLanes; ++lane) ++lanes[lane][pass.digit(in.key(i + lane))];
  }
  for (; i < n; ++i) ++lanes[0][pass.digit(in.key(i))];
  for (std::size_t d = 0; d < radix; ++d) counts[d] = lanes[0][d] + lanes[1][d] + lanes[2][d] + lanes[3][d];
}

/// Counts the digits of every pass over in[0, n) in one read: counts[p][0, radix of p).
/// From kFewKeys keys on, two interleaved histograms per pass, for the same reason as in
/// countDigits. Two, not four as there: each key already makes one increment per pass, in
/// as many histograms, and four per pass measured slower (bench/README.md).
template <class In>
void countAllDigits(const In& in, std::size_t n, const DigitPass* passes, int passCount,
                    std::uint32_t (*counts)[kMaxRadix]) {
  if (n < kFewKeys) {
    for (int p = 0; p < passCount; ++p) std::fill_n(counts[p], passes[p].radix(), 0u);
    for (std::size_t i = 0; i < n; ++i) {
      const auto key = in.key(i);
      for (int p = 0; p < passCount; ++p) ++counts[p][passes[p].digit(key)];
    }
    return;
  }
  constexpr int kLanes = 2;
  std::uint32_t lanes[kMaxPasses][kLanes][kMaxRadix];
  for (int p = 0; p < passCount; ++p) {
    for (auto& lane : lanes[p]) std::fill_n(lane, passes[p].radix(), 0u);
  }
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    for (int lane = 0; lane < kLanes; ++lane) {
      const auto key = in.key(i + lane);
      for (int p = 0; p < passCount; ++p) ++lanes[p][lane][passes[p].digit(key)];
    }
  }
  for (; i < n; ++i) {
    const auto key = in.key(i);
    for (int p = 0; p < passCount; ++p) ++lanes[p][0][passes[p].digit(key)];
  }
  for (int p = 0; p < passCount; ++p) {
    for (std::size_t d = 0; d < passes[p].radix(); ++d) counts[p][d] = lanes[p][0][d] + lanes[p][1][d];
  }
}

/// Turns counts into exclusive prefix sums in place; returns the total.
std::uint32_t exclusivePrefix(std::uint32_t* counts, std::size_t radix) {
  std::uint32_t running = 0;
  for (std::size_t d = 0; d < radix; ++d) {
    const std::uint32_t count = counts[d];
    counts[d] = running;
    running += count;
  }
  return running;
}

/// Turns the per-chunk digit counts table[chunk * radix + digit] into each
/// chunk's first write position per digit: all smaller digits come first, then
/// the same digit from earlier chunks. That order is what makes a pass stable.
/// If `digitStarts` is given, it receives where each digit's run begins
/// (radix + 1 entries, the last being the total).
void countsToCursors(std::uint32_t* table, std::size_t chunks, std::size_t radix, std::uint32_t* digitStarts) {
  std::uint32_t next[kMaxRadix] = {};
  // Chunk-major sweeps keep memory access sequential.
  for (std::size_t c = 0; c < chunks; ++c) {
    for (std::size_t d = 0; d < radix; ++d) next[d] += table[c * radix + d];
  }
  const std::uint32_t total = exclusivePrefix(next, radix);
  if (digitStarts != nullptr) {
    std::copy_n(next, radix, digitStarts);
    digitStarts[radix] = total;
  }
  for (std::size_t c = 0; c < chunks; ++c) {
    for (std::size_t d = 0; d < radix; ++d) {
      const std::uint32_t count = table[c * radix + d];
      table[c * radix + d] = next[d];
      next[d] += count;
    }
  }
}

/// Moves in[0, n) to out[cursor of its digit], advancing the cursors.
template <class In, class Out>
void scatter(const In& in, const Out& out, std::size_t n, DigitPass pass, std::uint32_t* cursors) {
  std::size_t i = 0;
  // Loading four pairs before the first store lets the loads run ahead of the
  // data-dependent stores (faster than the plain loop: bench/README.md).
  for (; i + 4 <= n; i += 4) {
    const auto a = in.load(i);
    const auto b = in.load(i + 1);
    const auto c = in.load(i + 2);
    const auto d = in.load(i + 3);
    out.store(cursors[pass.digit(a.key)]++, a);
    out.store(cursors[pass.digit(b.key)]++, b);
    out.store(cursors[pass.digit(c.key)]++, c);
    out.store(cursors[pass.digit(d.key)]++, d);
  }
  for (; i < n; ++i) {
    const auto pair = in.load(i);
    out.store(cursors[pass.digit(pair.key)]++, pair);
  }
}

/// One stable counting-sort pass from in[0, n) to out[0, n) (not overlapping),
/// in parallel over fixed chunks. `table` holds chunkCount(n) * radix entries.
template <class In, class Out>
void chunkedPass(const In& in, const Out& out, std::size_t n, DigitPass pass, std::uint32_t* table,
                 std::uint32_t* digitStarts = nullptr) {
  const std::size_t radix = pass.radix();
  forEachChunk(n, kChunk, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
    countDigits(in.at(begin), end - begin, pass, table + chunk * radix);
  });
  countsToCursors(table, chunkCount(n, kChunk), radix, digitStarts);
  forEachChunk(n, kChunk, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
    scatter(in.at(begin), out, end - begin, pass, table + chunk * radix);
  });
}

/// Chunked LSD passes from packed `source` to the split `destination`, using
/// `other` as the ping-pong partner; source and other are clobbered.
template <class Key>
void chunkedPassesToSplit(PackedArray<Key> source, PackedArray<Key> other, const SplitArrays<Key>& destination,
                          std::size_t n, const DigitPass* passes, int passCount, std::uint32_t* table) {
  for (int p = 0; p < passCount; ++p) {
    if (p == passCount - 1) {
      chunkedPass(source, destination, n, passes[p], table);
    } else {
      chunkedPass(source, other, n, passes[p], table);
      std::swap(source, other);
    }
  }
}

/// Sorts one MSD bucket by the lower digits, serially and in cache. All passes'
/// histograms are counted up front (for one serial range they do not depend on
/// the order the earlier passes leave), so passes whose digit is constant in the
/// bucket are known and skipped; the rest alternate between the packed bucket and
/// a per-thread buffer, the last one writing to the bucket's final place in the
/// caller's arrays.
template <class Key>
void sortBucketInCache(PackedArray<Key> packed, PackedArray<Key> local, const SplitArrays<Key>& destination,
                       std::size_t n, const DigitPass* passes, int passCount, Key mask, bool coldDestination) {
  if (n <= RadixSorter::kInsertionSortLimit) {
    copyRange(packed, destination, n);
    insertionSort(destination, n, mask);
    return;
  }
  std::uint32_t cursors[kMaxPasses][kMaxRadix];
  if (coldDestination) {
    // The last scatter writes into the caller's arrays, cold in a large sort: their
    // lines are requested now and arrive while the digits are counted in one read.
    const auto* keyBytes = reinterpret_cast<const char*>(destination.keys);
    const auto* valueBytes = reinterpret_cast<const char*>(destination.values);
    for (std::size_t offset = 0; offset < n * sizeof(Key); offset += kCacheLineBytes) {
      __builtin_prefetch(keyBytes + offset, 1);
    }
    for (std::size_t offset = 0; offset < n * sizeof(std::uint32_t); offset += kCacheLineBytes) {
      __builtin_prefetch(valueBytes + offset, 1);
    }
    countAllDigits(packed, n, passes, passCount, cursors);
  } else {
    for (int p = 0; p < passCount; ++p) countDigits(packed, n, passes[p], cursors[p]);
  }
  int active[kMaxPasses];
  int activeCount = 0;
  for (int p = 0; p < passCount; ++p) {
    const std::size_t radix = passes[p].radix();
    // A digit shared by the whole bucket shows up as one count equal to n.
    if (std::find(cursors[p], cursors[p] + radix, static_cast<std::uint32_t>(n)) != cursors[p] + radix) continue;
    exclusivePrefix(cursors[p], radix);
    active[activeCount++] = p;
  }
  if (activeCount == 0) {
    copyRange(packed, destination, n);
    return;
  }
  for (int a = 0; a < activeCount; ++a) {
    const int p = active[a];
    if (a == activeCount - 1) {
      scatter(packed, destination, n, passes[p], cursors[p]);
    } else {
      scatter(packed, local, n, passes[p], cursors[p]);
      std::swap(packed, local);
    }
  }
}

template <class Key>
bool isSortedImpl(std::span<const Key> keys) {
  // Blocks inside a chunk keep the inner loop branch-free (vectorisable) while
  // still stopping soon after a descent is found anywhere.
  constexpr std::size_t kBlock = 2048;
  std::atomic<bool> descentFound{false};
  forEachChunk(keys.size(), kChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t block = begin; block < end; block += kBlock) {
      if (descentFound.load(std::memory_order_relaxed)) return;
      const std::size_t blockEnd = std::min(end, block + kBlock);
      unsigned descents = 0;
      for (std::size_t i = block == 0 ? 1 : block; i < blockEnd; ++i) descents |= keys[i - 1] > keys[i];
      if (descents != 0) {
        descentFound.store(true, std::memory_order_relaxed);
        return;
      }
    }
  });
  return !descentFound.load(std::memory_order_relaxed);
}

}  // namespace

void* RadixSorter::ScratchBlock::reserve(std::size_t bytes) {
  if (bytes > capacity_) {
    memory_.reset();  // free first: the old contents are not needed
    capacity_ = 0;
    memory_.reset(::operator new (bytes, std::align_val_t{kScratchAlignment}));
    capacity_ = bytes;
  }
  return memory_.get();
}

void RadixSorter::ScratchBlock::Release::operator()(void* memory) const noexcept {
  ::operator delete (memory, std::align_val_t{kScratchAlignment});
}

RadixSorter::RadixSorter() = default;
RadixSorter::~RadixSorter() = default;

std::size_t RadixSorter::reservedBytes() const {
  std::size_t bytes = pairsA_.capacity() + pairsB_.capacity() + digitTable_.capacity() * sizeof(std::uint32_t) +
                      surveys_.capacity() * sizeof(ChunkSurvey);
  for (const ScratchBlock& block : bucketBuffers_) bytes += block.capacity();
  return bytes;
}
RadixSorter::RadixSorter(RadixSorter&&) noexcept = default;
RadixSorter& RadixSorter::operator=(RadixSorter&&) noexcept = default;

void RadixSorter::sort(std::span<std::uint32_t> keys, std::span<std::uint32_t> values, int keyBits) {
  validate(keys.size(), values.size(), keyBits, 32);
  sortPairs(keys, values, keyBits);
}

void RadixSorter::sort(std::span<std::uint64_t> keys, std::span<std::uint32_t> values, int keyBits) {
  validate(keys.size(), values.size(), keyBits, 64);
  sortPairs(keys, values, keyBits);
}

template <class Key>
void RadixSorter::sortPairs(std::span<Key> keys, std::span<std::uint32_t> values, int keyBits) {
  using Pair = KeyValue<Key>;
  const std::size_t n = keys.size();
  const Key mask = lowBitMask<Key>(keyBits);
  const SplitArrays<Key> caller{keys.data(), values.data()};
  if (n < 2 || keyBits == 0) return;
  if (n <= kInsertionSortLimit) {
    insertionSort(caller, n, mask);
    return;
  }

  // 1. Survey.
  const std::size_t chunks = chunkCount(n, kChunk);
  if (surveys_.size() < chunks) surveys_.resize(chunks);
  forEachChunk(n, kChunk, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
    ChunkSurvey& survey = surveys_[chunk];
    surveyChunk(keys.data(), begin, end, mask, survey.orBits, survey.andBits, survey.sorted);
  });
  std::uint64_t anyBits = 0;
  std::uint64_t allBits = ~std::uint64_t{0};
  bool sorted = true;
  for (std::size_t c = 0; c < chunks; ++c) {
    anyBits |= surveys_[c].orBits;
    allBits &= surveys_[c].andBits;
    sorted = sorted && surveys_[c].sorted;
  }
  if (sorted) return;  // also covers all-equal keys

  // 2. Plan. Not sorted means some bit varies, so there is at least one pass.
  const PassPlan plan = planPasses(anyBits ^ allBits);
  if (digitTable_.size() < chunks * kMaxRadix) digitTable_.resize(chunks * kMaxRadix);
  std::uint32_t* table = digitTable_.data();
  const PackedArray<Key> scratchA{static_cast<Pair*>(pairsA_.reserve(n * sizeof(Pair)))};
  const auto scratchB = [&] { return PackedArray<Key>{static_cast<Pair*>(pairsB_.reserve(n * sizeof(Pair)))}; };

  // 3a. Small inputs and single passes: chunked LSD.
  if (n < kBucketSortMinSize || plan.count == 1) {
    chunkedPass(caller, scratchA, n, plan.passes[0], table);
    if (plan.count == 1) {
      copyAll(scratchA, caller, n);
    } else {
      chunkedPassesToSplit(scratchA, scratchB(), caller, n, plan.passes + 1, plan.count - 1, table);
    }
    return;
  }

  // 3b. Large inputs: MSD pass on the top digit, then each bucket by itself.
  const DigitPass top = plan.passes[plan.count - 1];
  const std::size_t bucketCount = top.radix();
  std::uint32_t bucketStarts[kMaxRadix + 1];
  chunkedPass(caller, scratchA, n, top, table, bucketStarts);
  const std::size_t cacheLimit = kBucketCacheBytes / (2 * sizeof(Pair) + sizeof(Key) + sizeof(std::uint32_t));
  const auto bucketSize = [&](std::size_t b) { return std::size_t{bucketStarts[b + 1]} - bucketStarts[b]; };
  // One cache-sized buffer per thread of the arena; a bucket task never waits
  // on other tasks, so no two buckets on one thread use the buffer at once.
  const auto slots = static_cast<std::size_t>(tbb::this_task_arena::max_concurrency());
  if (bucketBuffers_.size() < slots) bucketBuffers_.resize(slots);
  forEachTask(bucketCount, [&](std::size_t b) {
    if (bucketSize(b) > cacheLimit) return;  // done below
    const auto slot = static_cast<std::size_t>(tbb::this_task_arena::current_thread_index());
    const TsanSlotScratch slotScratch(&bucketBuffers_[slot]);
    const PackedArray<Key> local{static_cast<Pair*>(bucketBuffers_[slot].reserve(cacheLimit * sizeof(Pair)))};
    sortBucketInCache(scratchA.at(bucketStarts[b]), local, caller.at(bucketStarts[b]), bucketSize(b), plan.passes,
                      plan.count - 1, mask, n >= kColdBucketsMinSize);
  });
  // Skewed keys can leave buckets too big for cache; they get the chunked LSD
  // passes, one bucket at a time, each in parallel.
  for (std::size_t b = 0; b < bucketCount; ++b) {
    if (bucketSize(b) <= cacheLimit) continue;
    chunkedPassesToSplit(scratchA.at(bucketStarts[b]), scratchB().at(bucketStarts[b]), caller.at(bucketStarts[b]),
                         bucketSize(b), plan.passes, plan.count - 1, table);
  }
}

bool isSorted(std::span<const std::uint32_t> keys) { return isSortedImpl(keys); }

bool isSorted(std::span<const std::uint64_t> keys) { return isSortedImpl(keys); }

}  // namespace surge::parallel
