// Forces, impulses and pause: momentum changes by exactly what was applied, refusals change
// nothing, the externalForces stage runs only when a force is pending, and a paused system
// stands still.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "surge/error.h"
#include "surge/particle_system.h"

namespace surge {
namespace {

constexpr float kDt = 1.0f / 60.0f;

ParticleSystemDef weightless() {
  ParticleSystemDef def;
  def.radius = 0.05f;
  def.density = 2.0f;
  def.gravity = {0.0f, 0.0f};
  return def;
}

float massOf(const ParticleSystem& s) {
  const float stride = 0.75f * 2.0f * s.def().radius;
  return s.def().density * stride * stride;
}

ParticleDef at(Vec2 position) {
  ParticleDef d;
  d.position = position;
  return d;
}

Vec2 momentum(const ParticleSystem& s) {
  double x = 0.0, y = 0.0;
  for (std::uint32_t i = 0; i < s.particleCount(); ++i) x += s.velocityX()[i], y += s.velocityY()[i];
  const double m = massOf(s);
  return {static_cast<float>(m * x), static_cast<float>(m * y)};
}

std::uint32_t forceStageRuns(const ParticleSystem& s) { return s.profile().runs("externalForces"); }

TEST(Forces, AForceChangesMomentumByForceTimesTheStep) {
  ParticleSystem s(weightless());
  const ParticleHandle p = s.createParticle(at({0.0f, 0.0f}));
  s.applyForce(p, {3.0f, -1.0f});
  s.applyForce(p, {1.0f, 0.0f});  // Forces add up until the step.
  s.step(kDt, 3);
  EXPECT_EQ(forceStageRuns(s), 1u);
  const Vec2 v = s.velocity(p);
  EXPECT_NEAR(massOf(s) * v.x, 4.0f * kDt, 1e-6f * 4.0f * kDt);
  EXPECT_NEAR(massOf(s) * v.y, -1.0f * kDt, 1e-6f * kDt);
  // Gone after one step.
  s.step(kDt, 3);
  EXPECT_EQ(forceStageRuns(s), 0u);
  EXPECT_EQ(s.velocity(p).x, v.x);
}

TEST(Forces, AGroupForceIsSharedAndMovesTheWholeGroup) {
  ParticleSystem s(weightless());
  const Shape box = Shape::box(0.3f, 0.2f);
  ParticleGroupDef g;
  g.shape = &box;
  const GroupHandle group = s.createGroup(g);
  const std::uint32_t n = s.particleCount();
  ASSERT_GT(n, 20u);
  s.step(kDt, 3);  // Settle the lattice's own contacts first; they conserve momentum.
  const Vec2 before = momentum(s);
  const Vec2 force{5.0f, 2.0f};
  s.applyForce(group, force);
  s.step(kDt, 3);
  const Vec2 after = momentum(s);
  // Pressure and damping between the particles exchange momentum in equal and opposite
  // pairs: only float rounding is added.
  EXPECT_NEAR(after.x - before.x, force.x * kDt, 1e-4f * force.x * kDt);
  EXPECT_NEAR(after.y - before.y, force.y * kDt, 1e-4f * force.y * kDt);
}

TEST(Forces, ImpulsesActAtOnce) {
  ParticleSystem s(weightless());
  const ParticleHandle p = s.createParticle(at({0.0f, 0.0f}));
  const ParticleHandle q = s.createParticle(at({5.0f, 0.0f}));
  s.applyLinearImpulse(p, {0.02f, 0.0f});
  EXPECT_NEAR(massOf(s) * s.velocity(p).x, 0.02f, 1e-8f);
  const ParticleHandle both[] = {p, q};
  s.applyLinearImpulse(both, {0.0f, 0.04f});  // Shared: each gets half.
  EXPECT_NEAR(massOf(s) * s.velocity(p).y, 0.02f, 1e-8f);
  EXPECT_NEAR(massOf(s) * s.velocity(q).y, 0.02f, 1e-8f);
  const Vec2 total = momentum(s);
  EXPECT_NEAR(total.x, 0.02f, 1e-8f);
  EXPECT_NEAR(total.y, 0.04f, 1e-8f);
}

TEST(Forces, WallParticlesStayStillAndDestroyedParticlesDropTheirForce) {
  ParticleSystem s(weightless());
  ParticleDef wall = at({0.0f, 0.0f});
  wall.flags = kWallParticle;
  const ParticleHandle w = s.createParticle(wall);
  const ParticleHandle p = s.createParticle(at({3.0f, 0.0f}));
  const ParticleHandle q = s.createParticle(at({6.0f, 0.0f}));
  s.applyForce(w, {1.0f, 0.0f});
  s.applyLinearImpulse(w, {1.0f, 0.0f});
  s.applyForce(p, {1.0f, 0.0f});
  s.applyForce(q, {1.0f, 0.0f});
  s.destroyParticle(p);
  s.step(kDt, 1);
  EXPECT_EQ(s.velocity(w).x, 0.0f);
  EXPECT_FALSE(s.isValid(p));
  EXPECT_NEAR(massOf(s) * s.velocity(q).x, kDt, 1e-6f * kDt);
}

TEST(Forces, BadForcesAndHandlesAreRefusedAndChangeNothing) {
  ParticleSystem s(weightless());
  const ParticleHandle p = s.createParticle(at({0.0f, 0.0f}));
  const ParticleHandle gone = s.createParticle(at({2.0f, 0.0f}));
  s.destroyParticle(gone);
  s.step(kDt, 1);
  const float nan = std::nanf("");
  EXPECT_THROW(s.applyForce(p, {nan, 0.0f}), Error);
  EXPECT_THROW(s.applyForce(p, {0.0f, 1e30f}), Error);  // Finite, beyond kMaxAcceleration x mass.
  EXPECT_THROW(s.applyLinearImpulse(p, {1e30f, 0.0f}), Error);
  const ParticleHandle mixed[] = {p, gone};
  try {
    s.applyForce(mixed, {1.0f, 0.0f});
    ADD_FAILURE() << "a stale handle was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidHandle);
  }
  EXPECT_THROW(s.applyLinearImpulse(mixed, {1.0f, 0.0f}), Error);
  EXPECT_THROW(s.applyForce(GroupHandle{77, 1}, {1.0f, 0.0f}), Error);
  s.step(kDt, 1);
  EXPECT_EQ(forceStageRuns(s), 0u) << "nothing was left pending";
  EXPECT_EQ(s.velocity(p).x, 0.0f);
  EXPECT_EQ(s.velocity(p).y, 0.0f);
}

TEST(Pause, APausedSystemStandsStill) {
  ParticleSystemDef def = weightless();
  def.gravity = {0.0f, -10.0f};
  ParticleSystem s(def);
  const Shape box = Shape::box(0.3f, 0.3f);
  ParticleGroupDef g;
  g.shape = &box;
  s.createGroup(g);
  s.step(kDt, 3);
  const std::vector<float> x(s.positionY().begin(), s.positionY().end());
  const std::vector<float> v(s.velocityY().begin(), s.velocityY().end());
  const double time = s.time();
  s.setPaused(true);
  EXPECT_TRUE(s.paused());
  for (int k = 0; k < 5; ++k) s.step(kDt, 3);
  EXPECT_EQ(std::vector<float>(s.positionY().begin(), s.positionY().end()), x);
  EXPECT_EQ(std::vector<float>(s.velocityY().begin(), s.velocityY().end()), v);
  EXPECT_EQ(s.time(), time);
  EXPECT_THROW(s.step(-1.0f, 3), Error) << "arguments are still checked";
  s.setPaused(false);
  s.step(kDt, 3);
  EXPECT_NE(std::vector<float>(s.positionY().begin(), s.positionY().end()), x);
}

}  // namespace
}  // namespace surge
