// A step of a settled 100k-particle water layer (a box of wall particles, 10 s after
// filling) awake, and the same step once the system sleeps (ParticleSystemDef::enableSleep,
// the tolerances raised so that the layer as it is counts as still), 1 and 2 threads.
//   ./bench/sleep_bench --benchmark_format=json

#include <benchmark/benchmark.h>

#include "surge/particle_system.h"
#include "water_box.h"

namespace {

void settledLayerStep(benchmark::State& state) {
  const auto threads = static_cast<std::int32_t>(state.range(0));
  const bool asleep = state.range(1) != 0;
  surge::scenes::WaterBoxOptions options;
  options.boxWidth = options.waterWidth = 60.0f;
  options.waterHeight = 100000 * 0.075f * 0.075f / options.waterWidth;  // About 100k at the lattice pitch.
  options.boxHeight = 2.0f * options.waterHeight;
  options.threads = threads;
  surge::ParticleSystem system = surge::scenes::makeWaterBox(options);
  for (int k = 0; k < 600; ++k) system.step(1.0f / 60.0f, 3);
  if (asleep) {
    surge::ParticleSystemDef def = system.def();
    def.enableSleep = true, def.linearSleepTolerance = 1e3f, def.maxSleepSpeed = 1e3f, def.timeToSleep = 0.0f;
    system.setDef(def);
    system.step(1.0f / 60.0f, 3);
    if (!system.asleep()) state.SkipWithError("the layer did not fall asleep");
  }
  for (auto _ : state) system.step(1.0f / 60.0f, 3);
  state.counters["particles"] = system.particleCount();
  state.counters["sleeping"] = system.profile().sleepingParticles;
}

BENCHMARK(settledLayerStep)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "asleep"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);

}  // namespace
