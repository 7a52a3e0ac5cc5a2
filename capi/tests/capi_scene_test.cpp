// The C program capi_scene.c drives a scene through the C API only; here the same scene is
// built with the C++ API (surge::ParticleSystem, b2World, surge::box2d::Bridge), and the
// state hash, event counts and particle count the C program prints must be the same.
#include <box2d/b2_chain_shape.h>
#include <box2d/b2_circle_shape.h>
#include <box2d/b2_edge_shape.h>
#include <box2d/b2_polygon_shape.h>
#include <box2d/b2_world.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "state_hash.h"
#include "surge/box2d/bridge.h"
#include "surge/particle_system.h"

namespace surge {
namespace {

struct Figures {
  std::uint64_t hash = 0, begins = 0, ends = 0, particles = 0;
};

// Runs the C program and reads its "name value" lines.
Figures runCProgram() {
  FILE* pipe = popen(SURGE_CAPI_SCENE_PROGRAM, "r");
  if (pipe == nullptr) {
    ADD_FAILURE() << "cannot run " << SURGE_CAPI_SCENE_PROGRAM;
    return {};
  }
  std::string text;
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) text += buffer;
  const int status = pclose(pipe);
  EXPECT_EQ(status, 0) << "capi_scene failed; its output:\n" << text;
  std::map<std::string, std::string> values;
  std::istringstream lines(text);
  std::string name, value;
  while (lines >> name >> value) values[name] = value;
  Figures f;
  EXPECT_EQ(values.size(), 4u) << text;
  f.hash = std::stoull(values["state_hash"], nullptr, 16);
  f.begins = std::stoull(values["begin_events"]);
  f.ends = std::stoull(values["end_events"]);
  f.particles = std::stoull(values["particles"]);
  return f;
}

b2Fixture* addFixture(b2Body* body, const b2Shape& shape, float density = 0.0f, float friction = 0.2f) {
  b2FixtureDef def;
  def.shape = &shape;
  def.density = density;
  def.friction = friction;
  return body->CreateFixture(&def);
}

// capi_scene.c's scene, step by step in the same order.
Figures runCppTwin() {
  ParticleSystemDef def;
  def.radius = 0.05f;
  def.threadCount = 2;
  b2World world(b2Vec2(0.0f, -10.0f));
  ParticleSystem particles(def);
  Figures f;
  box2d::BridgeOptions options;
  options.onBeginContact = [&](const box2d::FixtureContactEvent&) { ++f.begins; };
  options.onEndContact = [&](const box2d::FixtureContactEvent&) { ++f.ends; };
  box2d::Bridge bridge(particles, world, options);

  b2BodyDef groundDef;
  b2Body* ground = world.CreateBody(&groundDef);
  b2PolygonShape box;
  box.SetAsBox(1.2f, 0.1f, {0.0f, -0.1f}, 0.0f);
  addFixture(ground, box);
  box.SetAsBox(0.1f, 0.8f, {1.3f, 0.7f}, 0.0f);
  addFixture(ground, box);
  const b2Vec2 wall[3] = {{-1.2f, 1.5f}, {-1.2f, 0.0f}, {-1.0f, -0.01f}};
  b2ChainShape chain;
  chain.CreateChain(wall, 3, 2.0f * wall[0] - wall[1], 2.0f * wall[2] - wall[1]);
  addFixture(ground, chain);
  b2EdgeShape edge;
  edge.SetTwoSided({0.3f, 0.3f}, {1.2f, 0.6f});
  addFixture(ground, edge);
  const b2Vec2 triangle[3] = {{-0.2f, 0.0f}, {0.2f, 0.0f}, {0.0f, 0.15f}};
  b2PolygonShape polygon;
  polygon.Set(triangle, 3);
  addFixture(ground, polygon);
  b2CircleShape peg;
  peg.m_p = {-0.6f, 1.2f};
  peg.m_radius = 0.08f;
  addFixture(ground, peg);

  b2BodyDef dynamicDef;
  dynamicDef.type = b2_dynamicBody;
  dynamicDef.position = {0.4f, 1.6f};
  dynamicDef.angle = 0.2f;
  b2Body* dynamic = world.CreateBody(&dynamicDef);
  box.SetAsBox(0.15f, 0.1f, {0.0f, 0.0f}, 0.0f);
  addFixture(dynamic, box, 1.0f, 0.3f);
  b2CircleShape small;
  small.m_p = {0.15f, 0.0f};
  small.m_radius = 0.05f;
  b2Fixture* smallCircle = addFixture(dynamic, small, 2.0f, 0.3f);

  const Shape waterBox = Shape::box(0.45f, 0.35f);
  ParticleGroupDef water;
  water.shape = &waterBox;
  water.position = {-0.55f, 0.45f};
  water.flags = kFixtureContactListenerParticle;
  water.color = {30, 90, 200, 255};
  particles.createGroup(water);

  const Shape ballCircle = Shape::circle({}, 0.12f);
  ParticleGroupDef ballDef;
  ballDef.shape = &ballCircle;
  ballDef.position = {0.6f, 1.1f};
  ballDef.linearVelocity = {0.0f, -1.0f};
  const GroupHandle ball = particles.createGroup(ballDef);

  ParticleDef single;
  single.position = {0.0f, 1.0f};
  single.velocity = {0.5f, 0.0f};
  single.flags = kFixtureContactListenerParticle;
  single.lifetime = 1.0f;
  particles.createParticle(single);

  Vec2 positions[5];
  for (int k = 0; k < 5; ++k) positions[k] = {-0.9f + 0.1f * static_cast<float>(k), 1.3f};
  ParticleBatchDef batch;
  batch.positions = positions;
  ParticleHandle batchHandles[5];
  particles.createParticles(batch, batchHandles);

  for (int step = 1; step <= 90; ++step) {
    if (step == 20) dynamic->ApplyLinearImpulse({0.05f, 0.0f}, dynamic->GetWorldCenter(), true);
    if (step == 40) particles.destroyParticlesInShape(Shape::circle({}, 0.15f), {{-0.5f, 0.2f}, 0.0f});
    if (step == 50) particles.destroyGroup(ball);
    if (step == 60) particles.destroyParticle(batchHandles[0]);
    if (step == 70) dynamic->DestroyFixture(smallCircle);
    if (step == 80) dynamic->SetLinearVelocity({0.0f, 0.5f});
    bridge.step(1.0f / 60.0f, 8, 3, 3);
  }
  f.hash = scenes::sceneStateHash(particles, world);
  f.particles = particles.particleCount();
  return f;
}

TEST(CApiScene, CProgramGivesTheCppStateHash) {
  const Figures c = runCProgram();
  const Figures cpp = runCppTwin();
  EXPECT_EQ(c.hash, cpp.hash);
  EXPECT_EQ(c.begins, cpp.begins);
  EXPECT_EQ(c.ends, cpp.ends);
  EXPECT_EQ(c.particles, cpp.particles);
  EXPECT_GT(cpp.begins, 0u);
  EXPECT_GT(cpp.ends, 0u);
}

}  // namespace
}  // namespace surge
