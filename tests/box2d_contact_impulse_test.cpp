// The impulses of one particle-body contact, through the bridge, against LiquidFun's
// formulas (body_solve.h): a lone particle at distance d < D from a static edge's surface
// (Box2D's skin, b2_polygonRadius, around the segment), so its weight is the contact's
// w = 1 - d / D (below 1: no particle pressure), in one substep
// without gravity. Pressure pushes it away by dt / (density D) * pressureStrength * p_c * w^2;
// damping then takes max(dampingStrength w, min(u / v_c, 0.5)) of its speed u towards the
// edge. Non-default strengths, so the body stages are seen to read the def's.
#include <box2d/b2_body.h>
#include <box2d/b2_edge_shape.h>
#include <box2d/b2_fixture.h>
#include <box2d/b2_world.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "surge/box2d/bridge.h"

namespace surge {
namespace {

constexpr float kRadius = 0.05f;
constexpr double kDiameter = 2.0 * kRadius;
constexpr float kTimeStep = 1.0f / 60.0f;
constexpr double kCriticalVelocity = kDiameter / kTimeStep;

struct Result {
  double velocityX = 0, velocityY = 0;
};

// The skin of Box2D's edges and polygons.
const double kSkin = b2EdgeShape().m_radius;

// A particle d from the surface of the edge x = 0 heading for it at speed u; its velocity
// after one step.
Result afterOneStep(float pressureStrength, float dampingStrength, double d, double u) {
  b2World world(b2Vec2(0.0f, 0.0f));
  b2BodyDef groundDef;
  b2Body* ground = world.CreateBody(&groundDef);
  b2EdgeShape edge;
  edge.SetTwoSided({0.0f, -1.0f}, {0.0f, 1.0f});
  ground->CreateFixture(&edge, 0.0f);
  ParticleSystemDef def;
  def.radius = kRadius;
  def.gravity = {0.0f, 0.0f};
  def.pressureStrength = pressureStrength;
  def.dampingStrength = dampingStrength;
  ParticleSystem particles(def);
  ParticleDef particle;
  particle.position = {float(-d - kSkin), 0.0f};
  particle.velocity = {float(u), 0.0f};
  const ParticleHandle handle = particles.createParticle(particle);
  box2d::Bridge bridge(particles, world);
  bridge.step(kTimeStep, 8, 3, 1);
  EXPECT_EQ(particles.profile().bodyContactCount, 1u);
  const Vec2 v = particles.velocity(handle);
  return {v.x, v.y};
}

double pressurePush(double pressureStrength, double w) {
  const double criticalPressure = kCriticalVelocity * kCriticalVelocity;  // density 1
  return kTimeStep / kDiameter * pressureStrength * criticalPressure * w * w;
}

TEST(Box2DContactImpulse, BodyPressurePushesAParticleAtRestAway) {
  const double d = 0.04, w = 1.0 - d / kDiameter;
  for (float strength : {0.03f, 0.08f}) {
    SCOPED_TRACE(strength);
    const Result r = afterOneStep(strength, 0.7f, d, 0.0);
    const double expected = -pressurePush(strength, w);
    EXPECT_NEAR(r.velocityX, expected, 1e-4 * std::abs(expected));
    EXPECT_EQ(r.velocityY, 0.0);
  }
}

TEST(Box2DContactImpulse, BodyDampingSlowsAnApproachingParticle) {
  const double d = 0.06, u = 0.3, w = 1.0 - d / kDiameter;
  for (float damping : {0.6f, 0.9f}) {
    SCOPED_TRACE(damping);
    const float pressure = 0.03f;
    const Result r = afterOneStep(pressure, damping, d, u);
    const double approach = u - pressurePush(pressure, w);
    const double share = std::max(damping * w, std::min(approach / kCriticalVelocity, 0.5));
    ASSERT_GT(damping * w, approach / kCriticalVelocity) << "the linear term must be the larger";
    const double expected = approach * (1.0 - share);
    EXPECT_NEAR(r.velocityX, expected, 1e-4 * std::abs(expected));
  }
}

}  // namespace
}  // namespace surge
