// Full water step: the water-box scene (dam-break-shaped block in a box of wall
// particles), 3 particle iterations per 1/60 s step, SIMD and scalar, 1 and 2 threads.
// The scene is first run for 60 steps so the contact count is that of flowing water.
//   ./bench/step_bench --benchmark_format=json

#include <benchmark/benchmark.h>

#include "surge/particle_system.h"
#include "water_box.h"

namespace {

void waterStep(benchmark::State& state) {
  const auto water = static_cast<std::uint32_t>(state.range(0));
  const auto threads = static_cast<std::int32_t>(state.range(1));
  const bool simd = state.range(2) != 0;
  surge::scenes::WaterBoxOptions options = surge::scenes::waterBoxForCount(water);
  options.threads = threads;
  surge::ParticleSystem system = surge::scenes::makeWaterBox(options);
  system.setSimdEnabled(simd);
  for (int k = 0; k < 60; ++k) system.step(1.0f / 60.0f, 3);
  std::vector<double> stageTotals(surge::stageNames().size());
  std::uint64_t contacts = 0, incrementalSorts = 0;
  for (auto _ : state) {
    system.step(1.0f / 60.0f, 3);
    const surge::StepProfile& p = system.profile();
    for (std::size_t s = 0; s < surge::stageNames().size(); ++s) stageTotals[s] += p.stages[s].milliseconds;
    contacts += p.contactCount;
    incrementalSorts += p.incrementalSorts;
  }
  const double steps = static_cast<double>(state.iterations());
  state.counters["particles"] = system.particleCount();
  state.counters["contacts"] = static_cast<double>(contacts) / steps;
  state.counters["incremental_sorts"] = static_cast<double>(incrementalSorts) / steps;  // Of 3 per step.
  state.counters["particle_substeps_per_s"] =
      benchmark::Counter(3.0 * system.particleCount() * steps, benchmark::Counter::kIsRate);
  for (std::size_t s = 0; s < surge::stageNames().size(); ++s) {
    if (stageTotals[s] > 0.0) {
      state.counters["ms_" + std::string(surge::stageNames()[s])] = stageTotals[s] / steps;
    }
  }
}

#if SURGE_SIMD
constexpr int kSimdModes[] = {1, 0};
#else
constexpr int kSimdModes[] = {0};
#endif

void arguments(benchmark::internal::Benchmark* b) {
  for (int simd : kSimdModes)
    for (int threads : {1, 2}) b->Args({100000, threads, simd});
  b->ArgNames({"water", "threads", "simd"});
}

BENCHMARK(waterStep)->Apply(arguments)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace
