#include "water_box.h"

#include <gtest/gtest.h>

#include <cmath>

namespace surge {
namespace {

TEST(WaterBox, SettlesFiniteAndInside) {
  scenes::WaterBoxOptions options;
  ParticleSystem system = scenes::makeWaterBox(options);
  const std::uint32_t count = system.particleCount();
  ASSERT_GT(count, 500u);
  for (int step = 0; step < 300; ++step) system.step(1.0f / 60.0f, 3);
  EXPECT_EQ(system.particleCount(), count);
  const float margin = 0.5f;
  std::uint32_t outside = 0, nonFinite = 0;
  float maxSpeed = 0.0f;
  for (std::uint32_t i = 0; i < count; ++i) {
    const float x = system.positionX()[i], y = system.positionY()[i];
    const float vx = system.velocityX()[i], vy = system.velocityY()[i];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(vx) || !std::isfinite(vy)) ++nonFinite;
    if (x < -margin || x > options.boxWidth + margin || y < -margin) ++outside;
    if (!(system.flags()[i] & kWallParticle)) maxSpeed = std::max(maxSpeed, std::hypot(vx, vy));
  }
  EXPECT_EQ(nonFinite, 0u);
  EXPECT_EQ(outside, 0u);
  // After 5 s the water has calmed down.
  EXPECT_LT(maxSpeed, 1.0f);
  // Wall-wall pairs are not searched once their weights are known; the water alone has
  // more contacts than particles (a settled lattice has ~2 per particle).
  std::uint32_t water = 0;
  for (std::uint32_t f : system.flags()) water += (f & kWallParticle) == 0;
  EXPECT_GT(system.profile().contactCount, water);
}

}  // namespace
}  // namespace surge
