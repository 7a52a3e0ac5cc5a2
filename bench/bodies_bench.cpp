// LiquidFun's `bodies` scene, loaded from tools/scenes/bodies.json with N = 30000 (as
// `surge run bodies.json --set N=30000 --threads T`): 30,380 water particles and 40 dynamic
// bodies in an edge container, coupled through the Box2D bridge; ms per 1/60 s step
// (particles in 3 substeps, then b2World::Step), 1 and 2 threads, with the body-coupling
// stages' share of the step from the profile. The first 60 steps (the bodies falling in)
// are run before timing; the label is the scene's state_hash after them, the one
// `surge run ... --steps 60` prints, so the timed scene can be checked against the file.
//   ./bench/bodies_bench --benchmark_format=json

#include <benchmark/benchmark.h>

#include <array>
#include <cinttypes>
#include <cstdio>
#include <string>

#include "scene_file.h"
#include "state_hash.h"

namespace {

void bodiesStep(benchmark::State& state) {
  const auto threads = static_cast<int>(state.range(0));
  surge::scenes::LoadedScene scene =
      surge::scenes::loadScene(std::string(SURGE_SCENE_DIR) + "/bodies.json", {{"N", 30000.0}}, threads);
  for (int k = 0; k < 60; ++k) scene.step();
  char hash[32];
  std::snprintf(hash, sizeof hash, "state_hash 0x%016" PRIx64,
                surge::scenes::sceneStateHash(*scene.particles, *scene.world));
  state.SetLabel(hash);
  std::vector<double> stageTotals(surge::stageNames().size());
  double particleMs = 0.0;
  std::uint64_t bodyContacts = 0;
  for (auto _ : state) {
    scene.step();
    const surge::StepProfile& p = scene.particles->profile();
    for (std::size_t s = 0; s < surge::stageNames().size(); ++s) stageTotals[s] += p.stages[s].milliseconds;
    particleMs += p.totalMilliseconds;
    bodyContacts += p.bodyContactCount;
  }
  const double steps = static_cast<double>(state.iterations());
  state.counters["particles"] = scene.particles->particleCount();
  state.counters["bodies"] = scene.world->GetBodyCount();
  state.counters["body_contacts"] = static_cast<double>(bodyContacts) / steps;
  state.counters["ms_particle_step"] = particleMs / steps;
  double couplingMs = 0.0;
  for (std::size_t s = 0; s < surge::stageNames().size(); ++s) {
    const std::string_view stage = surge::stageNames()[s];
    if (stageTotals[s] > 0.0) state.counters["ms_" + std::string(stage)] = stageTotals[s] / steps;
    if (stage.starts_with("body")) couplingMs += stageTotals[s];
  }
  state.counters["ms_body_coupling"] = couplingMs / steps;
}

BENCHMARK(bodiesStep)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

}  // namespace
