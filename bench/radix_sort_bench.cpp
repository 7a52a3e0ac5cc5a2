// RadixSorter against std::sort and std::stable_sort on the same (key, value) pairs.
//
// Every variant copies a saved input into its working arrays inside the timed loop
// (state.PauseTiming is too slow and noisy at these sizes). The copy moves the same
// 8 bytes per pair in every variant, so comparisons stay fair; BM_CopyOnly measures
// that copy alone so it can be subtracted.
//
// Arguments: /pairs/keyBits/nearlySorted[/threads].

#include <algorithm>
#include <cstdint>
#include <map>
#include <random>
#include <tuple>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "surge/parallel/executor.h"
#include "surge/parallel/radix_sort.h"

namespace {

using surge::parallel::Executor;
using surge::parallel::RadixSorter;

struct Pair {
    std::uint32_t key;
    std::uint32_t value;
};

/// Keys below 2^keyBits; uniformly random, or sorted with 1% of positions swapped.
/// Values are the identity permutation.
struct Input {
    std::vector<std::uint32_t> keys;
    std::vector<std::uint32_t> values;
    std::vector<Pair> pairs;
};

const Input& input(std::size_t n, int keyBits, bool nearlySorted) {
    // Built once per shape so every variant sorts exactly the same data.
    static std::map<std::tuple<std::size_t, int, bool>, Input> cache;
    auto [it, inserted] = cache.try_emplace({n, keyBits, nearlySorted});
    Input& in = it->second;
    if (!inserted) return in;
    std::mt19937_64 rng(12345);
    const std::uint64_t limit = std::uint64_t{1} << keyBits;
    std::uniform_int_distribution<std::uint64_t> key(0, limit - 1);
    in.keys.resize(n);
    for (auto& k : in.keys) k = static_cast<std::uint32_t>(key(rng));
    if (nearlySorted) {
        std::sort(in.keys.begin(), in.keys.end());
        std::uniform_int_distribution<std::size_t> position(0, n - 1);
        for (std::size_t s = 0; s < n / 100; ++s) std::swap(in.keys[position(rng)], in.keys[position(rng)]);
    }
    in.values.resize(n);
    in.pairs.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        in.values[i] = static_cast<std::uint32_t>(i);
        in.pairs[i] = {in.keys[i], in.values[i]};
    }
    return in;
}

std::size_t pairCount(const benchmark::State& state) { return static_cast<std::size_t>(state.range(0)); }
int keyBits(const benchmark::State& state) { return static_cast<int>(state.range(1)); }
bool nearlySorted(const benchmark::State& state) { return state.range(2) != 0; }

void BM_RadixSorter(benchmark::State& state) {
    const Input& in = input(pairCount(state), keyBits(state), nearlySorted(state));
    Executor executor(static_cast<int>(state.range(3)));
    RadixSorter sorter;
    std::vector<std::uint32_t> keys(in.keys.size());
    std::vector<std::uint32_t> values(in.values.size());
    for (auto _ : state) {
        std::copy(in.keys.begin(), in.keys.end(), keys.begin());
        std::copy(in.values.begin(), in.values.end(), values.begin());
        executor.run([&] { sorter.sort(keys, values, keyBits(state)); });
        benchmark::DoNotOptimize(keys.data());
        benchmark::DoNotOptimize(values.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(in.keys.size()));
}

template <bool Stable>
void BM_StdSort(benchmark::State& state) {
    const Input& in = input(pairCount(state), keyBits(state), nearlySorted(state));
    std::vector<Pair> pairs(in.pairs.size());
    const auto byKey = [](const Pair& a, const Pair& b) { return a.key < b.key; };
    for (auto _ : state) {
        std::copy(in.pairs.begin(), in.pairs.end(), pairs.begin());
        if constexpr (Stable) {
            std::stable_sort(pairs.begin(), pairs.end(), byKey);
        } else {
            std::sort(pairs.begin(), pairs.end(), byKey);
        }
        benchmark::DoNotOptimize(pairs.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(in.pairs.size()));
}

void BM_CopyOnly(benchmark::State& state) {
    const Input& in = input(pairCount(state), keyBits(state), nearlySorted(state));
    std::vector<std::uint32_t> keys(in.keys.size());
    std::vector<std::uint32_t> values(in.values.size());
    for (auto _ : state) {
        std::copy(in.keys.begin(), in.keys.end(), keys.begin());
        std::copy(in.values.begin(), in.values.end(), values.begin());
        benchmark::DoNotOptimize(keys.data());
        benchmark::DoNotOptimize(values.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(in.keys.size()));
}

void shapes(benchmark::internal::Benchmark* b, bool withThreads) {
    b->ArgNames(withThreads ? std::vector<std::string>{"pairs", "bits", "nearlySorted", "threads"}
                            : std::vector<std::string>{"pairs", "bits", "nearlySorted"});
    for (std::int64_t n : {100'000, 1'000'000}) {
        for (std::int64_t bits : {24, 32}) {
            for (std::int64_t nearly : {0, 1}) {
                if (withThreads) {
                    for (std::int64_t threads : {1, 2}) b->Args({n, bits, nearly, threads});
                } else {
                    b->Args({n, bits, nearly});
                }
            }
        }
    }
    b->Unit(benchmark::kMillisecond)->UseRealTime();
}

}  // namespace

BENCHMARK(BM_RadixSorter)->Apply([](benchmark::internal::Benchmark* b) { shapes(b, true); });
BENCHMARK(BM_StdSort<false>)->Name("BM_StdSort")->Apply([](benchmark::internal::Benchmark* b) { shapes(b, false); });
BENCHMARK(BM_StdSort<true>)->Name("BM_StdStableSort")->Apply([](benchmark::internal::Benchmark* b) { shapes(b, false); });
BENCHMARK(BM_CopyOnly)->Apply([](benchmark::internal::Benchmark* b) { shapes(b, false); });
