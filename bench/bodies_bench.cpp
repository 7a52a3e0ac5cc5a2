// LiquidFun's `bodies` scene (docs/scene-format.md; bench/README.md): 30,380 water particles
// and 40 dynamic bodies in an edge container, coupled through the Box2D bridge; ms per
// 1/60 s step (particles in 3 substeps, then b2World::Step), 1 and 2 threads, with the
// body-coupling stages' share of the step from the profile. The first 60 steps (the bodies
// falling in) are run before timing. LiquidFun takes 14.9 ms/step on one thread here.
//   ./bench/bodies_bench --benchmark_format=json

#include <benchmark/benchmark.h>

#include <array>
#include <string>

#include "bodies_scene.h"

namespace {

void bodiesStep(benchmark::State& state) {
  const auto threads = static_cast<std::int32_t>(state.range(0));
  surge::scenes::BodiesScene scene = surge::scenes::makeBodiesScene(30000, threads);
  for (int k = 0; k < 60; ++k) scene.step();
  std::array<double, surge::kStageCount> stageTotals{};
  double particleMs = 0.0;
  std::uint64_t bodyContacts = 0;
  for (auto _ : state) {
    scene.step();
    const surge::StepProfile& p = scene.particles->profile();
    for (std::size_t s = 0; s < surge::kStageCount; ++s) stageTotals[s] += p.stageMilliseconds[s];
    particleMs += p.totalMilliseconds;
    bodyContacts += p.bodyContactCount;
  }
  const double steps = static_cast<double>(state.iterations());
  state.counters["particles"] = scene.particles->particleCount();
  state.counters["bodies"] = scene.world->GetBodyCount();
  state.counters["body_contacts"] = static_cast<double>(bodyContacts) / steps;
  state.counters["ms_particle_step"] = particleMs / steps;
  double couplingMs = 0.0;
  for (std::size_t s = 0; s < surge::kStageCount; ++s) {
    const auto stage = static_cast<surge::Stage>(s);
    if (stageTotals[s] > 0.0) state.counters["ms_" + std::string(surge::stageName(stage))] = stageTotals[s] / steps;
    if (stage == surge::Stage::kBodyContacts || stage == surge::Stage::kBodyPressure ||
        stage == surge::Stage::kBodyDamping || stage == surge::Stage::kBodyCollision)
      couplingMs += stageTotals[s];
  }
  state.counters["ms_body_coupling"] = couplingMs / steps;
}

BENCHMARK(bodiesStep)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

}  // namespace
