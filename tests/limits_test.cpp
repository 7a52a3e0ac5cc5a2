// The input bounds of surge/limits.h: a value beyond one is refused by name and changes
// nothing; values at the bounds, combined at their worst, step without NaN. The first test
// is the api_sequence_fuzz finding (docs/stability.md): a finite but huge time step made the
// step overflow into NaN.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "surge/error.h"
#include "surge/limits.h"
#include "surge/particle_system.h"
#include "test_access.h"

namespace surge {
namespace {

std::string messageOf(auto&& call) {
  try {
    call();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument) << e.what();
    return e.what();
  }
  return "(no error)";
}

void expectAllFinite(const ParticleSystem& system) {
  for (std::uint32_t i = 0; i < system.particleCount(); ++i) {
    ASSERT_TRUE(std::isfinite(system.positionX()[i]) && std::isfinite(system.positionY()[i]) &&
                std::isfinite(system.velocityX()[i]) && std::isfinite(system.velocityY()[i]))
        << "particle " << i;
  }
}

TEST(Limits, HugeTimeStepIsRefusedByNameAndChangesNothing) {
  ParticleSystem system{ParticleSystemDef{}};
  const ParticleHandle p = system.createParticle({});
  EXPECT_NE(messageOf([&] { system.step(3.4e38f, 2); }).find("kMaxTimeStep"), std::string::npos);
  EXPECT_NE(messageOf([&] { system.step(1e-7f, 2); }).find("kMinTimeStep"), std::string::npos);
  EXPECT_EQ(system.position(p).y, 0.0f);
  EXPECT_EQ(system.velocity(p).y, 0.0f);
  system.step(0.0f, 1);  // Zero is a no-op, as in LiquidFun.
  EXPECT_EQ(system.position(p).y, 0.0f);
}

TEST(Limits, DefFieldsBeyondTheirBoundsAreRefusedByName) {
  struct Case {
    const char* bound;
    void (*edit)(ParticleSystemDef&);
  };
  const Case cases[] = {
      {"kMaxRadius", [](ParticleSystemDef& d) { d.radius = 1.01e3f; }},
      {"kMinRadius", [](ParticleSystemDef& d) { d.radius = 0.99e-6f; }},
      {"kMaxDensity", [](ParticleSystemDef& d) { d.density = 1.01e6f; }},
      {"kMinDensity", [](ParticleSystemDef& d) { d.density = 0.99e-6f; }},
      {"kMaxStrength", [](ParticleSystemDef& d) { d.pressureStrength = 1.01e4f; }},
      {"kMaxStrength", [](ParticleSystemDef& d) { d.repulsiveStrength = 1e30f; }},
      {"kMaxAcceleration", [](ParticleSystemDef& d) { d.gravity = {0.0f, -2e8f}; }},
      // Each factor is allowed; their product is not.
      {"kMaxAcceleration", [](ParticleSystemDef& d) { d.gravity = {1e7f, 0.0f}, d.gravityScale = -20.0f; }},
      {"staticPressureIterations", [](ParticleSystemDef& d) { d.staticPressureIterations = 1025; }},
  };
  for (const Case& c : cases) {
    ParticleSystemDef def;
    c.edit(def);
    EXPECT_NE(messageOf([&] { validate(def); }).find(c.bound), std::string::npos) << c.bound;
  }
}

TEST(Limits, ParticleValuesBeyondTheirBoundsAreRefusedByName) {
  ParticleSystemDef def;
  def.radius = 0.5f;  // The grid extent is 2^30 diameters: 2^30 m.
  ParticleSystem system(def);
  const ParticleHandle p = system.createParticle({});
  ParticleDef far;
  far.position = {0.0f, 1.1f * kGridExtent};
  EXPECT_NE(messageOf([&] { system.createParticle(far); }).find("kGridExtent"), std::string::npos);
  ParticleDef fast;
  fast.velocity = {1.1e8f, 0.0f};
  EXPECT_NE(messageOf([&] { system.createParticle(fast); }).find("kMaxSpeed"), std::string::npos);
  EXPECT_NE(messageOf([&] { system.setPosition(p, {-1.1f * kGridExtent, 0.0f}); }).find("kGridExtent"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { system.setVelocity(p, {8e7f, 8e7f}); }).find("kMaxSpeed"), std::string::npos);
  // A group spinning so fast that its rim would move faster than kMaxSpeed.
  const Shape disc = Shape::circle({0.0f, 0.0f}, 10.0f);
  ParticleGroupDef spinning;
  spinning.shape = &disc;
  spinning.angularVelocity = 2e7f;
  EXPECT_NE(messageOf([&] { system.createGroup(spinning); }).find("kMaxSpeed"), std::string::npos);
  ParticleGroupDef strong;
  strong.shape = &disc;
  strong.strength = 2e4f;
  EXPECT_NE(messageOf([&] { system.createGroup(strong); }).find("kMaxStrength"), std::string::npos);
  // Nothing was added or moved by the refusals.
  EXPECT_EQ(system.particleCount(), 1u);
  EXPECT_EQ(system.position(p).x, 0.0f);
  EXPECT_EQ(system.velocity(p).x, 0.0f);
}

TEST(Limits, ShrinkingTheRadiusMayNotLeaveAParticleBeyondTheGrid) {
  ParticleSystemDef def;
  def.radius = 0.5f;
  ParticleSystem system(def);
  ParticleDef far;
  far.position = {0.5f * kGridExtent, 0.0f};  // Half the extent at D = 1 m.
  system.createParticle(far);
  system.setRadius(0.3f);  // Still within: 0.5 / 0.6 of the extent.
  EXPECT_NE(messageOf([&] { system.setRadius(0.2f); }).find("kGridExtent"), std::string::npos);
  EXPECT_EQ(system.def().radius, 0.3f);
}

// The worst corner of the bounds: the largest particles, densest, strongest, under the
// largest acceleration, for the longest step, every material, at the largest speed.
TEST(Limits, ValuesAtTheBoundsStepWithoutNaN) {
  for (const bool longStep : {true, false}) {
    ParticleSystemDef def;
    def.radius = longStep ? kMaxRadius : kMinRadius;
    def.density = longStep ? kMaxDensity : kMinDensity;
    def.gravity = {0.0f, -kMaxAcceleration};
    for (float* strength : {&def.pressureStrength, &def.dampingStrength, &def.elasticStrength, &def.springStrength,
                            &def.viscousStrength, &def.surfaceTensionPressureStrength,
                            &def.surfaceTensionNormalStrength, &def.repulsiveStrength, &def.powderStrength,
                            &def.ejectionStrength, &def.staticPressureStrength, &def.staticPressureRelaxation,
                            &def.colorMixingStrength})
      *strength = kMaxStrength;
    def.threadCount = 2;
    ParticleSystem system(def);
    const Shape box = Shape::box(8.0f * def.radius, 8.0f * def.radius);
    ParticleGroupDef group;
    group.shape = &box;
    group.flags = kAllParticleFlags & ~(kZombieParticle | kWallParticle);
    group.strength = kMaxStrength;
    group.linearVelocity = {kMaxSpeed * 0.7f, -kMaxSpeed * 0.7f};
    system.createGroup(group);
    ParticleDef still;
    still.position = {0.0f, -40.0f * def.radius};
    system.createParticle(still);
    for (int step = 0; step < 4; ++step) {
      system.step(longStep ? kMaxTimeStep : kMinTimeStep, longStep ? 1 : 1024);
      expectAllFinite(system);
    }
  }
}

// Under the speed limit a particle moves about a diameter per substep, and at 2^30 diameters
// floats step by 64-128 diameters, so only a push (a body's, say) carries one beyond the
// edge; the test puts it there directly.
TEST(Limits, AParticleCarriedBeyondTheGridIsStoppedAtItsEdge) {
  ParticleSystemDef def;
  def.radius = 0.5f;  // D = 1 m: the edge is at 2^30 m.
  def.gravity = {0.0f, 0.0f};
  ParticleSystem system(def);
  ParticleDef outward;
  outward.velocity = {30.0f, -30.0f};
  const ParticleHandle p = system.createParticle(outward);
  const ParticleHandle q = system.createParticle({});
  detail::ParticleStore& store = detail::TestAccess::state(system).particles;
  store.positionX[0] = 4.0f * kGridExtent, store.positionY[0] = -3.0f * kGridExtent;
  system.step(1.0f / 60.0f, 3);
  EXPECT_EQ(system.profile().particlesStoppedAtGridEdge, 1u);
  EXPECT_EQ(system.position(p).x, kGridExtent);
  EXPECT_EQ(system.position(p).y, -kGridExtent);
  EXPECT_EQ(system.velocity(p).x, 0.0f);
  EXPECT_EQ(system.velocity(p).y, 0.0f);
  EXPECT_EQ(system.position(q).x, 0.0f);
  system.step(1.0f / 60.0f, 3);
  EXPECT_EQ(system.profile().particlesStoppedAtGridEdge, 0u) << "it stays within";
  expectAllFinite(system);
}

}  // namespace
}  // namespace surge
