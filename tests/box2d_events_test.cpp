// Bridge filtering (sensors, b2Filter bits, the per-particle should-collide test) and
// particle-fixture contact events.
#include <box2d/b2_body.h>
#include <box2d/b2_fixture.h>
#include <box2d/b2_polygon_shape.h>
#include <box2d/b2_world.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <vector>

#include "surge/box2d/bridge.h"

namespace surge {
namespace {

constexpr float kRadius = 0.05f;

// A static 2 m x 0.2 m slab whose top is y = 0, and three particles 0.5 m above it.
struct Drop {
  b2World world{b2Vec2(0.0f, -10.0f)};
  b2Body* ground = nullptr;
  b2Fixture* slab = nullptr;
  ParticleSystem particles;

  explicit Drop(const b2FixtureDef& fixtureDef, std::uint32_t particleFlags = 0)
      : particles([] {
          ParticleSystemDef def;
          def.radius = kRadius;
          return def;
        }()) {
    b2BodyDef groundDef;
    ground = world.CreateBody(&groundDef);
    b2PolygonShape box;
    box.SetAsBox(1.0f, 0.1f, {0.0f, -0.1f}, 0.0f);
    b2FixtureDef def = fixtureDef;
    def.shape = &box;
    slab = ground->CreateFixture(&def);
    for (int k = 0; k < 3; ++k) {
      ParticleDef p;
      p.position = {0.3f * static_cast<float>(k) - 0.3f, 0.5f};
      p.flags = particleFlags;
      particles.createParticle(p);
    }
  }
  // Lowest particle centre after `seconds` of 1/60 s steps.
  float lowestAfter(box2d::Bridge& bridge, float seconds) {
    for (int k = 0; k < static_cast<int>(seconds * 60.0f); ++k) bridge.step(1.0f / 60.0f, 8, 3, 3);
    float lowest = 1e9f;
    for (float y : particles.positionY()) lowest = std::min(lowest, y);
    return lowest;
  }
};

TEST(Box2DFilter, SolidFixtureHoldsParticles) {
  Drop drop{b2FixtureDef{}};
  box2d::Bridge bridge(drop.particles, drop.world);
  EXPECT_GT(drop.lowestAfter(bridge, 1.0f), 0.0f);
}

TEST(Box2DFilter, SensorIsIgnored) {
  b2FixtureDef def;
  def.isSensor = true;
  Drop drop{def};
  box2d::Bridge bridge(drop.particles, drop.world);
  EXPECT_LT(drop.lowestAfter(bridge, 1.0f), -0.5f);  // Fell through the slab.
}

TEST(Box2DFilter, MaskBitsAreRespected) {
  b2FixtureDef def;
  def.filter.maskBits = 0x0002;  // Collides with category 2 only.
  {
    Drop drop{def};
    box2d::Bridge bridge(drop.particles, drop.world);  // Particles are category 1.
    EXPECT_LT(drop.lowestAfter(bridge, 1.0f), -0.5f);
  }
  {
    Drop drop{def};
    box2d::BridgeOptions options;
    options.particleFilter.categoryBits = 0x0002;
    box2d::Bridge bridge(drop.particles, drop.world, options);
    EXPECT_GT(drop.lowestAfter(bridge, 1.0f), 0.0f);
  }
}

TEST(Box2DFilter, NegativeGroupNeverCollides) {
  b2FixtureDef def;
  def.filter.groupIndex = -3;
  Drop drop{def};
  box2d::BridgeOptions options;
  options.particleFilter.groupIndex = -3;
  box2d::Bridge bridge(drop.particles, drop.world, options);
  EXPECT_LT(drop.lowestAfter(bridge, 1.0f), -0.5f);
}

TEST(Box2DFilter, ShouldCollideAppliesToFlaggedParticlesOnly) {
  std::atomic<int> asked{0};
  auto refuse = [&](const b2Fixture&, std::uint32_t) {
    ++asked;
    return false;
  };
  {
    Drop drop{b2FixtureDef{}, kFixtureContactFilterParticle};
    box2d::BridgeOptions options;
    options.shouldCollide = refuse;
    box2d::Bridge bridge(drop.particles, drop.world, options);
    EXPECT_LT(drop.lowestAfter(bridge, 1.0f), -0.5f);
    EXPECT_GT(asked.load(), 0);
  }
  asked = 0;
  {
    Drop drop{b2FixtureDef{}};  // No filter flag: the callback is not asked.
    box2d::BridgeOptions options;
    options.shouldCollide = refuse;
    box2d::Bridge bridge(drop.particles, drop.world, options);
    EXPECT_GT(drop.lowestAfter(bridge, 1.0f), 0.0f);
    EXPECT_EQ(asked.load(), 0);
  }
}

// A particle dropped onto the slab may bounce (begin, end, begin ...): the tests count.
TEST(Box2DEvents, BeginAndEndPairUpAndOnlyListenersReport) {
  Drop drop{b2FixtureDef{}};
  // Only the first particle listens.
  drop.particles.setFlags(drop.particles.handleAt(0), kFixtureContactListenerParticle);
  const ParticleHandle listener = drop.particles.handleAt(0);
  std::vector<box2d::FixtureContactEvent> begins, ends;
  box2d::BridgeOptions options;
  options.onBeginContact = [&](const box2d::FixtureContactEvent& e) { begins.push_back(e); };
  options.onEndContact = [&](const box2d::FixtureContactEvent& e) { ends.push_back(e); };
  box2d::Bridge bridge(drop.particles, drop.world, options);
  drop.lowestAfter(bridge, 0.2f);
  EXPECT_TRUE(begins.empty()) << "still falling, 0.5 m up";
  drop.lowestAfter(bridge, 2.0f);  // Fallen and resting: in contact now.
  ASSERT_GE(begins.size(), 1u);
  EXPECT_EQ(begins.size(), ends.size() + 1);
  for (const auto& e : begins) {
    EXPECT_EQ(e.particle, listener);
    EXPECT_EQ(e.fixture, drop.slab);
    EXPECT_EQ(e.childIndex, 0);
  }
  for (const auto& e : ends) EXPECT_EQ(e.particle, listener);
  const std::size_t beganWhileResting = begins.size();
  drop.ground->SetTransform({0.0f, -10.0f}, 0.0f);  // Take the slab away.
  bridge.step(1.0f / 60.0f, 8, 3, 3);
  EXPECT_EQ(ends.size(), begins.size());
  EXPECT_EQ(begins.size(), beganWhileResting);
  ASSERT_FALSE(ends.empty());
  EXPECT_EQ(ends.back().fixture, drop.slab);
}

TEST(Box2DEvents, DestroyedFixtureGetsNoEndEvent) {
  Drop drop{b2FixtureDef{}, kFixtureContactListenerParticle};
  int begins = 0, ends = 0;
  box2d::BridgeOptions options;
  options.onBeginContact = [&](const box2d::FixtureContactEvent&) { ++begins; };
  options.onEndContact = [&](const box2d::FixtureContactEvent&) { ++ends; };
  box2d::Bridge bridge(drop.particles, drop.world, options);
  drop.lowestAfter(bridge, 2.0f);
  EXPECT_EQ(begins - ends, 3);  // All three resting on the slab.
  const int endsBefore = ends;
  drop.world.DestroyBody(drop.ground);
  bridge.step(1.0f / 60.0f, 8, 3, 3);
  EXPECT_EQ(ends, endsBefore);
}

}  // namespace
}  // namespace surge

namespace surge {
namespace {

// One particle at the hub of a fan of six thin static boxes: six fixtures touch it.
// `strict` is BridgeOptions::strictContactCheck.
struct Fan {
  b2World world{b2Vec2(0.0f, 0.0f)};
  ParticleSystem particles;
  bool strict;
  explicit Fan(bool strictContactCheck)
      : particles([] {
          ParticleSystemDef def;
          def.radius = kRadius;
          def.gravity = {0.0f, 0.0f};
          return def;
        }()),
        strict(strictContactCheck) {
    b2BodyDef groundDef;
    b2Body* ground = world.CreateBody(&groundDef);
    for (int k = 0; k < 6; ++k) {
      const float angle = 6.2831853f * static_cast<float>(k) / 6.0f;
      const b2Vec2 direction(std::cos(angle), std::sin(angle));
      b2PolygonShape spoke;  // Starts 0.06 m from the hub: within D = 0.1 of the particle.
      spoke.SetAsBox(0.2f, 0.01f, (0.06f + 0.2f) * direction, angle);
      ground->CreateFixture(&spoke, 0.0f);
    }
    ParticleDef p;
    p.position = {0.0f, 0.0f};
    p.flags = kFixtureContactListenerParticle;
    particles.createParticle(p);
  }
  // Fixtures the particle touched in the first step, by begin events.
  int touched() {
    int begins = 0;
    box2d::BridgeOptions options;
    options.onBeginContact = [&](const box2d::FixtureContactEvent&) { ++begins; };
    options.strictContactCheck = strict;
    box2d::Bridge bridge(particles, world, options);
    bridge.step(1.0f / 60.0f, 8, 3, 1);
    return begins;
  }
};

TEST(Box2DStrictContactCheck, KeepsTheFourNearestContactsOfAParticle) {
  EXPECT_EQ(Fan(false).touched(), 6);
  EXPECT_EQ(Fan(true).touched(), 4);
}

}  // namespace
}  // namespace surge
