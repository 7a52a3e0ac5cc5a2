// Stuck-particle candidates (setStuckThreshold): a particle wedged between two fixtures
// for more substeps than the threshold is one; a particle touching one fixture is not; 0
// turns the count off.
#include <box2d/b2_body.h>
#include <box2d/b2_fixture.h>
#include <box2d/b2_polygon_shape.h>
#include <box2d/b2_world.h>
#include <gtest/gtest.h>

#include <memory>

#include "surge/box2d/bridge.h"
#include "surge/error.h"

namespace surge {
namespace {

struct Wedge {
  b2World world{b2Vec2(0.0f, 0.0f)};
  ParticleSystem particles{[] {
    ParticleSystemDef def;
    def.radius = 0.05f;
    def.gravity = {0.0f, 0.0f};
    return def;
  }()};
  ParticleHandle wedged, touching;
  std::unique_ptr<box2d::Bridge> bridge;

  Wedge() {
    // Two static boxes 0.08 m apart (less than a diameter): a particle between them
    // touches both; another touches only the left one's far side.
    b2BodyDef bodyDef;
    b2Body* ground = world.CreateBody(&bodyDef);
    b2PolygonShape left, right;
    left.SetAsBox(0.5f, 0.5f, b2Vec2(-0.54f, 0.0f), 0.0f);
    right.SetAsBox(0.5f, 0.5f, b2Vec2(0.54f, 0.0f), 0.0f);
    ground->CreateFixture(&left, 0.0f);
    ground->CreateFixture(&right, 0.0f);
    ParticleDef d;
    wedged = particles.createParticle(d);
    d.position = {-1.08f, 0.0f};
    touching = particles.createParticle(d);
    bridge = std::make_unique<box2d::Bridge>(particles, world);
  }
  void steps(int n) {
    for (int k = 0; k < n; ++k) bridge->step(1.0f / 60.0f, 8, 3, 3);
  }
};

TEST(StuckParticles, AWedgedParticleIsACandidateAfterTheThreshold) {
  Wedge w;
  w.particles.setStuckThreshold(7);
  w.steps(2);  // 6 substeps wedged: not yet more than 7.
  EXPECT_TRUE(w.particles.stuckCandidates().empty());
  w.steps(1);  // 9 substeps.
  ASSERT_EQ(w.particles.stuckCandidates().size(), 1u);
  EXPECT_EQ(w.particles.stuckCandidates()[0], w.wedged);
}

TEST(StuckParticles, OffByDefaultAndWithZero) {
  Wedge w;
  w.steps(5);
  EXPECT_TRUE(w.particles.stuckCandidates().empty());
  w.particles.setStuckThreshold(2);
  w.steps(1);
  EXPECT_EQ(w.particles.stuckCandidates().size(), 1u) << "counting starts when turned on";
  w.particles.setStuckThreshold(0);
  EXPECT_TRUE(w.particles.stuckCandidates().empty());
  w.steps(1);
  EXPECT_TRUE(w.particles.stuckCandidates().empty());
  EXPECT_THROW(w.particles.setStuckThreshold(-1), Error);
}

}  // namespace
}  // namespace surge
