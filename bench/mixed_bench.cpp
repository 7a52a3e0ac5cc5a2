// LiquidFun's `mixed` scene (docs/scene-format.md; bench/README.md), loaded from
// tools/scenes/mixed.json: six material columns (water, viscous, powder, tensile, elastic
// solid, spring solid) and a rigid box, 42,802 particles, 13,363 spring pairs and 13,024
// elastic triads; ms per 1/60 s step (3 substeps, with b2World::Step of its container), 1
// and 2 threads, with the material stages' share from the profile. The first 60 steps are
// run before timing. LiquidFun takes 22.5 ms/step on one thread here.
//   ./bench/mixed_bench --benchmark_format=json

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <string>
#include <string_view>

#include "scene_file.h"

namespace {

constexpr std::string_view kMaterialStages[] = {"depth",   "materialContacts", "viscous", "repulsive",
                                               "powder",  "tensile",          "ejection", "elastic",
                                               "spring",  "rigid"};

void mixedStep(benchmark::State& state) {
  const auto threads = static_cast<int>(state.range(0));
  surge::scenes::LoadedScene scene = surge::scenes::loadScene(std::string(SURGE_SCENE_DIR) + "/mixed.json", {}, threads);
  for (int k = 0; k < 60; ++k) scene.step();
  std::vector<double> stageTotals(surge::stageNames().size());
  double particleMs = 0.0;
  for (auto _ : state) {
    scene.step();
    const surge::StepProfile& p = scene.particles->profile();
    for (std::size_t s = 0; s < surge::stageNames().size(); ++s) stageTotals[s] += p.stages[s].milliseconds;
    particleMs += p.totalMilliseconds;
  }
  const double steps = static_cast<double>(state.iterations());
  state.counters["particles"] = scene.particles->particleCount();
  state.counters["ms_particle_step"] = particleMs / steps;
  double materialMs = 0.0;
  for (std::size_t s = 0; s < surge::stageNames().size(); ++s) {
    if (stageTotals[s] > 0.0)
      state.counters["ms_" + std::string(surge::stageNames()[s])] = stageTotals[s] / steps;
  }
  for (std::size_t s = 0; s < surge::stageNames().size(); ++s)
    if (std::ranges::find(kMaterialStages, surge::stageNames()[s]) != std::end(kMaterialStages))
      materialMs += stageTotals[s];
  state.counters["ms_materials"] = materialMs / steps;
}

BENCHMARK(mixedStep)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

}  // namespace
