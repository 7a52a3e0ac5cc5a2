// The setters between steps take effect from the next step: gravity and its scale (free
// fall, v = g t and y = y0 + g dt^2 n (n + 1) / 2 in substeps of dt, semi-implicit Euler),
// damping (a head-on pair, pressure.h's formula) and the radius (which pairs touch, and how
// much). Their refusals: particle_api_test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "surge/particle_system.h"

namespace surge {
namespace {

constexpr float kRadius = 0.05f;
constexpr float kTimeStep = 1.0f / 60.0f;

ParticleSystem systemWith(Vec2 gravity) {
  ParticleSystemDef def;
  def.radius = kRadius;
  def.gravity = gravity;
  return ParticleSystem(def);
}

ParticleHandle add(ParticleSystem& system, Vec2 position, Vec2 velocity = {}) {
  ParticleDef p;
  p.position = position;
  p.velocity = velocity;
  return system.createParticle(p);
}

// One lone particle falling for `steps` steps of `substeps` substeps under gravity g
// (already scaled): its velocity and position against the free fall's.
void expectFreeFall(const ParticleSystem& system, ParticleHandle h, Vec2 start, Vec2 g, int steps, int substeps) {
  const double dt = double{kTimeStep} / substeps;
  const double n = double(steps) * substeps;
  const double t = n * dt, drop = dt * dt * n * (n + 1.0) / 2.0;
  const Vec2 v = system.velocity(h), p = system.position(h);
  EXPECT_NEAR(v.x, g.x * t, 1e-5 + 1e-4 * std::abs(g.x * t));
  EXPECT_NEAR(v.y, g.y * t, 1e-5 + 1e-4 * std::abs(g.y * t));
  EXPECT_NEAR(p.x, start.x + g.x * drop, 1e-5 + 1e-4 * std::abs(g.x * drop));
  EXPECT_NEAR(p.y, start.y + g.y * drop, 1e-5 + 1e-4 * std::abs(g.y * drop));
}

TEST(Settings, SetGravityAndGravityScaleChangeTheFreeFall) {
  const Vec2 start{1.0f, 2.0f};
  struct Case {
    const char* name;
    Vec2 gravity;
    float scale;
  };
  const Case cases[] = {{"default", {0.0f, -10.0f}, 1.0f},
                        {"setGravity", {3.0f, -4.0f}, 1.0f},
                        {"setGravityScale", {0.0f, -10.0f}, 0.5f},
                        {"both, scale negative", {-2.0f, 6.0f}, -0.75f}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    ParticleSystem system = systemWith({0.0f, -10.0f});
    const ParticleHandle h = add(system, start);
    if (c.gravity.x != 0.0f || c.gravity.y != -10.0f) system.setGravity(c.gravity);
    if (c.scale != 1.0f) system.setGravityScale(c.scale);
    EXPECT_EQ(system.def().gravity.x, c.gravity.x);
    EXPECT_EQ(system.def().gravity.y, c.gravity.y);
    EXPECT_EQ(system.def().gravityScale, c.scale);
    for (int k = 0; k < 12; ++k) system.step(kTimeStep, 3);
    expectFreeFall(system, h, start, {c.scale * c.gravity.x, c.scale * c.gravity.y}, 12, 3);
  }
}

TEST(Settings, GravityChangedBetweenStepsActsFromTheNextStep) {
  ParticleSystem system = systemWith({0.0f, -10.0f});
  const ParticleHandle h = add(system, {0.0f, 0.0f});
  for (int k = 0; k < 6; ++k) system.step(kTimeStep, 2);
  const Vec2 v0 = system.velocity(h);
  EXPECT_NEAR(v0.y, -10.0 * 6 * kTimeStep, 1e-5);
  system.setGravity({5.0f, 0.0f});
  system.setGravityScale(2.0f);
  for (int k = 0; k < 6; ++k) system.step(kTimeStep, 2);
  const Vec2 v1 = system.velocity(h);
  EXPECT_NEAR(v1.x, 2.0 * 5.0 * 6 * kTimeStep, 1e-5);
  EXPECT_NEAR(v1.y, v0.y, 1e-6) << "no vertical gravity after the change";
}

// Head on at +-u, closer than a diameter (weight w < 1: no pressure): damping takes
// max(dampingStrength w, min(2 u / v_c, 0.5)) of the closing speed 2 u from each.
TEST(Settings, SetDampingChangesTheDampingOfAHeadOnPair) {
  const double d = 0.06, u = 0.5, w = 1.0 - d / (2.0 * kRadius);
  const double criticalVelocity = 2.0 * kRadius / kTimeStep;
  for (float damping : {1.0f, 0.7f, 0.0f}) {
    SCOPED_TRACE(damping);
    ParticleSystem system = systemWith({0.0f, 0.0f});
    const ParticleHandle a = add(system, {0.0f, 0.0f}, {float(u), 0.0f});
    const ParticleHandle b = add(system, {float(d), 0.0f}, {float(-u), 0.0f});
    if (damping != 1.0f) system.setDamping(damping);
    EXPECT_EQ(system.def().dampingStrength, damping);
    system.step(kTimeStep, 1);
    const double share = std::max(damping * w, std::min(2.0 * u / criticalVelocity, 0.5));
    EXPECT_NEAR(system.velocity(a).x, u * (1.0 - 2.0 * share), 1e-5);
    EXPECT_NEAR(system.velocity(b).x, -u * (1.0 - 2.0 * share), 1e-5);
  }
}

// Two particles 1.5 radii apart: apart at radius r, touching at radius 2 r with weight
// 1 - d / (4 r).
TEST(Settings, SetRadiusChangesWhichParticlesTouch) {
  ParticleSystem system = systemWith({0.0f, 0.0f});
  const float d = 1.5f * 2.0f * kRadius;
  add(system, {0.0f, 0.0f});
  add(system, {d, 0.0f});
  system.step(kTimeStep, 1);
  EXPECT_TRUE(system.contacts().a.empty());
  EXPECT_EQ(system.weights()[0], 0.0f);
  system.setRadius(2.0f * kRadius);
  EXPECT_EQ(system.def().radius, 2.0f * kRadius);
  system.step(kTimeStep, 1);
  const ParticleSystem::ContactList contacts = system.contacts();
  ASSERT_EQ(contacts.a.size(), 1u);
  const float expected = 1.0f - d / (4.0f * kRadius);
  EXPECT_NEAR(contacts.weight[0], expected, 1e-6f);
  EXPECT_NEAR(system.weights()[0], expected, 1e-6f);
  // A group made now is filled at the new lattice pitch, 0.75 D = 0.15 m.
  const Shape box = Shape::box(0.3f, 0.3f);
  ParticleGroupDef group;
  group.shape = &box;
  group.position = {5.0f, 5.0f};
  const std::vector<ParticleHandle> members = system.groupParticles(system.createGroup(group));
  ASSERT_GT(members.size(), 4u);
  double closest = 1e30;
  for (std::size_t i = 0; i < members.size(); ++i) {
    for (std::size_t j = i + 1; j < members.size(); ++j) {
      const Vec2 p = system.position(members[i]), q = system.position(members[j]);
      closest = std::min(closest, std::hypot(double{p.x} - q.x, double{p.y} - q.y));
    }
  }
  EXPECT_NEAR(closest, 0.75 * 4.0 * kRadius, 1e-5);
}

}  // namespace
}  // namespace surge

namespace surge {
namespace {

// Two twins differ only in one setting: the scene must come out different, so the setter
// changed something measurable (and the same setting made at creation gives the same bits).
std::vector<float> afterSteps(ParticleSystem& s) {
  const Shape block = Shape::box(0.3f, 0.3f);
  ParticleGroupDef g;
  g.shape = &block, g.position = {0.0f, 0.5f}, g.flags = kViscousParticle | kTensileParticle;
  s.createGroup(g);
  for (int k = 0; k < 30; ++k) s.step(1.0f / 60.0f, 3);
  return {s.positionY().begin(), s.positionY().end()};
}

TEST(Settings, SetDefAppliesEveryFieldAsCreatingWithItWould) {
  ParticleSystemDef changed;
  changed.radius = 0.05f;
  changed.density = 3.0f;
  changed.pressureStrength = 0.2f;
  changed.viscousStrength = 0.6f;
  changed.surfaceTensionPressureStrength = 0.5f;
  ParticleSystemDef base;
  base.radius = 0.05f;
  ParticleSystem created(changed), set(base), untouched(base);
  set.setDef(changed);
  EXPECT_EQ(set.def().viscousStrength, 0.6f);
  EXPECT_EQ(set.def().density, 3.0f);
  const std::vector<float> a = afterSteps(created), b = afterSteps(set), c = afterSteps(untouched);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(Settings, SetDensityScalesTheMassAndSetDefRefusesWhatCannotApply) {
  ParticleSystemDef def;
  def.radius = 0.05f;
  ParticleSystem s(def);
  const Shape block = Shape::box(0.2f, 0.2f);
  ParticleGroupDef g;
  g.shape = &block;
  const GroupHandle group = s.createGroup(g);
  const float mass = s.groupInfo(group).mass;
  s.setDensity(2.0f);
  EXPECT_FLOAT_EQ(s.groupInfo(group).mass, 2.0f * mass);
  EXPECT_THROW(s.setDensity(-1.0f), Error);
  s.setStaticPressureIterations(3);
  EXPECT_EQ(s.def().staticPressureIterations, 3);
  s.setDestroyByAge(false);
  EXPECT_FALSE(s.def().destroyByAge);
  ParticleSystemDef tooSmall = s.def();
  tooSmall.maxCount = 3;
  tooSmall.viscousStrength = 0.9f;
  EXPECT_THROW(s.setDef(tooSmall), Error);
  EXPECT_EQ(s.def().viscousStrength, def.viscousStrength) << "refused as a whole";
  ParticleSystemDef bad = s.def();
  bad.threadCount = 0;
  EXPECT_THROW(s.setDef(bad), Error);
}

}  // namespace
}  // namespace surge
