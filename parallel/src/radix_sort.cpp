#include "surge/parallel/radix_sort.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>

#include "surge/parallel/parallel_for.h"

namespace surge::parallel {
namespace {

constexpr std::size_t kScratchAlignment = 64;  // whole cache lines per buffer start
#ifdef SURGE_RADIX_DIGIT_BITS_OVERRIDE         // lets a benchmark build try other widths
constexpr int kDigitBits = SURGE_RADIX_DIGIT_BITS_OVERRIDE;
#else
constexpr int kDigitBits = RadixSorter::kMaxDigitBits;
#endif
constexpr std::size_t kMaxRadix = std::size_t{1} << kDigitBits;

/// A (key, value) pair packed together so that intermediate passes read and write
/// one stream instead of two.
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
};

/// Scratch arrays: keys and values packed.
template <class Key>
struct PackedArray {
    KeyValue<Key>* pairs;

    Key key(std::size_t i) const { return pairs[i].key; }
    KeyValue<Key> load(std::size_t i) const { return pairs[i]; }
    void store(std::size_t i, KeyValue<Key> pair) const { pairs[i] = pair; }
};

/// One counting-sort pass over the digit (key >> shift) & (2^bits - 1).
struct DigitPass {
    int shift;
    int bits;
};

/// The passes a sort needs; at most 64 one-bit passes exist.
struct PassPlan {
    DigitPass passes[64];
    int count = 0;
};

template <class Key>
constexpr Key lowBitMask(int bits) {
    return bits >= std::numeric_limits<Key>::digits ? ~Key{0} : (Key{1} << bits) - 1;
}

/// Splits the bits that differ between keys into the fewest passes of at most
/// kDigitBits, of nearly equal width (equal widths balance the passes' cost).
/// Bits below the lowest or above the highest varying bit cannot affect the
/// order, and a pass whose digit is the same for every key is dropped.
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
        throw std::invalid_argument("RadixSorter::sort: keyBits " + std::to_string(keyBits) +
                                    " is outside [0, " + std::to_string(maxKeyBits) + "]");
    }
    if (keyCount != valueCount) {
        throw std::invalid_argument("RadixSorter::sort: " + std::to_string(keyCount) + " keys but " +
                                    std::to_string(valueCount) + " values");
    }
    // Digit counts and cursors are 32-bit; values could not index more anyway.
    if (keyCount > std::numeric_limits<std::uint32_t>::max()) {
        throw std::invalid_argument("RadixSorter::sort: more than 2^32 - 1 elements");
    }
}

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

/// OR, AND and order of the masked keys in [begin, end). Branch-free so the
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

/// Counts the digits of [begin, end) into counts[0, radix).
template <class In>
void countDigits(const In& in, std::size_t begin, std::size_t end, DigitPass pass, std::uint32_t* counts) {
    // Four interleaved histograms: runs of equal digits (common in nearly sorted
    // input) would otherwise serialise on the store-to-load latency of one counter.
    constexpr int kLanes = 4;
    const std::size_t radix = std::size_t{1} << pass.bits;
    const std::size_t mask = radix - 1;
    std::uint32_t lanes[kLanes][kMaxRadix];
    for (auto& lane : lanes) std::fill_n(lane, radix, 0u);
    std::size_t i = begin;
    for (; i + kLanes <= end; i += kLanes) {
        for (int lane = 0; lane < kLanes; ++lane) {
            ++lanes[lane][static_cast<std::size_t>(in.key(i + lane) >> pass.shift) & mask];
        }
    }
    for (; i < end; ++i) ++lanes[0][static_cast<std::size_t>(in.key(i) >> pass.shift) & mask];
    for (std::size_t d = 0; d < radix; ++d) {
        counts[d] = lanes[0][d] + lanes[1][d] + lanes[2][d] + lanes[3][d];
    }
}

/// Turns the per-chunk digit counts table[chunk * radix + digit] into each
/// chunk's first write position per digit: all smaller digits come first, then
/// the same digit from earlier chunks. This order is what makes the pass stable.
void countsToCursors(std::uint32_t* table, std::size_t chunks, std::size_t radix) {
    std::uint32_t digitStart[kMaxRadix] = {};
    // Row-wise (chunk-major) sweeps keep memory access sequential.
    for (std::size_t c = 0; c < chunks; ++c) {
        for (std::size_t d = 0; d < radix; ++d) digitStart[d] += table[c * radix + d];
    }
    std::uint32_t running = 0;
    for (std::size_t d = 0; d < radix; ++d) {
        const std::uint32_t total = digitStart[d];
        digitStart[d] = running;
        running += total;
    }
    for (std::size_t c = 0; c < chunks; ++c) {
        for (std::size_t d = 0; d < radix; ++d) {
            const std::uint32_t count = table[c * radix + d];
            table[c * radix + d] = digitStart[d];
            digitStart[d] += count;
        }
    }
}

/// Moves [begin, end) of `in` to its place in `out`, advancing the chunk's cursors.
template <class In, class Out>
void scatterChunk(const In& in, const Out& out, std::size_t begin, std::size_t end, DigitPass pass,
                  std::uint32_t* cursors) {
    const std::size_t mask = (std::size_t{1} << pass.bits) - 1;
    const auto digit = [&](const auto& pair) { return static_cast<std::size_t>(pair.key >> pass.shift) & mask; };
    std::size_t i = begin;
    // Loading four pairs before the first store lets the loads run ahead of the
    // (data-dependent) stores; measured ~8% faster than the plain loop.
    for (; i + 4 <= end; i += 4) {
        const auto a = in.load(i);
        const auto b = in.load(i + 1);
        const auto c = in.load(i + 2);
        const auto d = in.load(i + 3);
        out.store(cursors[digit(a)]++, a);
        out.store(cursors[digit(b)]++, b);
        out.store(cursors[digit(c)]++, c);
        out.store(cursors[digit(d)]++, d);
    }
    for (; i < end; ++i) {
        const auto pair = in.load(i);
        out.store(cursors[digit(pair)]++, pair);
    }
}

/// One stable counting-sort pass from `in` to `out` (which must not overlap).
template <class In, class Out>
void runPass(const In& in, const Out& out, std::size_t n, DigitPass pass, std::uint32_t* table) {
    const std::size_t radix = std::size_t{1} << pass.bits;
    forEachChunk(n, RadixSorter::kChunkSize, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
        countDigits(in, begin, end, pass, table + chunk * radix);
    });
    countsToCursors(table, chunkCount(n, RadixSorter::kChunkSize), radix);
    forEachChunk(n, RadixSorter::kChunkSize, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
        scatterChunk(in, out, begin, end, pass, table + chunk * radix);
    });
}

template <class In, class Out>
void copyAll(const In& in, const Out& out, std::size_t n) {
    forEachChunk(n, RadixSorter::kChunkSize, [&](std::size_t begin, std::size_t end, std::size_t) {
        for (std::size_t i = begin; i < end; ++i) out.store(i, in.load(i));
    });
}

template <class Key>
bool isSortedImpl(std::span<const Key> keys) {
    // Blocks inside a chunk keep the inner loop branch-free (vectorisable) while
    // still stopping soon after a descent is found anywhere.
    constexpr std::size_t kBlock = 2048;
    std::atomic<bool> descentFound{false};
    forEachChunk(keys.size(), RadixSorter::kChunkSize, [&](std::size_t begin, std::size_t end, std::size_t) {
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
        memory_.reset(::operator new(bytes, std::align_val_t{kScratchAlignment}));
        capacity_ = bytes;
    }
    return memory_.get();
}

void RadixSorter::ScratchBlock::Release::operator()(void* memory) const noexcept {
    ::operator delete(memory, std::align_val_t{kScratchAlignment});
}

RadixSorter::RadixSorter() = default;
RadixSorter::~RadixSorter() = default;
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

    // Survey: already sorted? Which bits vary at all?
    const std::size_t chunks = chunkCount(n, kChunkSize);
    if (surveys_.size() < chunks) surveys_.resize(chunks);
    forEachChunk(n, kChunkSize, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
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

    const PassPlan plan = planPasses(anyBits ^ allBits);
    if (digitTable_.size() < chunks * kMaxRadix) digitTable_.resize(chunks * kMaxRadix);
    std::uint32_t* table = digitTable_.data();
    const PackedArray<Key> scratch[2] = {
        {static_cast<Pair*>(pairsA_.reserve(n * sizeof(Pair)))},
        {plan.count >= 3 ? static_cast<Pair*>(pairsB_.reserve(n * sizeof(Pair))) : nullptr},
    };

    // Ping-pong: caller -> A -> B -> A ... -> caller. The first pass packs and the
    // last unpacks, so no separate copy is needed unless there is a single pass.
    const int last = plan.count - 1;
    for (int p = 0; p < plan.count; ++p) {
        const DigitPass pass = plan.passes[p];
        if (p == 0) {
            runPass(caller, scratch[0], n, pass, table);
        } else if (p == last) {
            runPass(scratch[(p - 1) % 2], caller, n, pass, table);
        } else {
            runPass(scratch[(p - 1) % 2], scratch[p % 2], n, pass, table);
        }
    }
    if (plan.count == 1) copyAll(scratch[0], caller, n);
}

bool isSorted(std::span<const std::uint32_t> keys) { return isSortedImpl(keys); }

bool isSorted(std::span<const std::uint64_t> keys) { return isSortedImpl(keys); }

}  // namespace surge::parallel
