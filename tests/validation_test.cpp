// Validation against physical data and LiquidFun's measured behaviour
// (docs/liquidfun_scenes.md): the dam-break front and the compression of
// water at rest. These pin the model's behaviour, including the damping scheme: a
// simultaneous (Jacobi) damping with LiquidFun's coefficient clumps and fails both.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "rest_compression.h"
#include "surge_front.h"
#include "water_box.h"

namespace surge {
namespace {

using validation::FrontSample;
using validation::interpolate;

std::vector<FrontSample> readMartinMoyce() {
  return validation::readMartinMoyce(std::string(SURGE_DATA_DIR) + "/martin_moyce_1952_surge_front.csv");
}

float waterFront(const ParticleSystem& system) {
  float front = 0.0f;
  for (std::uint32_t i = 0; i < system.particleCount(); ++i)
    if (!(system.flags()[i] & kWallParticle)) front = std::max(front, system.positionX()[i]);
  return front;
}

// LiquidFun's dam_break at 10k (71 x 142 particles, r = 0.05, dt 1/60, 3 iterations), with
// walls of particles instead of Box2D edges.
TEST(Validation, DamBreakFrontFollowsLiquidFunAndExperiment) {
  const std::vector<FrontSample> experiment = readMartinMoyce();
  ASSERT_EQ(experiment.size(), 15u);
  const scenes::WaterBoxOptions options = scenes::damBreakForCount(10000);
  ParticleSystem system = scenes::makeWaterBox(options);
  const float w = options.waterWidth;
  const float timeScale = std::sqrt(2.0f * 10.0f / w);
  std::vector<FrontSample> curve;
  for (int step = 1; step <= 140; ++step) {
    system.step(1.0f / 60.0f, 3);
    curve.push_back({static_cast<float>(step) / 60.0f * timeScale, waterFront(system) / w});
  }
  // LiquidFun 1.1 on the same scene: Z = 1.56, 2.18, 3.01 at T = 1.55, 2.33, 3.11.
  const FrontSample liquidFun[] = {{1.55f, 1.56f}, {2.33f, 2.18f}, {3.11f, 3.01f}};
  for (const FrontSample& reference : liquidFun) {
    const float z = interpolate(curve, reference.T);
    EXPECT_NEAR(z, reference.Z, 0.08f * reference.Z) << "T = " << reference.T;
  }
  // RMS relative error against Martin & Moyce before the front reaches the far wall.
  const double rms = validation::frontRmsError(curve, experiment, 3.9, 0.0, 1e9);
  RecordProperty("front_rms_error", std::to_string(rms));
  EXPECT_LT(rms, 0.25) << "LiquidFun's own error here is 0.165";
  EXPECT_GT(rms, 0.05) << "suspiciously exact: is the front measured?";
  std::uint32_t nonFinite = 0;
  for (std::uint32_t i = 0; i < system.particleCount(); ++i)
    nonFinite += !std::isfinite(system.positionX()[i]) || !std::isfinite(system.velocityY()[i]);
  EXPECT_EQ(nonFinite, 0u);
}

// LiquidFun's bodies scene without the bodies: a water layer [0, 4w] x [0, 0.5w] (30,380
// particles) settled for 10 s. LiquidFun: surface (99th percentile of y) at 0.64 of the
// initial lattice height, mean contact weight 2.27.
TEST(Validation, WaterAtRestCompressesLikeLiquidFun) {
  scenes::WaterBoxOptions options;
  options.radius = 0.05f;
  const float w = std::sqrt(30000.0f / 2.0f) * 0.075f;
  options.waterWidth = 4.0f * w;
  options.waterHeight = 0.5f * w;
  options.boxWidth = 4.0f * w;
  options.boxHeight = 1.5f * w;
  options.threads = 2;
  ParticleSystem system = scenes::makeWaterBox(options);
  for (int step = 0; step < 600; ++step) system.step(1.0f / 60.0f, 3);
  std::uint32_t water = 0;
  double weightSum = 0.0;
  float maxSpeed = 0.0f;
  for (std::uint32_t i = 0; i < system.particleCount(); ++i) {
    if (system.flags()[i] & kWallParticle) continue;
    ++water;
    weightSum += system.weights()[i];
    maxSpeed = std::max(maxSpeed, std::hypot(system.velocityX()[i], system.velocityY()[i]));
  }
  ASSERT_EQ(water, 30380u);
  // The measure `surge sweep` reports as rest_compression (tools/validation).
  const double ratio = validation::restCompression(system, 4.0 * w);
  const double meanWeight = weightSum / water;
  RecordProperty("surface_ratio", std::to_string(ratio));
  EXPECT_NEAR(ratio, 0.64, 0.05);
  EXPECT_NEAR(meanWeight, 2.27, 0.3);
  EXPECT_LT(maxSpeed, 1.0f) << "not at rest after 10 s";
}

}  // namespace
}  // namespace surge
