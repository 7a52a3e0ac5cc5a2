// RadixSorter checked against std::stable_sort of the same pairs: the stable order
// is unique, so the results must match exactly — values included, which are the
// identity permutation and so expose any loss of stability.

#include "surge/parallel/radix_sort.h"

#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "surge/parallel/executor.h"

namespace {

using surge::parallel::Executor;
using surge::parallel::isSorted;
using surge::parallel::RadixSorter;

template <class Key>
struct Pairs {
  std::vector<Key> keys;
  std::vector<std::uint32_t> values;

  bool operator==(const Pairs&) const = default;
};

template <class Key>
Key keyMask(int keyBits) {
  return keyBits >= static_cast<int>(sizeof(Key) * 8) ? ~Key{0} : (Key{1} << keyBits) - 1;
}

enum class Shape { Random, Sorted, Reverse, NearlySorted, AllEqual, FewDistinct };

std::string shapeName(Shape shape) {
  switch (shape) {
    case Shape::Random:
      return "random";
    case Shape::Sorted:
      return "sorted";
    case Shape::Reverse:
      return "reverse";
    case Shape::NearlySorted:
      return "nearlySorted";
    case Shape::AllEqual:
      return "allEqual";
    case Shape::FewDistinct:
      return "fewDistinct";
  }
  return "?";
}

/// n keys below 2^keyBits in the given shape; values 0, 1, 2, ...
template <class Key>
Pairs<Key> makePairs(std::size_t n, int keyBits, Shape shape, std::uint64_t seed = 7) {
  std::mt19937_64 rng(seed);
  const Key mask = keyMask<Key>(keyBits);
  Pairs<Key> p;
  p.keys.resize(n);
  for (auto& k : p.keys) k = static_cast<Key>(rng()) & mask;
  switch (shape) {
    case Shape::Random:
      break;
    case Shape::Sorted:
      std::sort(p.keys.begin(), p.keys.end());
      break;
    case Shape::Reverse:
      std::sort(p.keys.rbegin(), p.keys.rend());
      break;
    case Shape::NearlySorted:
      std::sort(p.keys.begin(), p.keys.end());
      for (std::size_t s = 0; s < n / 100 + 1 && n > 0; ++s) std::swap(p.keys[rng() % n], p.keys[rng() % n]);
      break;
    case Shape::AllEqual:
      std::fill(p.keys.begin(), p.keys.end(), static_cast<Key>(0x5A5A5A5A5A5A5A5Aull) & mask);
      break;
    case Shape::FewDistinct: {
      const Key distinct[5] = {0, static_cast<Key>(3) & mask, mask, static_cast<Key>(mask / 3),
                               static_cast<Key>(mask / 2)};
      for (auto& k : p.keys) k = distinct[rng() % 5];
      break;
    }
  }
  p.values.resize(n);
  for (std::size_t i = 0; i < n; ++i) p.values[i] = static_cast<std::uint32_t>(i);
  return p;
}

/// The expected result: std::stable_sort by the low keyBits bits.
template <class Key>
Pairs<Key> reference(const Pairs<Key>& in, int keyBits) {
  const Key mask = keyMask<Key>(keyBits);
  std::vector<std::size_t> order(in.keys.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return (in.keys[a] & mask) < (in.keys[b] & mask); });
  Pairs<Key> out;
  for (std::size_t i : order) {
    out.keys.push_back(in.keys[i]);
    out.values.push_back(in.values[i]);
  }
  return out;
}

template <class Key>
Pairs<Key> radixSorted(Pairs<Key> p, int keyBits, RadixSorter& sorter) {
  sorter.sort(std::span<Key>(p.keys), std::span<std::uint32_t>(p.values), keyBits);
  return p;
}

template <class Key>
Pairs<Key> radixSorted(Pairs<Key> p, int keyBits) {
  RadixSorter sorter;
  return radixSorted(std::move(p), keyBits, sorter);
}

const std::vector<std::size_t>& testSizes() {
  constexpr std::size_t c = RadixSorter::kChunkSize;
  static const std::vector<std::size_t> sizes = {0,
                                                 1,
                                                 2,
                                                 3,
                                                 17,
                                                 RadixSorter::kInsertionSortLimit,
                                                 RadixSorter::kInsertionSortLimit + 1,
                                                 100,
                                                 2047,
                                                 2048,
                                                 2049,
                                                 c - 1,
                                                 c,
                                                 c + 1,
                                                 2 * c,
                                                 3 * c - 1,
                                                 3 * c + 7};
  return sizes;
}

const Shape kShapes[] = {Shape::Random,       Shape::Sorted,   Shape::Reverse,
                         Shape::NearlySorted, Shape::AllEqual, Shape::FewDistinct};

/// Sorts inside `executor`: its thread count picks the strategy (chunked LSD passes
/// or MSD pass plus buckets) for sizes between the two thresholds.
template <class Key>
void expectMatchesStableSort(Executor& executor, std::size_t n, int keyBits, Shape shape) {
  const Pairs<Key> in = makePairs<Key>(n, keyBits, shape);
  const Pairs<Key> expected = reference(in, keyBits);
  const Pairs<Key> actual = executor.run([&] { return radixSorted(in, keyBits); });
  const auto where = [&] {
    return "n=" + std::to_string(n) + " keyBits=" + std::to_string(keyBits) + " " + shapeName(shape) + " " +
           std::to_string(executor.threadCount()) + " threads";
  };
  EXPECT_EQ(actual.keys, expected.keys) << where();
  EXPECT_EQ(actual.values, expected.values) << where();
}

TEST(RadixSorter, MatchesStableSortForAllShapesSizesAndWidths32) {
  for (int threads : {1, 2}) {
    Executor executor(threads);
    for (int keyBits : {0, 1, 7, 8, 11, 16, 24, 32}) {
      for (std::size_t n : testSizes()) {
        for (Shape shape : kShapes) expectMatchesStableSort<std::uint32_t>(executor, n, keyBits, shape);
      }
    }
  }
}

TEST(RadixSorter, MatchesStableSortForAllShapesSizesAndWidths64) {
  for (int threads : {1, 2}) {
    Executor executor(threads);
    for (int keyBits : {0, 1, 24, 33, 40, 64}) {
      for (std::size_t n : testSizes()) {
        for (Shape shape : kShapes) expectMatchesStableSort<std::uint64_t>(executor, n, keyBits, shape);
      }
    }
  }
}

TEST(RadixSorter, InputsJustBelowTheBucketPathTakeTheChunkedPath) {
  Executor oneThread(1);  // below kBucketSortMinSize the sort uses LSD passes (here two chunks)
  const std::size_t n = RadixSorter::kBucketSortMinSize - 1000;
  for (int keyBits : {24, 32}) expectMatchesStableSort<std::uint32_t>(oneThread, n, keyBits, Shape::Random);
  expectMatchesStableSort<std::uint32_t>(oneThread, n, 24, Shape::NearlySorted);
  for (int keyBits : {40, 64}) expectMatchesStableSort<std::uint64_t>(oneThread, n, keyBits, Shape::Random);
}

TEST(RadixSorter, LargeInputsOnTheBucketPath) {
  Executor oneThread(1);
  Executor twoThreads(2);
  for (Shape shape : {Shape::Random, Shape::Reverse, Shape::NearlySorted, Shape::FewDistinct}) {
    const std::size_t n = RadixSorter::kBucketSortMinSize + 4321;
    for (int keyBits : {24, 32}) expectMatchesStableSort<std::uint32_t>(oneThread, n, keyBits, shape);
    for (int keyBits : {40, 64}) expectMatchesStableSort<std::uint64_t>(oneThread, n, keyBits, shape);
    for (int keyBits : {24, 32}) expectMatchesStableSort<std::uint32_t>(twoThreads, n, keyBits, shape);
    for (int keyBits : {40, 64}) expectMatchesStableSort<std::uint64_t>(twoThreads, n, keyBits, shape);
  }
}

// From kColdBucketsMinSize keys the buckets count all digits in one read (and prefetch
// their destination). Buckets of fewer than 2048 keys count with one histogram per pass,
// larger ones with two: 20 and 16 key bits give both sizes.
TEST(RadixSorter, LargeSortsOnTheColdBucketPath) {
  Executor twoThreads(2);
  const std::size_t n = RadixSorter::kColdBucketsMinSize + 777;
  for (Shape shape : {Shape::Random, Shape::NearlySorted, Shape::FewDistinct}) {
    for (int keyBits : {16, 20, 32}) expectMatchesStableSort<std::uint32_t>(twoThreads, n, keyBits, shape);
    expectMatchesStableSort<std::uint64_t>(twoThreads, n, 48, shape);
  }
}

/// Keys whose top-byte buckets exercise every way a bucket can be finished: one
/// too big for cache, tiny ones, ones whose lower bits are all equal or equal in
/// just one digit, and ordinary ones.
template <class Key>
Pairs<Key> skewedPairs(std::size_t n, int keyBits) {
  std::mt19937_64 rng(99);
  const int lowBits = keyBits - 8;
  const Key lowMask = keyMask<Key>(lowBits);
  const auto withTop = [&](Key top, Key low) { return static_cast<Key>((top << lowBits) | (low & lowMask)); };
  Pairs<Key> p;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned pick = static_cast<unsigned>(rng() % 100);
    Key key;
    // Shares of n chosen so that only the first bucket exceeds the cache limit.
    if (pick < 60) {
      key = withTop(0x40, static_cast<Key>(rng()));  // one huge bucket
    } else if (pick < 62) {
      key = withTop(0x10, 0x1234);  // lower digits all equal
    } else if (pick < 64) {
      key = withTop(0x11, static_cast<Key>(rng() & ~Key{0xFF}));  // lowest digit equal
    } else if (i % 1000 == 0) {
      key = withTop(1 + rng() % 5, static_cast<Key>(rng()));  // a few tiny buckets
    } else {
      key = withTop(0x80 + rng() % 0x80, static_cast<Key>(rng()));
    }
    p.keys.push_back(key);
    p.values.push_back(static_cast<std::uint32_t>(i));
  }
  return p;
}

TEST(RadixSorter, SkewedBucketsOnTheBucketPath) {
  // Large enough that the huge bucket (60% of the keys) outgrows kBucketCacheBytes for
  // both key widths and takes the chunked fallback.
  const std::size_t n = std::max<std::size_t>(RadixSorter::kBucketSortMinSize, RadixSorter::kBucketCacheBytes) + 777;
  for (int threads : {1, 2}) {
    Executor executor(threads);
    RadixSorter sorter;
    for (int keyBits : {24, 32}) {
      const Pairs<std::uint32_t> in = skewedPairs<std::uint32_t>(n, keyBits);
      EXPECT_EQ(executor.run([&] { return radixSorted(in, keyBits, sorter); }), reference(in, keyBits))
          << keyBits << " bits, " << threads << " threads";
    }
    const Pairs<std::uint64_t> in64 = skewedPairs<std::uint64_t>(n, 48);
    EXPECT_EQ(executor.run([&] { return radixSorted(in64, 48, sorter); }), reference(in64, 48))
        << threads << " threads";
  }
}

TEST(RadixSorter, SortsOnlyVaryingBitsWhenManyAreConstant) {
  // Keys share high and low bits: the sort must still order by the middle bits.
  std::mt19937 rng(3);
  Pairs<std::uint32_t> in;
  for (std::uint32_t i = 0; i < 50'000; ++i) {
    in.keys.push_back(0x00F00003u | ((rng() & 0x3FFu) << 8));
    in.values.push_back(i);
  }
  EXPECT_EQ(radixSorted(in, 24), reference(in, 24));
  // Only bits 0 and 23 vary: the passes in between have a single digit value.
  in.keys.clear();
  for (std::uint32_t i = 0; i < 50'000; ++i) in.keys.push_back((rng() & 1u) | ((rng() & 1u) << 23));
  EXPECT_EQ(radixSorted(in, 24), reference(in, 24));
}

TEST(RadixSorter, BitsAboveKeyBitsAreIgnoredButKept) {
  Pairs<std::uint32_t> in = makePairs<std::uint32_t>(40'000, 32, Shape::Random);
  const Pairs<std::uint32_t> expected = reference(in, 12);
  const Pairs<std::uint32_t> actual = radixSorted(in, 12);
  EXPECT_EQ(actual, expected);
  EXPECT_NE(actual.keys, reference(in, 32).keys);  // really ordered by 12 bits only
}

TEST(RadixSorter, AlreadySortedInputIsLeftAsIs) {
  const Pairs<std::uint32_t> in = makePairs<std::uint32_t>(100'000, 24, Shape::Sorted);
  Pairs<std::uint32_t> p = in;
  std::reverse(p.values.begin(), p.values.end());  // values must not be touched either
  const Pairs<std::uint32_t> before = p;
  EXPECT_EQ(radixSorted(p, 24), before);
}

TEST(RadixSorter, ReusedSorterHandlesGrowingAndShrinkingSizes) {
  RadixSorter sorter;
  for (std::size_t n : {1000u, 200'000u, 5u, 70'000u, 600'000u, 100u, 550'000u}) {
    const Pairs<std::uint32_t> in = makePairs<std::uint32_t>(n, 32, Shape::Random, n);
    EXPECT_EQ(radixSorted(in, 32, sorter), reference(in, 32)) << n;
    const Pairs<std::uint64_t> in64 = makePairs<std::uint64_t>(n, 64, Shape::Random, n);
    EXPECT_EQ(radixSorted(in64, 64, sorter), reference(in64, 64)) << n;
  }
}

TEST(RadixSorter, MovedSorterKeepsWorking) {
  RadixSorter first;
  const Pairs<std::uint32_t> in = makePairs<std::uint32_t>(50'000, 20, Shape::Random);
  EXPECT_EQ(radixSorted(in, 20, first), reference(in, 20));
  RadixSorter second(std::move(first));
  EXPECT_EQ(radixSorted(in, 20, second), reference(in, 20));
  RadixSorter third;
  third = std::move(second);
  EXPECT_EQ(radixSorted(in, 20, third), reference(in, 20));
}

TEST(RadixSorter, IdenticalResultsForAnyThreadCount) {
  // Let the wide executors really get their threads on a small machine.
  tbb::global_control allowThreads(tbb::global_control::max_allowed_parallelism, 8);
  // The first input is below the bucket path (chunked LSD passes over several chunks),
  // the second takes the MSD pass plus buckets.
  const Pairs<std::uint32_t> in = makePairs<std::uint32_t>(RadixSorter::kBucketSortMinSize - 123, 24, Shape::Random);
  const Pairs<std::uint64_t> in64 = makePairs<std::uint64_t>(RadixSorter::kBucketSortMinSize + 5, 40, Shape::Random);
  const Pairs<std::uint32_t> expected = reference(in, 24);
  const Pairs<std::uint64_t> expected64 = reference(in64, 40);
  for (int threads : {1, 2, 3, 8}) {
    Executor executor(threads);
    RadixSorter sorter;
    for (int repeat = 0; repeat < 3; ++repeat) {
      const auto actual = executor.run([&] { return radixSorted(in, 24, sorter); });
      EXPECT_EQ(actual, expected) << threads << " threads";
      const auto actual64 = executor.run([&] { return radixSorted(in64, 40, sorter); });
      EXPECT_EQ(actual64, expected64) << threads << " threads";
    }
  }
}

TEST(RadixSorter, RejectsBadArguments) {
  RadixSorter sorter;
  std::vector<std::uint32_t> keys(10);
  std::vector<std::uint64_t> keys64(10);
  std::vector<std::uint32_t> values(10);
  std::vector<std::uint32_t> fewerValues(9);
  EXPECT_THROW(sorter.sort(std::span(keys), std::span(values), -1), std::invalid_argument);
  EXPECT_THROW(sorter.sort(std::span(keys), std::span(values), 33), std::invalid_argument);
  EXPECT_THROW(sorter.sort(std::span(keys64), std::span(values), 65), std::invalid_argument);
  EXPECT_THROW(sorter.sort(std::span(keys64), std::span(values), -1), std::invalid_argument);
  EXPECT_THROW(sorter.sort(std::span(keys), std::span(fewerValues), 8), std::invalid_argument);
  EXPECT_THROW(sorter.sort(std::span(keys64), std::span(fewerValues), 8), std::invalid_argument);
  EXPECT_NO_THROW(sorter.sort(std::span(keys), std::span(values), 32));
  EXPECT_NO_THROW(sorter.sort(std::span(keys64), std::span(values), 64));
}

TEST(IsSorted, DetectsAnyDescent) {
  std::vector<std::uint32_t> keys(3 * RadixSorter::kChunkSize + 11);
  for (std::size_t i = 0; i < keys.size(); ++i) keys[i] = static_cast<std::uint32_t>(i / 3);
  EXPECT_TRUE(isSorted(std::span<const std::uint32_t>(keys)));
  EXPECT_TRUE(isSorted(std::span<const std::uint32_t>()));
  // A descent inside a chunk, exactly at a chunk boundary, and at the very end.
  for (std::size_t at : {std::size_t{5}, RadixSorter::kChunkSize, 2 * RadixSorter::kChunkSize + 1, keys.size() - 1}) {
    std::vector<std::uint32_t> broken = keys;
    broken[at] = broken[at - 1] - 1;
    EXPECT_FALSE(isSorted(std::span<const std::uint32_t>(broken))) << at;
  }
  std::vector<std::uint64_t> keys64 = {1, 2, 2, std::uint64_t{1} << 40, 3};
  EXPECT_FALSE(isSorted(std::span<const std::uint64_t>(keys64)));
  keys64.back() = ~std::uint64_t{0};
  EXPECT_TRUE(isSorted(std::span<const std::uint64_t>(keys64)));
}

}  // namespace
