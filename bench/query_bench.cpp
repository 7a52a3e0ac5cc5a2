// Queries on the 1M-particle water box after 30 steps (water in motion): a 1 m x 1 m
// queryAabb and a 20 m rayCast through the water, with the query grid already built, the
// grid's build (the first query after a step pays it), and a plain scan of every position for
// the same box, the cost a query without the grid would have. 2 threads.
//   ./bench/query_bench --benchmark_format=json

#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "surge/particle_system.h"
#include "water_box.h"

namespace {

surge::ParticleSystem& flowingMillion() {
  static surge::ParticleSystem system = [] {
    surge::scenes::WaterBoxOptions options = surge::scenes::damBreakForCount(1000000);
    options.threads = 2;
    surge::ParticleSystem s = surge::scenes::makeWaterBox(options);
    for (int k = 0; k < 30; ++k) s.step(1.0f / 60.0f, 3);
    return s;
  }();
  return system;
}

// A square metre in the water column.
surge::Aabb probe(const surge::ParticleSystem& s) {
  const surge::Aabb all = s.computeAabb();
  const surge::Vec2 c{all.lower.x + 2.0f, all.lower.y + 1.5f};
  return {{c.x - 0.5f, c.y - 0.5f}, {c.x + 0.5f, c.y + 0.5f}};
}

void queryAabb(benchmark::State& state) {
  surge::ParticleSystem& s = flowingMillion();
  const surge::Aabb box = probe(s);
  s.queryAabb(box);  // Builds the grid.
  std::size_t found = 0;
  for (auto _ : state) {
    found = s.queryAabb(box).size();
    benchmark::DoNotOptimize(found);
  }
  state.counters["found"] = static_cast<double>(found);
}

void rayCast(benchmark::State& state) {
  surge::ParticleSystem& s = flowingMillion();
  const surge::Aabb all = s.computeAabb();
  const surge::Vec2 from{all.lower.x, all.lower.y + 1.0f}, to{all.lower.x + 20.0f, all.lower.y + 3.0f};
  s.rayCast(from, to);
  std::size_t hits = 0;
  for (auto _ : state) {
    hits = s.rayCast(from, to).size();
    benchmark::DoNotOptimize(hits);
  }
  state.counters["hits"] = static_cast<double>(hits);
}

void buildQueryGrid(benchmark::State& state) {
  surge::ParticleSystem& s = flowingMillion();
  const surge::Aabb box = probe(s);
  const surge::ParticleHandle h = s.handleAt(0);
  const surge::Vec2 p = s.position(h);
  for (auto _ : state) {
    s.setPosition(h, p);  // Positions changed: the next query rebuilds.
    benchmark::DoNotOptimize(s.queryAabb(box).size());
  }
}

void scanEveryPosition(benchmark::State& state) {
  surge::ParticleSystem& s = flowingMillion();
  const surge::Aabb box = probe(s);
  std::size_t found = 0;
  for (auto _ : state) {
    found = 0;
    const auto x = s.positionX(), y = s.positionY();
    for (std::size_t i = 0; i < x.size(); ++i)
      found += (box.lower.x < x[i] && x[i] < box.upper.x && box.lower.y < y[i] && y[i] < box.upper.y) ? 1 : 0;
    benchmark::DoNotOptimize(found);
  }
  state.counters["found"] = static_cast<double>(found);
}

}  // namespace

BENCHMARK(queryAabb)->Unit(benchmark::kMicrosecond);
BENCHMARK(rayCast)->Unit(benchmark::kMicrosecond);
BENCHMARK(buildQueryGrid)->Unit(benchmark::kMillisecond);
BENCHMARK(scanEveryPosition)->Unit(benchmark::kMicrosecond);
