// Continuous collision alone. Without damping, contacts cannot stop a particle heading into
// a static fixture within one substep (a lone particle has no pressure, and the quadratic
// damping takes at most half of its approach), so these cases fail unless the ray cast
// stops it: a particle 0.3 D from the surface at 0.9 v_c would end 0.15 D beyond it.
#include <box2d/b2_body.h>
#include <box2d/b2_chain_shape.h>
#include <box2d/b2_circle_shape.h>
#include <box2d/b2_edge_shape.h>
#include <box2d/b2_fixture.h>
#include <box2d/b2_polygon_shape.h>
#include <box2d/b2_world.h>
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "surge/box2d/bridge.h"

namespace surge {
namespace {

constexpr float kRadius = 0.05f;
constexpr float kDiameter = 2.0f * kRadius;
constexpr float kStep = 1.0f / 60.0f;  // One substep: v_c = D / dt = 6 m/s.

struct Case {
  std::string name;
  std::function<void(b2Body&)> addFixture;  // Its surface passes through x = 0, solid for x > 0.
};

// x of a lone particle started 0.3 D left of the surface at x = 0, heading right at 0.9 v_c,
// after one step of one substep.
float xAfterOneStep(const Case& c) {
  b2World world(b2Vec2(0.0f, 0.0f));
  b2BodyDef groundDef;
  b2Body* ground = world.CreateBody(&groundDef);
  c.addFixture(*ground);
  ParticleSystemDef def;
  def.radius = kRadius;
  def.gravity = {0.0f, 0.0f};
  def.dampingStrength = 0.0f;
  ParticleSystem particles(def);
  ParticleDef particle;
  particle.position = {-0.3f * kDiameter, 0.0f};
  particle.velocity = {0.9f * kDiameter / kStep, 0.0f};
  const ParticleHandle handle = particles.createParticle(particle);
  box2d::Bridge bridge(particles, world);
  bridge.step(kStep, 8, 3, 1);
  return particles.position(handle).x;
}

std::vector<Case> cases() {
  std::vector<Case> list;
  list.push_back({"two-sided edge", [](b2Body& body) {
                    b2EdgeShape edge;
                    edge.SetTwoSided({0.0f, -1.0f}, {0.0f, 1.0f});
                    body.CreateFixture(&edge, 0.0f);
                  }});
  list.push_back({"polygon", [](b2Body& body) {
                    b2PolygonShape box;
                    box.SetAsBox(0.5f, 1.0f, {0.5f, 0.0f}, 0.0f);
                    body.CreateFixture(&box, 0.0f);
                  }});
  list.push_back({"circle", [](b2Body& body) {
                    b2CircleShape circle;
                    circle.m_p.Set(1.0f, 0.0f);
                    circle.m_radius = 1.0f;
                    body.CreateFixture(&circle, 0.0f);
                  }});
  // A chain's edges are one-sided in Box2D 2.4; both windings must stop the particle.
  for (const bool reversed : {false, true}) {
    list.push_back({reversed ? "chain, reversed" : "chain", [reversed](b2Body& body) {
                      b2Vec2 v[4] = {{0.0f, -1.0f}, {0.0f, 1.0f}, {2.0f, 1.0f}, {2.0f, -1.0f}};
                      if (reversed) std::swap(v[1], v[3]);
                      b2ChainShape chain;
                      chain.CreateLoop(v, 4);
                      body.CreateFixture(&chain, 0.0f);
                    }});
  }
  return list;
}

TEST(Box2DCollision, FastParticleStopsAtEveryShapeKind) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const float x = xAfterOneStep(c);
    // Stopped at the surface, b2_linearSlop back along the normal.
    EXPECT_LT(x, 0.0f);
    EXPECT_GT(x, -0.3f * kDiameter);  // It did move toward the surface.
  }
}

TEST(Box2DCollision, WithoutABodyTheParticleWouldPass) {
  // The premise of the test above: the same particle with nothing in its way ends beyond x = 0.
  const float x = xAfterOneStep({"none", [](b2Body&) {}});
  EXPECT_GT(x, 0.1f * kDiameter);
}

}  // namespace
}  // namespace surge
