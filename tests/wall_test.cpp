
// Wall particles: infinitely massive (inverse mass 0), so a pair's whole exchange goes to
// the moving particle, as against a static body in LiquidFun's body contacts.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "contacts.h"
#include "kernels/pressure_kernels.h"
#include "pressure.h"
#include "surge/simd/wide.h"
#include "water_box.h"

namespace surge {
namespace {

// One water-wall contact in a solve batch (the other slots are padding on particle 2).
detail::ContactBuffer oneContact(std::uint32_t a, std::uint32_t b, float weight) {
  detail::ContactBuffer c;
  for (std::size_t k = 0; k < detail::kSolveBatch; ++k) {
    const bool real = k == 0;
    c.a.push_back(real ? a : 2), c.b.push_back(real ? b : 2), c.weight.push_back(real ? weight : 0.0f);
    c.normalX.push_back(real ? 1.0f : 0.0f), c.normalY.push_back(0.0f);
  }
  return c;
}

TEST(WallParticles, PartnerTakesTheWholePairImpulse) {
  detail::ContactBuffer c = oneContact(0, 1, 0.5f);
  const std::vector<float> pressure{2.0f, 2.0f, 0.0f};
  detail::ContactSolveParams params;
  params.velocityPerPressure = 0.1f;  // f = 0.1 * 0.5 * 4 = 0.2 along +x.
  params.linearDamping = 0.0f;
  params.quadraticDamping = 0.0f;
  std::vector<float> vx{0, 0, 0, 0}, vy{0, 0, 0, 0};
  const std::vector<std::uint32_t> waterAndWall{0, kWallParticle, 0};
  detail::computeWallBits(c, waterAndWall.data());
  detail::solvePressureAndDamping<simd::ScalarLanes>(c, pressure.data(), vx.data(), vy.data(), params, true);
  EXPECT_FLOAT_EQ(vx[0], -0.4f);  // Twice the equal-mass share.
  EXPECT_FLOAT_EQ(vx[1], 0.0f);   // The wall takes nothing.
  // Two water particles: f each, equal and opposite (LiquidFun's rule).
  std::fill(vx.begin(), vx.end(), 0.0f);
  const std::vector<std::uint32_t> water{0, 0, 0};
  detail::computeWallBits(c, water.data());
  detail::solvePressureAndDamping<simd::ScalarLanes>(c, pressure.data(), vx.data(), vy.data(), params, true);
  EXPECT_FLOAT_EQ(vx[0], -0.2f);
  EXPECT_FLOAT_EQ(vx[1], 0.2f);
}

// Eight metres of water stay inside a box of wall particles. Pressure is capped at
// 0.25 p_c; with walls taking half of each exchange (equal masses) this column leaks
// (9 particles by 4 s, measured), with infinitely massive walls it holds.
TEST(WallParticles, HoldEightMetresOfWater) {
  scenes::WaterBoxOptions options;
  options.waterWidth = 4.0f;
  options.waterHeight = 8.0f;
  options.boxWidth = 6.0f;
  options.boxHeight = 16.0f;
  ParticleSystem system = scenes::makeWaterBox(options);
  for (int step = 0; step < 240; ++step) system.step(1.0f / 60.0f, 3);
  std::uint32_t escaped = 0, water = 0;
  for (std::uint32_t i = 0; i < system.particleCount(); ++i) {
    if (system.flags()[i] & kWallParticle) continue;
    ++water;
    const float x = system.positionX()[i], y = system.positionY()[i];
    escaped += !(x > -0.05f && x < options.boxWidth + 0.05f && y > -0.05f);
  }
  EXPECT_GT(water, 4000u);
  EXPECT_EQ(escaped, 0u);
}

}  // namespace
}  // namespace surge

namespace surge {
namespace {

// Brute-force weight of each particle: sum of 1 - d/D over all others closer than D.
std::vector<double> bruteForceWeights(const ParticleSystem& system) {
  const auto x = system.positionX(), y = system.positionY();
  const double diameter = 2.0 * system.def().radius;
  std::vector<double> weights(x.size(), 0.0);
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = 0; j < x.size(); ++j) {
      const double d = std::hypot(double(x[j]) - x[i], double(y[j]) - y[i]);
      if (j != i && d < diameter) weights[i] += 1.0 - d / diameter;
    }
  return weights;
}

// A slab of wall particles (with `flags`), packed at half a diameter, stepped 3 times.
ParticleSystem steppedWallSlab(std::uint32_t flags) {
  ParticleSystemDef def;
  def.radius = 0.05f;
  ParticleSystem system(def);
  const Shape slab = Shape::box(0.5f, 0.2f, {0.0f, 0.0f});
  ParticleGroupDef walls;
  walls.flags = flags;
  walls.stride = 0.05f;
  walls.shape = &slab;
  system.createGroup(walls);
  for (int step = 0; step < 3; ++step) system.step(1.0f / 60.0f, 3);
  return system;
}

// Walls never move, so after the first substep the search skips wall-wall pairs and their
// weights come from the stored part: the weights must still be the full sums, and follow
// a wall that the user moves.
TEST(WallParticles, WallPairWeightsAreKeptWhenPairsAreSkipped) {
  ParticleSystem system = steppedWallSlab(kWallParticle);
  EXPECT_EQ(system.profile().contactCount, 0u) << "wall-wall pairs should be skipped";
  const std::vector<double> expected = bruteForceWeights(system);
  for (std::uint32_t i = 0; i < system.particleCount(); ++i) {
    ASSERT_GT(expected[i], 0.5);
    ASSERT_NEAR(system.weights()[i], expected[i], 1e-5) << "particle " << i;
  }
  // Move one wall particle onto another: the stored weights must be recomputed.
  const ParticleHandle moved = system.handleAt(0), target = system.handleAt(system.particleCount() / 2);
  system.setPosition(moved, system.position(target));
  system.step(1.0f / 60.0f, 3);
  const std::vector<double> after = bruteForceWeights(system);
  const std::uint32_t index = system.indexOf(moved);
  EXPECT_NEAR(system.weights()[index], after[index], 1e-5);
  EXPECT_GT(after[index], expected[0] + 0.5);  // It now overlaps its new neighbours.
}

// A step without walls does not reorder the stored wall-pair weights with the particles
// (reorderHot skips them; the step marks them stale). Walls that turn into water, move and are re-sorted, and then
// turn back into walls must get full weight sums again: the stored part is found again,
// not read stale.
TEST(WallParticles, WallPairWeightsAreFoundAgainWhenWallsReturn) {
  ParticleSystemDef def;
  def.radius = 0.05f;
  ParticleSystem system(def);
  ParticleGroupDef walls;
  const Shape block = Shape::box(0.4f, 0.2f, {0.0f, 0.0f});
  walls.shape = &block;
  walls.flags = kWallParticle;
  system.createGroup(walls);
  const auto setAllFlags = [&](std::uint32_t flags) {
    for (std::uint32_t i = 0; i < system.particleCount(); ++i) system.setFlags(system.handleAt(i), flags);
  };
  for (int step = 0; step < 2; ++step) system.step(1.0f / 60.0f, 3);
  setAllFlags(kWaterParticle);
  for (int step = 0; step < 5; ++step) system.step(1.0f / 60.0f, 3);  // Falls, crossing rows at different times.
  EXPECT_GT(system.profile().runs("reorderHot"), 0u)
      << "the water should have been re-sorted";
  setAllFlags(kWallParticle);
  for (int step = 0; step < 2; ++step) system.step(1.0f / 60.0f, 3);
  EXPECT_EQ(system.profile().contactCount, 0u) << "wall-wall pairs should be skipped";
  const std::vector<double> expected = bruteForceWeights(system);
  std::uint32_t touching = 0;
  for (std::uint32_t i = 0; i < system.particleCount(); ++i) {
    touching += expected[i] > 0.5;
    ASSERT_NEAR(system.weights()[i], expected[i], 1e-5) << "particle " << i;
  }
  EXPECT_GT(touching, system.particleCount() * 9 / 10);
}

// Colour mixing (like surface tension) acts on wall-wall contacts, so the search keeps
// those pairs; their stored weights must then not be added a second time.
TEST(WallParticles, WallPairWeightsCountOnceWhenPairsAreKept) {
  ParticleSystem system = steppedWallSlab(kWallParticle | kColorMixingParticle);
  EXPECT_GT(system.profile().contactCount, 0u) << "colour mixing keeps wall-wall pairs";
  const std::vector<double> expected = bruteForceWeights(system);
  for (std::uint32_t i = 0; i < system.particleCount(); ++i) {
    ASSERT_GT(expected[i], 0.5);
    ASSERT_NEAR(system.weights()[i], expected[i], 1e-5) << "particle " << i;
  }
}

}  // namespace
}  // namespace surge
