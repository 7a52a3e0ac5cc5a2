// sortedRangesInBox (sorted_ranges.h): the runs of sorted particles whose cells meet a box,
// against a scan of every particle's cell, for random boxes over a random cloud (inside,
// overlapping the edges, beyond them, one cell, empty and NaN boxes).
#include "sorted_ranges.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "surge/particle_system.h"
#include "test_access.h"

namespace surge::detail {
namespace {

TEST(SortedRanges, RunsHoldExactlyTheParticlesWhoseCellsMeetTheBox) {
  ParticleSystemDef def;
  def.radius = 0.05f;
  def.gravity = {0.0f, 0.0f};
  ParticleSystem system(def);
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> x(0.0f, 20.0f), y(0.0f, 6.0f);
  for (int i = 0; i < 20000; ++i) {
    ParticleDef d;
    d.position = {x(rng), y(rng)};
    system.createParticle(d);
  }
  system.step(1.0f / 60.0f, 1);  // Sorted, with the grid and keys of this substep.
  const SystemState& s = TestAccess::state(system);
  const CellGrid& g = s.grid;
  const auto cell = [&](float v) { return static_cast<std::int64_t>(std::floor(v * g.inverseCellSize)); };
  std::uniform_real_distribution<float> corner(-2.0f, 22.0f), size(0.0f, 3.0f);
  std::size_t nonEmpty = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Vec2 lo{corner(rng), corner(rng) * 0.35f}, hi{lo.x + size(rng), lo.y + size(rng)};
    if (trial == 0) hi = lo;                      // One point.
    if (trial == 1) hi = {lo.x - 1.0f, lo.y};     // Empty.
    if (trial == 2) lo = {NAN, 0.0f};             // NaN.
    std::vector<IndexRange> ranges;
    sortedRangesInBox(s, lo, hi, ranges);
    std::vector<std::uint8_t> listed(s.particles.size(), 0);
    for (std::size_t r = 0; r < ranges.size(); ++r) {
      ASSERT_LT(ranges[r].begin, ranges[r].end);
      if (r > 0) {
        ASSERT_LE(ranges[r - 1].end, ranges[r].begin) << "runs in order, apart";
      }
      for (std::uint32_t i = ranges[r].begin; i < ranges[r].end; ++i) listed[i] = 1;
    }
    const bool valid = lo.x <= hi.x && lo.y <= hi.y;
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
      // The cell the particle was sorted by (it moved since, in the step's move).
      const std::uint64_t key = g.narrowKeys ? s.keys.narrow[i] : s.keys.wide[i];
      const std::int64_t cy = g.minRow + static_cast<std::int64_t>(key / g.rowStride);
      const std::int64_t cx = g.minColumn + static_cast<std::int64_t>(key % g.rowStride) - 1;
      const bool meets = valid && cx >= cell(lo.x) && cx <= cell(hi.x) && cy >= cell(lo.y) && cy <= cell(hi.y);
      ASSERT_EQ(listed[i] != 0, meets) << "trial " << trial << " particle " << i;
    }
    nonEmpty += !ranges.empty();
  }
  EXPECT_GT(nonEmpty, 150u);
}

}  // namespace
}  // namespace surge::detail
