// Contact generation for ~100k particles (the water box after 60 steps, so the water
// flows): the search over every tile plus the batching pass, 1 and 2 threads, SIMD and
// scalar kernels. LiquidFun's FindContacts takes about 6 ms per substep at 100k on one
// thread on this machine kind (bench/README.md, "LiquidFun's figures").
//   ./bench/contacts_bench --benchmark_format=json

#include <benchmark/benchmark.h>
#include <oneapi/tbb/task_arena.h>

#include "contacts.h"
#include "kernels/contact_search.h"
#include "surge/parallel/executor.h"
#include "surge/parallel/parallel_for.h"
#include "system_state.h"
#include "test_access.h"
#include "water_box.h"

namespace {

template <class Lanes>
void findContacts(benchmark::State& state) {
  const auto threads = static_cast<int>(state.range(0));
  surge::scenes::WaterBoxOptions options = surge::scenes::waterBoxForCount(100000);
  options.threads = threads;
  surge::ParticleSystem system = surge::scenes::makeWaterBox(options);
  for (int k = 0; k < 60; ++k) system.step(1.0f / 60.0f, 3);
  surge::detail::SystemState& s = surge::detail::TestAccess::state(system);
  const surge::detail::ContactInputs inputs{s.particles.positionX.data(), s.particles.positionY.data(),
                                            2.0f * s.def.radius};
  std::vector<surge::detail::SearchHits> scratch(static_cast<std::size_t>(threads));
  std::size_t contacts = 0;
  for (auto _ : state) {
    s.executor.run([&] {
      surge::parallel::forEachTask(s.tiles.size(), [&](std::size_t t) {
        auto& mine = scratch[static_cast<std::size_t>(tbb::this_task_arena::current_thread_index())];
        surge::detail::findTileContacts<Lanes>(s.grid, s.keys, inputs, s.tiles[t], mine, s.tileContacts[t]);
      });
    });
    contacts = 0;
    for (std::size_t t = 0; t < s.tiles.size(); ++t) contacts += s.tileContacts[t].size();
  }
  state.counters["particles"] = system.particleCount();
  state.counters["contact_slots"] = static_cast<double>(contacts);
  state.counters["particles_per_s"] =
      benchmark::Counter(static_cast<double>(system.particleCount()) * state.iterations(), benchmark::Counter::kIsRate);
}

BENCHMARK_TEMPLATE(findContacts, surge::simd::ScalarLanes)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
#if SURGE_SIMD
BENCHMARK_TEMPLATE(findContacts, surge::simd::WideLanes)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
#endif

}  // namespace
