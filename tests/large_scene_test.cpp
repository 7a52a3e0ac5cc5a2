// No domain limit: a million particles over 300 m (LiquidFun's 12-bit row tag stops at
// about 2048 diameters, 205 m at r = 0.05), and a scene spread over 20 km that needs 64-bit cell keys.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "surge/particle_system.h"
#include "system_state.h"
#include "test_access.h"

namespace surge {
namespace {

TEST(LargeScene, MillionParticlesOverThreeHundredMetres) {
  ParticleSystemDef def;
  def.radius = 0.05f;
  def.threadCount = 2;
  ParticleSystem system(def);
  // A 4000 x 250 lattice at 0.75 D: 300 m wide, 18.75 m tall.
  std::vector<Vec2> positions;
  positions.reserve(1000000);
  for (int j = 0; j < 250; ++j)
    for (int i = 0; i < 4000; ++i)
      positions.push_back({0.075f * static_cast<float>(i), 0.075f * static_cast<float>(j)});
  ParticleBatchDef batch;
  batch.positions = positions;
  system.createParticles(batch);
  ASSERT_EQ(system.particleCount(), 1000000u);
  system.step(1.0f / 60.0f, 1);
  // Each lattice particle touches its 4 neighbours at 0.75 D (diagonals are 1.06 D away):
  // 2 contacts per particle, less the lattice edges.
  const std::uint64_t expected = 2ull * 4000 * 250 - 4000 - 250;
  EXPECT_EQ(system.profile().contactCount, expected);
  std::uint32_t nonFinite = 0;
  for (std::uint32_t i = 0; i < system.particleCount(); ++i)
    nonFinite += !std::isfinite(system.positionX()[i]) || !std::isfinite(system.positionY()[i]);
  EXPECT_EQ(nonFinite, 0u);
}

TEST(LargeScene, TwentyKilometreSceneUsesWideKeys) {
  ParticleSystemDef def;
  def.radius = 0.05f;
  def.gravity = {0.0f, 0.0f};
  def.pressureStrength = 0.0f;
  def.dampingStrength = 0.0f;
  ParticleSystem system(def);
  // Pairs of touching particles strewn over 20 km x 20 km: 200,000 cells a side, 4e10 cells,
  // more than fits in 32-bit keys with their search margin.
  std::vector<Vec2> positions;
  for (int k = 0; k < 100; ++k) {
    const float x = -10000.0f + 200.0f * static_cast<float>(k), y = 10000.0f - 200.0f * static_cast<float>(k);
    positions.push_back({x, y});
    positions.push_back({x + 0.05f, y + 0.02f});
  }
  ParticleBatchDef batch;
  batch.positions = positions;
  system.createParticles(batch);
  system.step(1.0f / 60.0f, 1);
  EXPECT_FALSE(detail::TestAccess::state(system).grid.narrowKeys);
  EXPECT_EQ(system.profile().contactCount, 100u);
}

}  // namespace
}  // namespace surge
