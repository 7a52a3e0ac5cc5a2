// LiquidFun's `mixed` scene (docs/scene-format.md; bench/README.md), loaded from
// tools/scenes/mixed.json: six material columns (water, viscous, powder, tensile, elastic
// solid, spring solid) and a rigid box, 42,802 particles, 13,363 spring pairs and 13,024
// elastic triads; ms per 1/60 s step (3 substeps, with b2World::Step of its container), 1
// and 2 threads, with the material stages' share from the profile. The first 60 steps are
// run before timing. LiquidFun takes 22.5 ms/step on one thread here.
//   ./bench/mixed_bench --benchmark_format=json

#include <benchmark/benchmark.h>

#include <array>
#include <string>

#include "scene_file.h"

namespace {

constexpr surge::Stage kMaterialStages[] = {
    surge::Stage::kDepth,    surge::Stage::kMaterialContacts, surge::Stage::kViscous, surge::Stage::kRepulsive,
    surge::Stage::kPowder,   surge::Stage::kTensile,          surge::Stage::kEjection, surge::Stage::kElastic,
    surge::Stage::kSpring,   surge::Stage::kRigid};

void mixedStep(benchmark::State& state) {
  const auto threads = static_cast<int>(state.range(0));
  surge::scenes::LoadedScene scene = surge::scenes::loadScene(std::string(SURGE_SCENE_DIR) + "/mixed.json", {}, threads);
  for (int k = 0; k < 60; ++k) scene.step();
  std::array<double, surge::kStageCount> stageTotals{};
  double particleMs = 0.0;
  for (auto _ : state) {
    scene.step();
    const surge::StepProfile& p = scene.particles->profile();
    for (std::size_t s = 0; s < surge::kStageCount; ++s) stageTotals[s] += p.stageMilliseconds[s];
    particleMs += p.totalMilliseconds;
  }
  const double steps = static_cast<double>(state.iterations());
  state.counters["particles"] = scene.particles->particleCount();
  state.counters["ms_particle_step"] = particleMs / steps;
  double materialMs = 0.0;
  for (std::size_t s = 0; s < surge::kStageCount; ++s) {
    if (stageTotals[s] > 0.0)
      state.counters["ms_" + std::string(surge::stageName(static_cast<surge::Stage>(s)))] = stageTotals[s] / steps;
  }
  for (surge::Stage stage : kMaterialStages) materialMs += stageTotals[static_cast<std::size_t>(stage)];
  state.counters["ms_materials"] = materialMs / steps;
}

BENCHMARK(mixedStep)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

}  // namespace
