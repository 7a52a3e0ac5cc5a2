// The floor under the per-contact passes: adding a value to both particles of every contact
// at random indices, as the weights (one float per particle) and the contact solve (one
// (vx, vy) pair per particle) do. Scalar read-modify-write against AVX-512 gather + scatter,
// 450k contacts over 120k particles (the 100k water box's sizes), indices uniformly random.
// Conflicting lanes are not handled in the vector forms: they only show what the
// instructions cost here.
//   ./bench/scatter_bench --benchmark_format=json

#include <benchmark/benchmark.h>

#include <cstdint>
#include <random>
#include <vector>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace {

constexpr std::size_t kParticles = 120000;
constexpr std::size_t kContacts = 450000;

struct Contacts {
  std::vector<std::int32_t> a, b;
  std::vector<float> value;
  Contacts() : a(kContacts), b(kContacts), value(kContacts, 1e-6f) {
    std::mt19937 rng(1);
    for (std::size_t c = 0; c < kContacts; ++c) {
      a[c] = static_cast<std::int32_t>(rng() % kParticles);
      b[c] = static_cast<std::int32_t>(rng() % kParticles);
    }
  }
};

const Contacts& contacts() {
  static const Contacts c;
  return c;
}

void finish(benchmark::State& state) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kContacts));
}

void scalarFloat(benchmark::State& state) {
  const Contacts& c = contacts();
  std::vector<float> weight(kParticles, 0.0f);
  for (auto _ : state) {
    for (std::size_t k = 0; k < kContacts; ++k) {
      weight[static_cast<std::size_t>(c.a[k])] += c.value[k];
      weight[static_cast<std::size_t>(c.b[k])] += c.value[k];
    }
    benchmark::DoNotOptimize(weight.data());
  }
  finish(state);
}
BENCHMARK(scalarFloat)->Unit(benchmark::kMillisecond);

void scalarPair(benchmark::State& state) {
  const Contacts& c = contacts();
  std::vector<float> pairs(2 * kParticles, 0.0f);
  for (auto _ : state) {
    for (std::size_t k = 0; k < kContacts; ++k) {
      float* pa = pairs.data() + 2 * static_cast<std::size_t>(c.a[k]);
      float* pb = pairs.data() + 2 * static_cast<std::size_t>(c.b[k]);
      pa[0] += c.value[k], pa[1] += c.value[k];
      pb[0] -= c.value[k], pb[1] -= c.value[k];
    }
    benchmark::DoNotOptimize(pairs.data());
  }
  finish(state);
}
BENCHMARK(scalarPair)->Unit(benchmark::kMillisecond);

#if defined(__AVX512F__)
void gatherScatterFloat(benchmark::State& state) {
  const Contacts& c = contacts();
  std::vector<float> weight(kParticles, 0.0f);
  for (auto _ : state) {
    for (std::size_t k = 0; k < kContacts; k += 16) {
      const __m512i ia = _mm512_loadu_si512(c.a.data() + k), ib = _mm512_loadu_si512(c.b.data() + k);
      const __m512 v = _mm512_loadu_ps(c.value.data() + k);
      _mm512_i32scatter_ps(weight.data(), ia, _mm512_add_ps(_mm512_i32gather_ps(ia, weight.data(), 4), v), 4);
      _mm512_i32scatter_ps(weight.data(), ib, _mm512_add_ps(_mm512_i32gather_ps(ib, weight.data(), 4), v), 4);
    }
    benchmark::DoNotOptimize(weight.data());
  }
  finish(state);
}
BENCHMARK(gatherScatterFloat)->Unit(benchmark::kMillisecond);

void gatherScatterPair(benchmark::State& state) {
  const Contacts& c = contacts();
  std::vector<double> pairs(kParticles, 0.0);  // One (x, y) float pair per 8-byte element.
  const __m512 v = _mm512_set1_ps(1e-6f);
  for (auto _ : state) {
    for (std::size_t k = 0; k < kContacts; k += 8) {
      const __m256i ia = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(c.a.data() + k));
      const __m256i ib = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(c.b.data() + k));
      const __m512 ga = _mm512_castpd_ps(_mm512_i32gather_pd(ia, pairs.data(), 8));
      _mm512_i32scatter_pd(pairs.data(), ia, _mm512_castps_pd(_mm512_add_ps(ga, v)), 8);
      const __m512 gb = _mm512_castpd_ps(_mm512_i32gather_pd(ib, pairs.data(), 8));
      _mm512_i32scatter_pd(pairs.data(), ib, _mm512_castps_pd(_mm512_sub_ps(gb, v)), 8);
    }
    benchmark::DoNotOptimize(pairs.data());
  }
  finish(state);
}
BENCHMARK(gatherScatterPair)->Unit(benchmark::kMillisecond);
#endif

}  // namespace
