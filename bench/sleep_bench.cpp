// A step of a settled 100k-particle water layer (a box of wall particles, 10 s after
// filling) awake, and the same step once the system sleeps (ParticleSystemDef::enableSleep,
// the tolerances raised so that the layer as it is counts as still), 1 and 2 threads.
//   ./bench/sleep_bench --benchmark_format=json

#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "surge/particle_system.h"
#include "water_box.h"

namespace {

constexpr float kRadius = surge::scenes::WaterBoxOptions{}.radius;

// The layer, 10 s (600 steps) after filling.
surge::ParticleSystem settledLayer(std::int32_t threads) {
  surge::scenes::WaterBoxOptions options;
  options.boxWidth = options.waterWidth = 60.0f;
  options.waterHeight = 100000 * 0.075f * 0.075f / options.waterWidth;  // About 100k at the lattice pitch.
  options.boxHeight = 2.0f * options.waterHeight;
  options.threads = threads;
  surge::ParticleSystem system = surge::scenes::makeWaterBox(options);
  for (int k = 0; k < 600; ++k) system.step(1.0f / 60.0f, 3);
  return system;
}

void settledLayerStep(benchmark::State& state) {
  const bool asleep = state.range(1) != 0;
  surge::ParticleSystem system = settledLayer(static_cast<std::int32_t>(state.range(0)));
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

// What sleeping regions could save (a lead, not a feature): the same settled layer with
// every water particle more than `depth` diameters below the surface made a wall particle
// at rest, as a sleeping region would act on the awake water above it (infinitely massive,
// its pairs with other walls no longer searched once their weights are stored).
void settledLayerBulkAsWalls(benchmark::State& state) {
  const float depthDiameters = static_cast<float>(state.range(1));
  surge::ParticleSystem system = settledLayer(static_cast<std::int32_t>(state.range(0)));
  std::vector<float> heights;  // The surface: the 99th percentile of the water's heights.
  for (std::uint32_t i = 0; i < system.particleCount(); ++i)
    if (!(system.flags()[i] & surge::kWallParticle)) heights.push_back(system.positionY()[i]);
  std::nth_element(heights.begin(), heights.begin() + heights.size() * 99 / 100, heights.end());
  const float surface = heights[heights.size() * 99 / 100];
  const float below = surface - depthDiameters * 2.0f * kRadius;
  std::uint32_t frozen = 0;
  std::vector<surge::ParticleHandle> bulk;
  for (std::uint32_t i = 0; i < system.particleCount(); ++i)
    if (!(system.flags()[i] & surge::kWallParticle) && system.positionY()[i] < below) bulk.push_back(system.handleAt(i));
  for (const surge::ParticleHandle h : bulk) {
    system.setFlags(h, surge::kWallParticle);
    system.setVelocity(h, {0.0f, 0.0f});
    ++frozen;
  }
  for (int k = 0; k < 5; ++k) system.step(1.0f / 60.0f, 3);  // The wall weights are stored.
  for (auto _ : state) system.step(1.0f / 60.0f, 3);
  state.counters["particles"] = system.particleCount();
  state.counters["bulk_as_walls"] = frozen;
  state.counters["water"] = static_cast<double>(heights.size());
}

BENCHMARK(settledLayerBulkAsWalls)
    ->ArgsProduct({{1, 2}, {3, 6}})
    ->ArgNames({"threads", "awake_depth_d"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);

BENCHMARK(settledLayerStep)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "asleep"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);

}  // namespace
