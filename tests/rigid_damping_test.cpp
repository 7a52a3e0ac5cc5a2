// Rigid damping (rigid_damping.h): rigid groups meeting each other or a body lose their
// closing speed as wholes, with momentum kept between the two sides, on any thread count.
#include <box2d/b2_body.h>
#include <box2d/b2_fixture.h>
#include <box2d/b2_polygon_shape.h>
#include <box2d/b2_world.h>
#include <gtest/gtest.h>

#include <cmath>

#include "surge/box2d/bridge.h"
#include "motion_state.h"
#include "surge/particle_system.h"

namespace surge {
namespace {

constexpr float kDt = 1.0f / 60.0f;

GroupHandle rigidBox(ParticleSystem& s, Vec2 at, Vec2 velocity) {
  const Shape box = Shape::box(0.2f, 0.2f);
  ParticleGroupDef g;
  g.shape = &box, g.groupFlags = kRigidParticleGroup, g.position = at, g.linearVelocity = velocity;
  return s.createGroup(g);
}

// Two rigid boxes meeting head on: with LiquidFun's damping strength they stick (their
// closing speed is gone), without it they bounce off; momentum is kept either way.
struct Meeting {
  float momentumBefore, momentumAfter, separationSpeed, gap;
};

Meeting meet(float dampingStrength) {
  ParticleSystemDef def = zeroGravityDef();
  def.dampingStrength = dampingStrength;
  ParticleSystem s(def);
  const GroupHandle a = rigidBox(s, {-0.3f, 0.0f}, {1.0f, 0.0f});
  const GroupHandle b = rigidBox(s, {0.3f, 0.05f}, {-1.0f, 0.0f});
  const auto momentum = [&] {
    const ParticleGroupInfo ia = s.groupInfo(a), ib = s.groupInfo(b);
    return ia.mass * ia.linearVelocity.x + ib.mass * ib.linearVelocity.x;
  };
  Meeting m;
  m.momentumBefore = momentum();
  for (int k = 0; k < 20; ++k) s.step(kDt, 3);
  m.momentumAfter = momentum();
  const ParticleGroupInfo ia = s.groupInfo(a), ib = s.groupInfo(b);
  m.separationSpeed = ib.linearVelocity.x - ia.linearVelocity.x;
  m.gap = ib.center.x - ia.center.x;
  return m;
}

TEST(RigidDamping, TwoRigidGroupsMeetInelasticallyAndKeepMomentum) {
  const Meeting damped = meet(1.0f), undamped = meet(0.0f);
  EXPECT_NEAR(damped.momentumAfter, damped.momentumBefore, 1e-5f);
  EXPECT_NEAR(undamped.momentumAfter, undamped.momentumBefore, 1e-5f);
  EXPECT_LT(std::abs(damped.separationSpeed), 0.2f) << "closing speed damped";
  EXPECT_GT(undamped.separationSpeed, 1.0f) << "without damping they bounce";
  EXPECT_GT(damped.gap, 0.35f) << "they did not pass into each other";
}

// A rigid box thrown at a free dynamic box in zero gravity: the particles' momentum plus the
// body's stays what it was.
TEST(RigidDamping, ARigidGroupAndABodyKeepTheirTotalMomentum) {
  b2World world(b2Vec2(0.0f, 0.0f));
  b2BodyDef boxDef;
  boxDef.type = b2_dynamicBody, boxDef.position.Set(0.45f, 0.0f);
  b2Body* body = world.CreateBody(&boxDef);
  b2PolygonShape square;
  square.SetAsBox(0.2f, 0.2f);
  body->CreateFixture(&square, 1.0f);
  ParticleSystem s(zeroGravityDef());
  const GroupHandle g = rigidBox(s, {0.0f, 0.0f}, {1.0f, 0.0f});
  box2d::Bridge bridge(s, world);
  const float before = s.groupInfo(g).mass * 1.0f;
  for (int k = 0; k < 30; ++k) bridge.step(kDt, 8, 3, 3);
  const ParticleGroupInfo info = s.groupInfo(g);
  const float after = info.mass * info.linearVelocity.x + body->GetMass() * body->GetLinearVelocity().x;
  EXPECT_NEAR(after, before, 0.02f * before);
  EXPECT_GT(body->GetLinearVelocity().x, 0.1f) << "the box was pushed";
  EXPECT_LT(info.linearVelocity.x, 1.0f);
}

std::vector<float> stateAfter(std::int32_t threads) {
  ParticleSystem s(zeroGravityDef(threads));
  rigidBox(s, {-0.3f, 0.0f}, {1.0f, 0.1f});
  rigidBox(s, {0.3f, 0.05f}, {-1.0f, 0.0f});
  const Shape water = Shape::box(0.1f, 0.3f);
  ParticleGroupDef g;
  g.shape = &water, g.position = {0.0f, 0.0f};
  s.createGroup(g);
  for (int k = 0; k < 20; ++k) s.step(kDt, 3);
  std::vector<float> state = motionState(s);
  return state;
}

TEST(RigidDamping, SameBitsOnAnyThreadCount) {
  const std::vector<float> one = stateAfter(1);
  EXPECT_EQ(stateAfter(2), one);
  EXPECT_EQ(stateAfter(3), one);
}

}  // namespace
}  // namespace surge
