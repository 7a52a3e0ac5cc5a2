// The body sides of viscous, powder and extra damping (body_solve.h), against their
// formulas on one contact, with momentum kept between particle and body; then through the
// bridge, each acting only for particles with its flag.
#include <box2d/b2_body.h>
#include <box2d/b2_edge_shape.h>
#include <box2d/b2_fixture.h>
#include <box2d/b2_polygon_shape.h>
#include <box2d/b2_world.h>
#include <gtest/gtest.h>

#include <cmath>

#include "body_solve.h"
#include "surge/box2d/bridge.h"
#include "surge/particle_flags.h"

namespace surge {
namespace {

constexpr float kParticleMass = 0.5f;

// One particle at the origin touching one dynamic body centred at (0, 1) (normal +y,
// particle into body), both given velocities.
struct OneContact {
  float x = 0.0f, y = 0.0f, vx = 0.0f, vy = 0.0f;
  std::uint32_t flags = 0;
  CoupledBodies bodies;
  BodyContacts contacts;

  OneContact(std::uint32_t particleFlags, float weight, Vec2 particleVelocity, Vec2 bodyVelocity, float bodySpin) {
    flags = particleFlags, vx = particleVelocity.x, vy = particleVelocity.y;
    bodies.resize(1);
    bodies.centerX[0] = 0.0f, bodies.centerY[0] = 1.0f;
    bodies.velocityX[0] = bodyVelocity.x, bodies.velocityY[0] = bodyVelocity.y;
    bodies.angularVelocity[0] = bodySpin;
    bodies.inverseMass[0] = 0.5f, bodies.inverseInertia[0] = 0.25f;
    // Effective mass along the normal: r = (0, -1) is parallel to n, so no turning term.
    const float mass = 1.0f / (1.0f / kParticleMass + bodies.inverseMass[0]);
    contacts.push(0, 0, weight, {0.0f, 1.0f}, mass);
  }
  detail::ParticleArrays arrays() { return {&x, &y, &vx, &vy, &flags}; }
  // Total linear momentum of particle and body.
  Vec2 momentum() const {
    return {kParticleMass * vx + bodies.velocityX[0] / bodies.inverseMass[0],
            kParticleMass * vy + bodies.velocityY[0] / bodies.inverseMass[0]};
  }
  // Angular momentum about the origin (the contact point), where the impulses act.
  float angularMomentum() const {
    const float m = 1.0f / bodies.inverseMass[0];
    return m * (bodies.centerX[0] * bodies.velocityY[0] - bodies.centerY[0] * bodies.velocityX[0]) +
           bodies.angularVelocity[0] / bodies.inverseInertia[0];
  }
};

void expectMomentumKept(const Vec2 before, const OneContact& c) {
  EXPECT_NEAR(c.momentum().x, before.x, 1e-6);
  EXPECT_NEAR(c.momentum().y, before.y, 1e-6);
}

TEST(BodyMaterials, ViscousPullsTheParticleTowardsTheBodysVelocityAtIt) {
  // Body moves at (1, 0) and spins at 0.5 about (0, 1): at the origin its material moves at
  // (1 + 0.5, 0).
  OneContact c(kViscousParticle, 0.6f, {0.0f, 0.2f}, {1.0f, 0.0f}, 0.5f);
  const Vec2 before = c.momentum();
  const float angularBefore = c.angularMomentum();
  const float m = c.contacts.mass[0], s = 0.25f * 0.6f;
  const Vec2 relative = {1.5f, -0.2f};
  detail::solveBodyViscous(c.contacts, c.arrays(), c.bodies, 0.25f, 1.0f / kParticleMass);
  EXPECT_NEAR(c.vx, s * m * relative.x / kParticleMass, 1e-6);
  EXPECT_NEAR(c.vy, 0.2f + s * m * relative.y / kParticleMass, 1e-6);
  expectMomentumKept(before, c);
  EXPECT_NEAR(c.angularMomentum(), angularBefore, 1e-5);
}

TEST(BodyMaterials, ViscousNeverReversesTheRelativeVelocity) {
  // Strength x weight = 5: capped at 1, the particle and body meet at a common velocity
  // (the contact's effective mass), no further.
  OneContact c(kViscousParticle, 2.0f, {0.0f, 0.0f}, {1.0f, 0.0f}, 0.0f);
  c.bodies.inverseInertia[0] = 0.0f;  // The contact's mass is along the normal: no turning.
  detail::solveBodyViscous(c.contacts, c.arrays(), c.bodies, 2.5f, 1.0f / kParticleMass);
  EXPECT_NEAR(c.bodies.pointVelocity(0, {0.0f, 0.0f}).x - c.vx, 0.0f, 1e-6);
}

TEST(BodyMaterials, PowderPushesApartAboveItsMinimumWeight) {
  const float impulse = 0.5f * 6.0f;  // powderStrength v_c
  for (float w : {0.2f, 0.25f, 0.7f}) {
    SCOPED_TRACE(w);
    OneContact c(kPowderParticle, w, {0.0f, 0.0f}, {0.0f, 0.0f}, 0.0f);
    const Vec2 before = c.momentum();
    detail::solveBodyPowder(c.contacts, c.arrays(), c.bodies, impulse, 1.0f / kParticleMass);
    const float expected = w > 0.25f ? -impulse * c.contacts.mass[0] * (w - 0.25f) / kParticleMass : 0.0f;
    EXPECT_NEAR(c.vy, expected, 1e-6);  // Away from the body (the normal points into it).
    EXPECT_EQ(c.vx, 0.0f);
    expectMomentumKept(before, c);
  }
}

TEST(BodyMaterials, ExtraDampingHalvesTheClosingSpeedOnlyWhenClosing) {
  for (float approach : {0.8f, -0.8f}) {
    SCOPED_TRACE(approach);
    OneContact c(kStaticPressureParticle, 0.5f, {0.3f, approach}, {0.0f, 0.0f}, 0.0f);
    const Vec2 before = c.momentum();
    detail::solveBodyExtraDamping(c.contacts, c.arrays(), c.bodies, 1.0f / kParticleMass);
    const float vn = -approach;  // (v_body - v_particle) . n
    const float expected = approach > 0 ? approach + 0.5f * c.contacts.mass[0] * vn / kParticleMass : approach;
    EXPECT_NEAR(c.vy, expected, 1e-6);
    EXPECT_EQ(c.vx, 0.3f);  // Normal only.
    expectMomentumKept(before, c);
  }
}

TEST(BodyMaterials, EachTermActsOnlyOnParticlesWithItsFlag) {
  for (std::uint32_t flags : {kWaterParticle, kTensileParticle}) {
    OneContact c(flags, 0.7f, {0.3f, 0.8f}, {1.0f, 0.0f}, 0.5f);
    detail::solveBodyViscous(c.contacts, c.arrays(), c.bodies, 0.25f, 1.0f / kParticleMass);
    detail::solveBodyPowder(c.contacts, c.arrays(), c.bodies, 3.0f, 1.0f / kParticleMass);
    detail::solveBodyExtraDamping(c.contacts, c.arrays(), c.bodies, 1.0f / kParticleMass);
    EXPECT_EQ(c.vx, 0.3f);
    EXPECT_EQ(c.vy, 0.8f);
    EXPECT_EQ(c.bodies.velocityX[0], 1.0f);
  }
}

// Through the bridge: a particle sliding along a static floor without gravity keeps its
// speed along the floor as water (pressure and damping act along the normal only) and
// loses it as viscous fluid.
float slidingSpeedAfter(std::uint32_t flags, int steps) {
  b2World world(b2Vec2(0.0f, 0.0f));
  b2BodyDef groundDef;
  b2Body* ground = world.CreateBody(&groundDef);
  b2EdgeShape edge;
  edge.SetTwoSided({-50.0f, 0.0f}, {50.0f, 0.0f});
  ground->CreateFixture(&edge, 0.0f);
  ParticleSystemDef def;
  def.radius = 0.05f;
  def.gravity = {0.0f, 0.0f};
  ParticleSystem particles(def);
  ParticleDef particle;
  particle.flags = flags;
  particle.position = {0.0f, 0.07f};
  particle.velocity = {1.0f, 0.0f};
  const ParticleHandle handle = particles.createParticle(particle);
  box2d::Bridge bridge(particles, world);
  for (int i = 0; i < steps; ++i) bridge.step(1.0f / 60.0f, 8, 3, 1);
  return particles.velocity(handle).x;
}

TEST(BodyMaterials, ViscousFluidDragsAlongAFloorAndWaterDoesNot) {
  EXPECT_FLOAT_EQ(slidingSpeedAfter(kWaterParticle, 10), 1.0f);
  const float viscous = slidingSpeedAfter(kViscousParticle, 10);
  EXPECT_LT(viscous, 0.5f);
  EXPECT_GE(viscous, 0.0f);
}

// A dynamic box over a stream of viscous fluid is carried along; over water it is not.
float boxSpeedInStream(std::uint32_t flags) {
  b2World world(b2Vec2(0.0f, 0.0f));
  b2BodyDef boxDef;
  boxDef.type = b2_dynamicBody;
  b2Body* box = world.CreateBody(&boxDef);
  b2PolygonShape square;
  square.SetAsBox(0.3f, 0.3f);
  box->CreateFixture(&square, 1.0f);
  ParticleSystemDef def;
  def.radius = 0.05f;
  def.gravity = {0.0f, 0.0f};
  ParticleSystem particles(def);
  // A row of particles along the box's bottom face, touching it, sliding at 1 m/s.
  for (int i = 0; i < 7; ++i) {
    ParticleDef particle;
    particle.flags = flags;
    particle.position = {-0.3f + 0.1f * float(i), -0.37f};
    particle.velocity = {1.0f, 0.0f};
    particles.createParticle(particle);
  }
  box2d::Bridge bridge(particles, world);
  for (int i = 0; i < 3; ++i) bridge.step(1.0f / 60.0f, 8, 3, 1);
  return box->GetLinearVelocity().x;
}

TEST(BodyMaterials, ViscousFluidCarriesADynamicBody) {
  const float water = boxSpeedInStream(kWaterParticle), viscous = boxSpeedInStream(kViscousParticle);
  EXPECT_LT(std::abs(water), 1e-3f);  // The corner particles push a little along x.
  EXPECT_GT(viscous, 0.01f) << water;
}

}  // namespace
}  // namespace surge
