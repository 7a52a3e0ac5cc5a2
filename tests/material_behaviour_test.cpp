// What the powder, tensile and repulsive flags are for, each against a control without it:
// powder holds a layer up by its own short-range force (it has no pressure), a square
// tensile drop pulls itself round where a water square stays square, and repulsive groups
// pushed together keep a diameter between them where water groups run into each other.
// Each stage's formula and strength: material_strength_test, material_forces_test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "surge/particle_system.h"
#include "wall_bin.h"

namespace surge {
namespace {

constexpr float kRadius = 0.05f;
constexpr float kDiameter = 2.0f * kRadius;
constexpr float kTimeStep = 1.0f / 60.0f;

ParticleSystemDef defWith(Vec2 gravity) {
  ParticleSystemDef def;
  def.radius = kRadius;
  def.gravity = gravity;
  return def;
}

GroupHandle addBlock(ParticleSystem& system, float halfWidth, float halfHeight, Vec2 center, std::uint32_t flags,
                     Vec2 velocity = {}) {
  const Shape box = Shape::box(halfWidth, halfHeight);
  ParticleGroupDef def;
  def.shape = &box;
  def.position = center;
  def.flags = flags;
  def.linearVelocity = velocity;
  return system.createGroup(def);
}

// An open bin whose inside is [0, width] x [0, height].
void addBin(ParticleSystem& system, float width, float height) {
  testing::addWallBin(system, kRadius, width, height, 4.0f * kRadius);
}

std::vector<Vec2> positionsOf(const ParticleSystem& system, GroupHandle group) {
  std::vector<Vec2> out;
  for (ParticleHandle h : system.groupParticles(group)) out.push_back(system.position(h));
  return out;
}

// The 99th percentile of the heights of a group's particles.
float surfaceOf(const ParticleSystem& system, GroupHandle group) {
  std::vector<float> y;
  for (Vec2 p : positionsOf(system, group)) y.push_back(p.y);
  std::sort(y.begin(), y.end());
  return y[static_cast<std::size_t>(0.99 * static_cast<double>(y.size() - 1))];
}

// LiquidFun's powder has no weight-based pressure (the pressure stage zeroes it); only the
// powder force between particles closer than the lattice pitch holds them apart. A settled
// layer of it stands about as high as the same layer of water; with powderStrength 0 the
// same powder falls into itself.
TEST(MaterialBehaviour, PowderHoldsALayerUpWithoutPressure) {
  struct Case {
    const char* name;
    std::uint32_t flags;
    float powderStrength;
  };
  const Case cases[] = {
      {"water", 0, 0.5f}, {"powder", kPowderParticle, 0.5f}, {"powder, force off", kPowderParticle, 0.0f}};
  float surface[3];
  for (int k = 0; k < 3; ++k) {
    ParticleSystemDef def = defWith({0.0f, -10.0f});
    def.powderStrength = cases[k].powderStrength;
    ParticleSystem system(def);
    addBin(system, 1.0f, 2.0f);
    const GroupHandle layer = addBlock(system, 0.45f, 0.45f, {0.5f, 0.5f}, cases[k].flags);
    for (int step = 0; step < 180; ++step) system.step(kTimeStep, 3);
    surface[k] = surfaceOf(system, layer);
    RecordProperty(std::string(cases[k].name) + " surface (m)", std::to_string(surface[k]));
  }
  EXPECT_GT(surface[1], 0.8f * surface[0]) << "powder " << surface[1] << " m, water " << surface[0] << " m";
  EXPECT_LT(surface[2], 0.5f * surface[0]) << "without its force the powder should collapse";
}

// Surface tension pulls a square drop round. Roundness here: the farthest particle's
// distance from the centre over the root mean square distance, sqrt(3) = 1.73 for a
// uniform square (1.55 for its 9 x 9 lattice) and sqrt(2) = 1.41 for a uniform disc. A
// water square without gravity feels no force at all (lattice weights are at most 1, so
// no pressure): it stays square.
TEST(MaterialBehaviour, TensileSquareDropPullsItselfRound) {
  double roundness[2] = {0, 0};
  for (int tensile = 0; tensile < 2; ++tensile) {
    ParticleSystem system(defWith({0.0f, 0.0f}));
    const GroupHandle drop = addBlock(system, 0.3f, 0.3f, {0.0f, 0.0f}, tensile ? kTensileParticle : 0u);
    for (int step = 0; step < 30; ++step) system.step(kTimeStep, 3);
    const std::vector<Vec2> p = positionsOf(system, drop);
    double cx = 0, cy = 0;
    for (Vec2 q : p) cx += q.x, cy += q.y;
    cx /= static_cast<double>(p.size()), cy /= static_cast<double>(p.size());
    double farthest = 0, squares = 0;
    for (Vec2 q : p) {
      const double r = std::hypot(q.x - cx, q.y - cy);
      farthest = std::max(farthest, r), squares += r * r;
    }
    roundness[tensile] = farthest / std::sqrt(squares / static_cast<double>(p.size()));
  }
  RecordProperty("water: farthest / rms distance", std::to_string(roundness[0]));
  RecordProperty("tensile: farthest / rms distance", std::to_string(roundness[1]));
  EXPECT_GT(roundness[0], 1.5) << "the water square should keep its corners";
  EXPECT_LT(roundness[1], std::numbers::sqrt2) << "the tensile square should be pulled round";
}

// Two blocks in different groups meet head on at 2 m/s. Repulsive particles push
// particles of other groups apart for as long as they touch, so no two of the blocks'
// particles come much closer than a diameter; water blocks run into each other to about
// half a diameter.
TEST(MaterialBehaviour, RepulsiveGroupsPushedTogetherKeepADiameterApart) {
  double closest[2] = {1e30, 1e30};
  for (int repulsive = 0; repulsive < 2; ++repulsive) {
    ParticleSystem system(defWith({0.0f, 0.0f}));
    const std::uint32_t flags = repulsive ? kRepulsiveParticle : 0u;
    const GroupHandle left = addBlock(system, 0.3f, 0.3f, {-0.4f, 0.0f}, flags, {1.0f, 0.0f});
    const GroupHandle right = addBlock(system, 0.3f, 0.3f, {0.4f, 0.0f}, flags, {-1.0f, 0.0f});
    for (int step = 1; step <= 40; ++step) {
      system.step(kTimeStep, 3);
      if (step % 5 != 0) continue;
      const std::vector<Vec2> a = positionsOf(system, left), b = positionsOf(system, right);
      for (Vec2 p : a)
        for (Vec2 q : b) closest[repulsive] = std::min(closest[repulsive], double{std::hypot(p.x - q.x, p.y - q.y)});
    }
  }
  RecordProperty("water: closest approach (diameters)", std::to_string(closest[0] / kDiameter));
  RecordProperty("repulsive: closest approach (diameters)", std::to_string(closest[1] / kDiameter));
  EXPECT_LT(closest[0], 0.6 * kDiameter) << "water blocks should run into each other";
  EXPECT_GT(closest[1], 0.8 * kDiameter) << "repulsive blocks should keep apart";
}

}  // namespace
}  // namespace surge
