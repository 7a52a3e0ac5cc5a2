#include "bodies_scene.h"

#include <box2d/b2_body.h>
#include <box2d/b2_circle_shape.h>
#include <box2d/b2_edge_shape.h>
#include <box2d/b2_fixture.h>
#include <box2d/b2_polygon_shape.h>

#include <cmath>

namespace surge::scenes {

BodiesScene makeBodiesScene(std::uint32_t particles, std::int32_t threads, std::int32_t bodyRows) {
  BodiesScene scene;
  const float radius = 0.05f;
  const float stride = 0.75f * 2.0f * radius;
  const float w = std::sqrt(static_cast<float>(particles) / 2.0f) * stride;
  scene.width = w;
  scene.world = std::make_unique<b2World>(b2Vec2(0.0f, -10.0f));

  // Container: floor (4w, 0) -> (0, 0), left (0, 0) -> (0, 3w), right (4w, 3w) -> (4w, 0).
  b2BodyDef groundDef;
  b2Body* ground = scene.world->CreateBody(&groundDef);
  const b2Vec2 edges[3][2] = {{{4 * w, 0}, {0, 0}}, {{0, 0}, {0, 3 * w}}, {{4 * w, 3 * w}, {4 * w, 0}}};
  for (const auto& e : edges) {
    b2EdgeShape edge;
    edge.SetTwoSided(e[0], e[1]);
    ground->CreateFixture(&edge, 0.0f);
  }

  // Bodies: x = (0.2 + 0.4 col) w, y = (0.9 + 0.3 row) w; boxes of side w/10 where row + col
  // is even, else circles of radius w/20; density 0.5.
  for (int row = 0; row < bodyRows; ++row) {
    for (int col = 0; col < 10; ++col) {
      b2BodyDef def;
      def.type = b2_dynamicBody;
      def.position.Set((0.2f + 0.4f * static_cast<float>(col)) * w, (0.9f + 0.3f * static_cast<float>(row)) * w);
      b2Body* body = scene.world->CreateBody(&def);
      if ((row + col) % 2 == 0) {
        b2PolygonShape box;
        box.SetAsBox(w / 20.0f, w / 20.0f);
        body->CreateFixture(&box, 0.5f);
      } else {
        b2CircleShape circle;
        circle.m_radius = w / 20.0f;
        body->CreateFixture(&circle, 0.5f);
      }
    }
  }

  ParticleSystemDef def;
  def.radius = radius;
  def.threadCount = threads;
  scene.particles = std::make_unique<ParticleSystem>(def);
  // [0, 4w] x [0, 0.5w] on the world-aligned lattice (the group origin at 0 keeps it so).
  const Shape layer = Shape::box(2.0f * w, 0.25f * w, {2.0f * w, 0.25f * w});
  ParticleGroupDef water;
  water.shape = &layer;
  scene.particles->createGroup(water);
  scene.bridge = std::make_unique<box2d::Bridge>(*scene.particles, *scene.world);
  return scene;
}

}  // namespace surge::scenes
