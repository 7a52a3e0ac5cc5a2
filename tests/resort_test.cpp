// resortChangedKeys against std::stable_sort: the stable order is unique, so keys and
// order must match exactly, for both lane sets and any thread count; and the cases where it
// must refuse (too many changed keys, unchanged keys out of order) leave everything as it was.

#include "resort.h"

#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "kernels/kernel_table.h"
#include "water_box.h"
#include "surge/parallel/executor.h"
#include "surge/particle_system.h"

namespace surge::detail {
namespace {

using parallel::Executor;

struct Case {
  std::vector<std::uint32_t> previous;  // Sorted: the last sort's keys.
  std::vector<std::uint32_t> now;       // The same, with some keys changed.
};

// n sorted keys from `base` with runs of equal keys (cells hold several particles), then
// `changed` of them moved by up to `reach` keys either way (a particle entering a nearby cell).
Case nearlySorted(std::size_t n, std::size_t changed, std::uint32_t reach, std::uint32_t base, unsigned seed) {
  std::mt19937 rng(seed);
  Case c;
  c.previous.resize(n);
  std::uint32_t key = base;
  for (std::size_t i = 0; i < n; ++i) {
    if (rng() % 3 == 0) key += 1 + rng() % 4;
    c.previous[i] = key;
  }
  c.now = c.previous;
  for (std::size_t k = 0; k < changed; ++k) {
    const std::size_t i = rng() % n;
    const auto delta = static_cast<std::int64_t>(rng() % (2 * reach + 1)) - reach;
    c.now[i] = static_cast<std::uint32_t>(std::max<std::int64_t>(0, c.now[i] + (delta == 0 ? 1 : delta)));
  }
  return c;
}

struct Result {
  bool resorted = false;
  std::vector<std::uint32_t> keys, order;
};

Result run(const detail::KernelTable& kernels, const Case& c, std::size_t maxMovedFraction, int threads) {
  const std::size_t n = c.now.size();
  AlignedArray<std::uint32_t> keys;
  keys.resize(n + 1);
  std::copy(c.now.begin(), c.now.end(), keys.data());
  keys[n] = 0xFFFFFFFFu;  // The sentinel.
  AlignedArray<std::uint32_t> order;
  order.resize(n);
  std::iota(order.data(), order.data() + n, 0u);
  parallel::RadixSorter sorter;
  ResortScratch scratch;
  Executor executor(threads);
  Result r;
  r.resorted = executor.run([&] {
    return resortChangedKeys(kernels, keys, c.previous, order.span(), 32, maxMovedFraction, sorter, scratch);
  });
  EXPECT_EQ(keys.size(), n + 1);
  EXPECT_EQ(keys[n], 0xFFFFFFFFu) << "the sentinel is kept";
  r.keys.assign(keys.data(), keys.data() + n);
  r.order.assign(order.data(), order.data() + n);
  return r;
}

Result stableSorted(const std::vector<std::uint32_t>& keys) {
  Result r;
  r.order.resize(keys.size());
  std::iota(r.order.begin(), r.order.end(), 0u);
  std::stable_sort(r.order.begin(), r.order.end(), [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
  for (std::uint32_t i : r.order) r.keys.push_back(keys[i]);
  return r;
}

void expectStableSort(const detail::KernelTable& kernels, const Case& c, const std::string& what) {
  const Result expected = stableSorted(c.now);
  // TBB caps workers at the hardware concurrency: raise it so 3 threads are 3 threads.
  const tbb::global_control allowThree(tbb::global_control::max_allowed_parallelism, 3);
  for (int threads : {1, 2, 3}) {
    const Result r = run(kernels, c, 1, threads);
    ASSERT_TRUE(r.resorted) << what;
    EXPECT_EQ(r.keys, expected.keys) << what << ", " << threads << " threads";
    EXPECT_EQ(r.order, expected.order) << what << ", " << threads << " threads";
  }
}

void matchesStableSort(const detail::KernelTable& kernels) {
  // Sizes around the chunk (16384) and the vector width; few and many changed keys; keys
  // above 2^31 (unsigned order); changes that reach far (whole chunks away).
  for (std::size_t n : {1u, 5u, 17u, 1000u, 16384u, 16385u, 40000u, 100003u}) {
    for (std::size_t changed : {std::size_t{0}, std::size_t{1}, n / 20 + 1, n / 2}) {
      for (std::uint32_t base : {0u, 0x7FFFFF00u}) {
        for (std::uint32_t reach : {3u, 400u, 100000u}) {
          const Case c = nearlySorted(n, changed, reach, base, static_cast<unsigned>(n + changed + reach));
          expectStableSort(kernels, c, "n " + std::to_string(n) + ", changed " + std::to_string(changed) + ", base " +
                                         std::to_string(base) + ", reach " + std::to_string(reach));
        }
      }
    }
  }
  // Every key changed (no unchanged key in any chunk), and none.
  Case all = nearlySorted(40000, 0, 1, 0, 3);
  for (std::uint32_t& k : all.now) k = 40000u - k;
  expectStableSort(kernels, all, "all changed");
}

// Every kernel width the build and CPU have (scalar first).
TEST(Resort, MatchesStableSortEveryWidth) {
  for (const detail::KernelTable* table : detail::availableKernels()) {
    SCOPED_TRACE(table->name);
    matchesStableSort(*table);
  }
}

void refusesAndChangesNothing(const detail::KernelTable& kernels) {
  // More changed keys than allowed (1 in 4).
  const Case many = nearlySorted(20000, 6000, 5, 0, 7);
  Result r = run(kernels, many, 4, 2);
  EXPECT_FALSE(r.resorted);
  EXPECT_EQ(r.keys, many.now);
  std::vector<std::uint32_t> identity(many.now.size());
  std::iota(identity.begin(), identity.end(), 0u);
  EXPECT_EQ(r.order, identity);
  // Allowed, but the unchanged keys are not in order (previous was not a sort's output).
  Case unsorted = nearlySorted(20000, 100, 5, 0, 8);
  std::swap(unsorted.previous[10], unsorted.previous[19000]);
  std::swap(unsorted.now[10], unsorted.now[19000]);
  r = run(kernels, unsorted, 4, 2);
  EXPECT_FALSE(r.resorted);
  EXPECT_EQ(r.keys, unsorted.now);
  EXPECT_EQ(r.order, identity);
}

TEST(Resort, RefusesAndChangesNothingEveryWidth) {
  for (const detail::KernelTable* table : detail::availableKernels()) {
    SCOPED_TRACE(table->name);
    refusesAndChangesNothing(*table);
  }
}

// In a running water box most substeps take the incremental path (the bundled scenes'
// hashes and the golden hashes, recorded with full sorts, show it gives the same bits).
TEST(Resort, WaterBoxSortsIncrementally) {
  scenes::WaterBoxOptions options = scenes::waterBoxForCount(20000);
  ParticleSystem system = scenes::makeWaterBox(options);
  std::uint32_t incremental = 0;
  for (int step = 0; step < 30; ++step) {
    system.step(1.0f / 60.0f, 3);
    if (step >= 10) incremental += system.profile().incrementalSorts;
  }
  EXPECT_GE(incremental, 3u * 20u * 9u / 10u) << "of 60 substeps";
}

}  // namespace
}  // namespace surge::detail
