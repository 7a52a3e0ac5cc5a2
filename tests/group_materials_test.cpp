// The material stages in the step: that each runs only when its flag is in the scene, and
// that each does what it is for (rigid groups stay rigid, springs keep their lengths,
// elastic blocks keep their shape, viscous water spreads slower, solid groups are pushed
// apart by depth), with pairs and triads following their particles through the sort and
// through destruction. The kernels themselves: material_forces_test, pairs_triads_test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <string_view>
#include <utility>
#include <vector>

#include "surge/particle_system.h"
#include "system_state.h"
#include "test_access.h"
#include "water_box.h"

namespace surge {
namespace {

constexpr float kRadius = 0.05f;
constexpr float kStride = 0.75f * 2.0f * kRadius;
constexpr float kTimeStep = 1.0f / 60.0f;

ParticleSystem emptySystem(Vec2 gravity, std::int32_t threads = 1) {
  ParticleSystemDef def;
  def.radius = kRadius;
  def.gravity = gravity;
  def.threadCount = threads;
  return ParticleSystem(def);
}

// A box of half extents (hw, hh) centred at `center`.
GroupHandle addBox(ParticleSystem& system, float hw, float hh, Vec2 center, std::uint32_t flags,
                   std::uint32_t groupFlags = 0, Vec2 velocity = {}, float angularVelocity = 0.0f, Color color = {}) {
  const Shape box = Shape::box(hw, hh);
  ParticleGroupDef def;
  def.shape = &box;
  def.position = center;
  def.flags = flags;
  def.groupFlags = groupFlags;
  def.linearVelocity = velocity;
  def.angularVelocity = angularVelocity;
  def.color = color;
  return system.createGroup(def);
}

Vec2 positionOf(const ParticleSystem& system, ParticleHandle h) { return system.position(h); }

double distance(Vec2 a, Vec2 b) { return std::hypot(double(a.x) - b.x, double(a.y) - b.y); }

// Width of the particles of a group (max x - min x).
float groupWidth(const ParticleSystem& system, GroupHandle group) {
  float lo = 1e30f, hi = -1e30f;
  for (ParticleHandle h : system.groupParticles(group)) lo = std::min(lo, system.position(h).x), hi = std::max(hi, system.position(h).x);
  return hi - lo;
}

constexpr std::string_view kMaterialStages[] = {"depth",       "viscous",        "repulsive",
                                     "powder",      "tensile",        "ejection",
                                     "colorMixing", "staticPressure", "elastic",
                                     "spring",      "rigid"};

TEST(GroupMaterials, WaterSceneRunsNoMaterialStage) {
  scenes::WaterBoxOptions o;
  o.boxWidth = 1.0f, o.boxHeight = 1.0f, o.waterWidth = 0.5f, o.waterHeight = 0.5f;
  ParticleSystem system = scenes::makeWaterBox(o);
  system.step(kTimeStep, 3);
  for (std::string_view stage : kMaterialStages) EXPECT_EQ(system.profile().runs(stage), 0u) << stage;
  EXPECT_EQ(system.profile().runs("materialContacts"), 0u);
}

TEST(GroupMaterials, EachFlagRunsItsStageEverySubstep) {
  struct Case {
    std::uint32_t flags, groupFlags;
    std::string_view stage;
  };
  const Case cases[] = {
      {kViscousParticle, 0, "viscous"},     {kPowderParticle, 0, "powder"},
      {kTensileParticle, 0, "tensile"},     {kRepulsiveParticle, 0, "repulsive"},
      {kSpringParticle, 0, "spring"},       {kElasticParticle, 0, "elastic"},
      {0, kSolidParticleGroup, "ejection"}, {0, kRigidParticleGroup, "rigid"},
      {kColorMixingParticle, 0, "colorMixing"}, {kStaticPressureParticle, 0, "staticPressure"},
  };
  for (const Case& c : cases) {
    ParticleSystem system = emptySystem({0.0f, -10.0f});
    addBox(system, 0.3f, 0.3f, {0.0f, 0.0f}, c.flags, c.groupFlags);
    system.step(kTimeStep, 3);
    EXPECT_EQ(system.profile().runs(c.stage), 3u) << c.stage;
    // And no other material stage, except depth once for a new solid group.
    for (std::string_view other : kMaterialStages) {
      if (other == c.stage) continue;
      const std::uint32_t expected = (other == "depth" && (c.groupFlags & kSolidParticleGroup)) ? 1u : 0u;
      EXPECT_EQ(system.profile().runs(other), expected) << c.stage << " ran " << other;
    }
  }
}

TEST(GroupMaterials, RigidGroupSpinsWithoutDeforming) {
  for (bool rigid : {true, false}) {
    ParticleSystem system = emptySystem({0.0f, 0.0f});
    const GroupHandle g = addBox(system, 0.6f, 0.3f, {0.0f, 0.0f}, 0, rigid ? std::uint32_t{kRigidParticleGroup} : 0u,
                                 {1.0f, 0.5f}, 3.0f);
    const std::vector<ParticleHandle> members = system.groupParticles(g);
    std::vector<Vec2> before;
    for (ParticleHandle h : members) before.push_back(positionOf(system, h));
    double px0 = 0, py0 = 0;
    for (ParticleHandle h : members) px0 += system.velocity(h).x, py0 += system.velocity(h).y;
    for (int k = 0; k < 60; ++k) system.step(kTimeStep, 3);
    double worst = 0, px = 0, py = 0;
    for (std::size_t i = 0; i < members.size(); i += 7) {
      for (std::size_t j = i + 1; j < members.size(); j += 13) {
        const double d0 = distance(before[i], before[j]);
        const double d1 = distance(positionOf(system, members[i]), positionOf(system, members[j]));
        worst = std::max(worst, std::abs(d1 - d0) / d0);
      }
    }
    for (ParticleHandle h : members) px += system.velocity(h).x, py += system.velocity(h).y;
    if (rigid) {
      EXPECT_LT(worst, 2e-3) << "a rigid group changed shape";
      EXPECT_NEAR(px, px0, 1e-3 * std::abs(px0));
      EXPECT_NEAR(py, py0, 1e-3 * std::abs(py0));
      // It turned by about 3 rad/s * 1 s: the first and last member's direction rotated.
      const double a0 = std::atan2(before.back().y - before.front().y, before.back().x - before.front().x);
      const Vec2 f = positionOf(system, members.front()), b = positionOf(system, members.back());
      double turned = std::atan2(b.y - f.y, b.x - f.x) - a0;
      turned = std::remainder(turned, 2.0 * M_PI);
      EXPECT_NEAR(turned, std::remainder(3.0, 2.0 * M_PI), 0.05);
      // The group's statistics agree.
      const ParticleGroupInfo info = system.groupInfo(g);
      EXPECT_NEAR(info.angularVelocity, 3.0f, 0.03f);
      EXPECT_NEAR(info.linearVelocity.x, 1.0f, 1e-3f);
      EXPECT_NEAR(info.linearVelocity.y, 0.5f, 1e-3f);
      EXPECT_NEAR(info.center.x, 1.0f, 0.01f);  // Started at the origin; 1 s at (1, 0.5) m/s.
      EXPECT_NEAR(info.center.y, 0.5f, 0.01f);
      EXPECT_NEAR(info.mass, members.size() * system.def().density * kStride * kStride, 1e-3f);
    } else {
      EXPECT_GT(worst, 0.05) << "a spinning water block should fly apart (the test would not see rigidity)";
    }
  }
}

TEST(GroupMaterials, RigidBoxLandsInTheTankInOnePiece) {
  scenes::WaterBoxOptions o;
  o.boxWidth = 2.0f, o.boxHeight = 2.0f, o.waterWidth = 2.0f, o.waterHeight = 0.4f;
  ParticleSystem system = scenes::makeWaterBox(o);
  const GroupHandle g = addBox(system, 0.3f, 0.15f, {1.0f, 1.2f}, 0, kRigidParticleGroup | kSolidParticleGroup);
  const std::vector<ParticleHandle> members = system.groupParticles(g);
  const double d0 = distance(positionOf(system, members.front()), positionOf(system, members.back()));
  for (int k = 0; k < 120; ++k) system.step(kTimeStep, 3);
  const double d1 = distance(positionOf(system, members.front()), positionOf(system, members.back()));
  EXPECT_NEAR(d1, d0, 0.01 * d0);
  float lowest = 1e30f;
  for (ParticleHandle h : members) {
    ASSERT_TRUE(std::isfinite(system.position(h).x) && std::isfinite(system.position(h).y));
    lowest = std::min(lowest, system.position(h).y);
  }
  EXPECT_GT(lowest, 0.0f) << "the box went through the floor";
  EXPECT_LT(lowest, 1.0f) << "the box did not fall";
}

TEST(GroupMaterials, SolidDepthIsZeroOnTheSurfaceAndGrowsInside) {
  ParticleSystem system = emptySystem({0.0f, 0.0f});
  const GroupHandle g = addBox(system, 0.5f, 0.5f, {0.0f, 0.0f}, 0, kSolidParticleGroup);
  system.step(kTimeStep, 1);
  EXPECT_EQ(system.profile().runs("depth"), 1u);
  const auto& p = detail::TestAccess::state(system).particles;
  float centreDepth = -1.0f, maxEdgeDepth = 0.0f;
  double centreDistance = 1e30;
  for (ParticleHandle h : system.groupParticles(g)) {
    const std::uint32_t i = system.indexOf(h);
    const Vec2 x = system.position(h);
    const float toSurface = 0.5f - std::max(std::abs(x.x), std::abs(x.y));
    if (toSurface < 0.5f * kStride) maxEdgeDepth = std::max(maxEdgeDepth, p.depth[i]);
    const double r = std::hypot(x.x, x.y);
    if (r < centreDistance) centreDistance = r, centreDepth = p.depth[i];
    // Depth measures the lattice distance to the surface layer: never more than the distance.
    EXPECT_LE(p.depth[i], toSurface + 0.01f);
  }
  EXPECT_EQ(maxEdgeDepth, 0.0f);
  EXPECT_GT(centreDepth, 0.35f);
  // A second step does not recompute it.
  system.step(kTimeStep, 1);
  EXPECT_EQ(system.profile().runs("depth"), 0u);
}

TEST(GroupMaterials, OverlappingSolidGroupsArePushedApartByEjection) {
  double gap[2];
  for (int withEjection = 0; withEjection < 2; ++withEjection) {
    ParticleSystemDef def;
    def.radius = kRadius;
    def.gravity = {0.0f, 0.0f};
    def.ejectionStrength = withEjection ? 0.5f : 0.0f;
    ParticleSystem system(def);
    const GroupHandle a = addBox(system, 0.4f, 0.4f, {0.0f, 0.0f}, 0, kSolidParticleGroup);
    const GroupHandle b = addBox(system, 0.4f, 0.4f, {0.6f, 0.0f}, 0, kSolidParticleGroup);
    for (int k = 0; k < 5; ++k) system.step(kTimeStep, 3);
    auto meanX = [&](GroupHandle g) {
      double sum = 0;
      const auto members = system.groupParticles(g);
      for (ParticleHandle h : members) sum += system.position(h).x;
      return sum / static_cast<double>(members.size());
    };
    gap[withEjection] = meanX(b) - meanX(a);
  }
  EXPECT_GT(gap[1], gap[0] + 0.01) << "ejection should separate the solids faster than pressure alone";
}

// Pairs as sets of particle handles, to check they follow their particles.
std::set<std::pair<std::uint32_t, std::uint32_t>> pairHandles(const ParticleSystem& system) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> out;
  const auto pairs = system.pairs();
  for (std::size_t k = 0; k < pairs.a.size(); ++k) {
    std::uint32_t ha = system.handleAt(pairs.a[k]).slot, hb = system.handleAt(pairs.b[k]).slot;
    out.emplace(std::min(ha, hb), std::max(ha, hb));
  }
  return out;
}

// Mean |length - rest length| / rest length of the spring pairs, as the buffers are now.
double meanSpringStrain(const ParticleSystem& system) {
  const auto pairs = system.pairs();
  double sum = 0;
  for (std::size_t k = 0; k < pairs.a.size(); ++k) {
    const double len = std::hypot(system.positionX()[pairs.a[k]] - system.positionX()[pairs.b[k]],
                                  system.positionY()[pairs.a[k]] - system.positionY()[pairs.b[k]]);
    sum += std::abs(len - pairs.restLength[k]) / pairs.restLength[k];
  }
  return sum / static_cast<double>(pairs.a.size());
}

// Axis-neighbour springs have no shear stiffness, so a spring block sags (as LiquidFun's
// does) but holds together where the same water block spreads over the floor. Its width is
// set more by the sagging than by the springs' strength; their lengths show the strength:
// the mean strain grows about as 1 / springStrength (4.9% at the default, 25% at a tenth).
TEST(GroupMaterials, SpringPairsFollowTheirParticlesAndKeepTheirLength) {
  float width[2];
  for (int spring = 0; spring < 2; ++spring) {
    scenes::WaterBoxOptions o;
    o.boxWidth = 3.0f, o.boxHeight = 2.0f, o.waterWidth = 0.15f, o.waterHeight = 0.15f;
    ParticleSystem system = scenes::makeWaterBox(o);
    const GroupHandle g = addBox(system, 0.3f, 0.3f, {1.5f, 1.0f}, spring ? std::uint32_t{kSpringParticle} : 0u);
    // One pair per two members closer than a diameter (brute force).
    std::size_t close = 0;
    const auto members = system.groupParticles(g);
    for (std::size_t i = 0; i < members.size(); ++i)
      for (std::size_t j = i + 1; j < members.size(); ++j)
        close += distance(system.position(members[i]), system.position(members[j])) < 2.0 * kRadius;
    EXPECT_EQ(system.pairs().a.size(), spring ? close : 0u);
    for (int k = 0; k < 120; ++k) system.step(kTimeStep, 3);
    width[spring] = groupWidth(system, g);
    if (spring) {
      EXPECT_LT(meanSpringStrain(system), 0.1);
    }
  }
  EXPECT_LT(width[1], 0.5f * width[0]);
}

// The springs run beside the elastic triads only while no particle is in both; joining the
// blocks, or one block with both flags, links them.
TEST(GroupMaterials, SpringsRunBesideElasticTriadsOnlyWhileTheyShareNoParticle) {
  ParticleSystem apart = emptySystem({0.0f, 0.0f}, 2);
  const GroupHandle springs = addBox(apart, 0.3f, 0.3f, {-0.3f - 0.5f * kStride, 0.0f}, kSpringParticle);
  const GroupHandle elastic = addBox(apart, 0.3f, 0.3f, {0.3f + 0.5f * kStride, 0.0f}, kElasticParticle);
  apart.step(kTimeStep, 3);
  EXPECT_EQ(apart.profile().springsBesideElastic, 3u);
  apart.joinGroups(springs, elastic);  // Pairs across the seam touch the elastic block.
  apart.step(kTimeStep, 3);
  EXPECT_EQ(apart.profile().springsBesideElastic, 0u);

  ParticleSystem both = emptySystem({0.0f, 0.0f}, 2);
  addBox(both, 0.3f, 0.3f, {0.0f, 0.0f}, kSpringParticle | kElasticParticle);
  both.step(kTimeStep, 3);
  EXPECT_EQ(both.profile().springsBesideElastic, 0u);
  EXPECT_EQ(both.profile().runs("spring"), 3u);
}

TEST(GroupMaterials, SpringPairsFollowTheirParticlesThroughTheSort) {
  scenes::WaterBoxOptions o;
  o.boxWidth = 2.0f, o.boxHeight = 2.0f, o.waterWidth = 0.2f, o.waterHeight = 0.2f;
  ParticleSystem system = scenes::makeWaterBox(o);
  addBox(system, 0.3f, 0.3f, {1.0f, 1.0f}, kSpringParticle, kSolidParticleGroup);
  const auto before = pairHandles(system);
  ASSERT_FALSE(before.empty());
  for (int k = 0; k < 120; ++k) system.step(kTimeStep, 3);
  EXPECT_EQ(pairHandles(system), before);
  const auto pairs = system.pairs();
  double worst = 0, mean = 0;
  for (std::size_t k = 0; k < pairs.a.size(); ++k) {
    const double len = std::hypot(system.positionX()[pairs.a[k]] - system.positionX()[pairs.b[k]],
                                  system.positionY()[pairs.a[k]] - system.positionY()[pairs.b[k]]);
    const double error = std::abs(len - pairs.restLength[k]) / pairs.restLength[k];
    worst = std::max(worst, error), mean += error;
  }
  mean /= static_cast<double>(pairs.a.size());
  EXPECT_LT(mean, 0.05);
  EXPECT_LT(worst, 0.3);
}

TEST(GroupMaterials, DestroyingParticlesDropsTheirPairsAndTriads) {
  ParticleSystem system = emptySystem({0.0f, 0.0f});
  addBox(system, 0.3f, 0.3f, {0.0f, 0.0f}, kSpringParticle | kElasticParticle);
  system.step(kTimeStep, 1);  // Reorder once.
  const std::size_t pairs0 = system.pairs().a.size(), triads0 = system.triads().a.size();
  ASSERT_GT(pairs0, 0u);
  ASSERT_GT(triads0, 0u);
  const Shape half = Shape::box(0.5f, 0.5f, {0.5f, 0.0f});  // x > 0
  const std::uint32_t removed = system.destroyParticlesInShape(half, Transform{});
  ASSERT_GT(removed, 0u);
  const auto pairs = system.pairs();
  EXPECT_LT(pairs.a.size(), pairs0);
  EXPECT_GT(pairs.a.size(), 0u);
  for (std::size_t k = 0; k < pairs.a.size(); ++k) {
    ASSERT_LT(pairs.a[k], system.particleCount());
    ASSERT_LT(pairs.b[k], system.particleCount());
    const double len = std::hypot(system.positionX()[pairs.a[k]] - system.positionX()[pairs.b[k]],
                                  system.positionY()[pairs.a[k]] - system.positionY()[pairs.b[k]]);
    EXPECT_NEAR(len, pairs.restLength[k], 0.02);
  }
  const auto triads = system.triads();
  EXPECT_LT(triads.a.size(), triads0);
  for (std::size_t k = 0; k < triads.a.size(); ++k) {
    ASSERT_LT(triads.a[k], system.particleCount());
    ASSERT_LT(triads.b[k], system.particleCount());
    ASSERT_LT(triads.c[k], system.particleCount());
  }
}

TEST(GroupMaterials, ElasticBlockKeepsItsShapeWhereWaterSpreads) {
  float width[2];
  for (int elastic = 0; elastic < 2; ++elastic) {
    scenes::WaterBoxOptions o;
    o.boxWidth = 3.0f, o.boxHeight = 2.0f, o.waterWidth = 0.15f, o.waterHeight = 0.15f;
    ParticleSystem system = scenes::makeWaterBox(o);
    const GroupHandle g = addBox(system, 0.3f, 0.3f, {1.5f, 0.5f}, elastic ? std::uint32_t{kElasticParticle} : 0u,
                                 elastic ? std::uint32_t{kSolidParticleGroup} : 0u);
    if (elastic) {
      EXPECT_GT(system.triads().a.size(), 0u);
    }
    for (int k = 0; k < 120; ++k) system.step(kTimeStep, 3);
    width[elastic] = groupWidth(system, g);
  }
  EXPECT_LT(width[1], 0.7f);
  EXPECT_GT(width[0], 1.0f);
}

// How far the front of a collapsing block runs in 0.75 s: viscous water about 60% as far
// as water (at a fifth of the default strength, 87%).
TEST(GroupMaterials, ViscousWaterSpreadsSlowerThanWater) {
  float run[2];
  for (int viscous = 0; viscous < 2; ++viscous) {
    scenes::WaterBoxOptions o;
    o.boxWidth = 3.0f, o.boxHeight = 2.0f, o.waterWidth = 0.15f, o.waterHeight = 0.15f;
    ParticleSystem system = scenes::makeWaterBox(o);
    const GroupHandle g = addBox(system, 0.3f, 0.45f, {0.5f, 0.5f}, viscous ? std::uint32_t{kViscousParticle} : 0u);
    const auto front = [&] {
      float x = -1e30f;
      for (ParticleHandle h : system.groupParticles(g)) x = std::max(x, system.position(h).x);
      return x;
    };
    const float start = front();
    for (int k = 0; k < 45; ++k) system.step(kTimeStep, 3);
    run[viscous] = front() - start;
  }
  EXPECT_LT(run[1], 0.7f * run[0]);
}

// 99th percentile of the heights of a group's particles.
float surfaceOf(const ParticleSystem& system, GroupHandle group) {
  std::vector<float> y;
  for (ParticleHandle h : system.groupParticles(group)) y.push_back(system.position(h).y);
  std::sort(y.begin(), y.end());
  return y[static_cast<std::size_t>(0.99 * static_cast<double>(y.size() - 1))];
}

// LiquidFun's measured effect (anchors: a settled 10k tank's surface at 1.04 of the lattice
// height with static pressure, 0.74 without): static pressure holds a tank up against its
// own weight; without it the layer sinks into itself.
TEST(GroupMaterials, StaticPressureHoldsASettledLayerUp) {
  float surface[2];
  float lattice = 0.0f;
  for (int withStatic = 0; withStatic < 2; ++withStatic) {
    scenes::WaterBoxOptions o;
    o.boxWidth = 2.0f, o.boxHeight = 2.0f, o.waterWidth = 0.1f, o.waterHeight = 0.1f;
    ParticleSystem system = scenes::makeWaterBox(o);
    const GroupHandle g = addBox(system, 0.95f, 0.4f, {1.0f, 0.45f},
                                 withStatic ? std::uint32_t{kStaticPressureParticle} : 0u);
    lattice = surfaceOf(system, g);
    for (int k = 0; k < 300; ++k) system.step(kTimeStep, 3);
    surface[withStatic] = surfaceOf(system, g);
    for (float v : system.velocityY()) ASSERT_TRUE(std::isfinite(v));
  }
  EXPECT_LT(surface[0], 0.9f * lattice) << "plain water should sink into itself";
  EXPECT_GT(surface[1], surface[0] + 0.1f * lattice);
  EXPECT_GT(surface[1], 0.9f * lattice);
  EXPECT_LT(surface[1], 1.1f * lattice);
}

}  // namespace
}  // namespace surge
