// A program outside the Surge tree, through the public API only: a block of water on a
// floor of wall particles and a Box2D box dropped into it. The package tests
// (tests/consumer/CMakeLists.txt) build it against the installed package, once with
// find_package(surge) and once with pkg-config, and compare what it prints with the same
// program linked in the tree, so a missing header, symbol or dependency, or a library that
// computes differently, fails them.
#include <box2d/box2d.h>

#include <cstdio>

#include "surge/box2d/bridge.h"
#include "surge/error.h"
#include "surge/particle_system.h"

int main() {
  // A surge::Error thrown inside libsurge.so must be caught here, across the library boundary.
  bool refused = false;
  try {
    surge::ParticleSystemDef bad;
    bad.radius = -1.0f;
    surge::ParticleSystem system(bad);
  } catch (const surge::Error& error) {
    refused = error.code() == surge::ErrorCode::kInvalidArgument;
  }
  if (!refused) {
    std::puts("an invalid def was not refused with surge::Error(kInvalidArgument)");
    return 1;
  }

  surge::ParticleSystemDef def;
  def.radius = 0.05f;
  def.threadCount = 2;
  surge::ParticleSystem system(def);

  const surge::Shape floor = surge::Shape::box(3.0f, 0.1f, {0.0f, -0.2f});
  surge::ParticleGroupDef walls;
  walls.flags = surge::kWallParticle;
  walls.stride = 0.05f;
  walls.shape = &floor;
  system.createGroup(walls);

  const surge::Shape block = surge::Shape::box(0.5f, 0.5f, {0.0f, 0.5f});
  surge::ParticleGroupDef water;
  water.shape = &block;
  const surge::GroupHandle group = system.createGroup(water);

  b2World world(b2Vec2(0.0f, -10.0f));
  b2BodyDef boxDef;
  boxDef.type = b2_dynamicBody;
  boxDef.position.Set(0.1f, 1.5f);
  b2Body* box = world.CreateBody(&boxDef);
  b2PolygonShape boxShape;
  boxShape.SetAsBox(0.2f, 0.2f);
  box->CreateFixture(&boxShape, 0.5f);

  surge::box2d::Bridge bridge(system, world);
  for (int step = 0; step < 60; ++step) bridge.step(1.0f / 60.0f, 8, 3, 3);

  // Sums only (no products), so the compiler's floating-point contraction cannot differ
  // between this build and the reference.
  double sumY = 0.0;
  for (const float y : system.positionY()) sumY += y;
  const surge::Vec2 first = system.position(system.groupParticles(group).front());
  std::printf("particles %u\n", system.particleCount());
  std::printf("sum of y %.17g m\n", sumY);
  std::printf("first water particle %.9g %.9g m\n", first.x, first.y);
  std::printf("box at %.9g %.9g m, angle %.9g rad\n", box->GetPosition().x, box->GetPosition().y, box->GetAngle());
  std::printf("stages %zu, substeps %u\n", surge::stageNames().size(), system.profile().substeps);
  return 0;
}
