// Box2D fixtures as picture outlines (surge run --frames).
#include "body_outlines.h"

#include <box2d/b2_body.h>
#include <box2d/b2_chain_shape.h>
#include <box2d/b2_circle_shape.h>
#include <box2d/b2_edge_shape.h>
#include <box2d/b2_fixture.h>
#include <box2d/b2_polygon_shape.h>
#include <gtest/gtest.h>

#include <cmath>

namespace surge {
namespace {

TEST(BodyOutlines, OnePerFixtureInWorldCoordinates) {
  b2World world(b2Vec2(0.0f, -10.0f));
  b2BodyDef def;
  def.position.Set(10.0f, 20.0f);
  b2Body* body = world.CreateBody(&def);
  b2PolygonShape box;
  box.SetAsBox(1.0f, 2.0f);
  body->CreateFixture(&box, 1.0f);
  b2CircleShape circle;
  circle.m_radius = 0.5f;
  body->CreateFixture(&circle, 1.0f);
  b2EdgeShape edge;
  edge.SetTwoSided({0.0f, 0.0f}, {3.0f, 0.0f});
  body->CreateFixture(&edge, 0.0f);
  b2ChainShape chain;
  const b2Vec2 loop[3] = {{0.0f, 0.0f}, {1.0f, 0.0f}, {0.0f, 1.0f}};
  chain.CreateLoop(loop, 3);
  body->CreateFixture(&chain, 0.0f);

  const std::vector<render::Outline> outlines = cli::bodyOutlines(world);
  ASSERT_EQ(outlines.size(), 4u);
  // Box2D lists a body's fixtures newest first: chain, edge, circle, box.
  EXPECT_EQ(outlines[0].points.size(), 4u);  // The loop repeats its first vertex.
  EXPECT_EQ(outlines[1].points.size(), 2u);
  EXPECT_FALSE(outlines[1].closed);
  EXPECT_FLOAT_EQ(outlines[1].points[1].x, 13.0f);
  EXPECT_EQ(outlines[2].points.size(), 32u);
  EXPECT_TRUE(outlines[2].closed);
  for (const Vec2 p : outlines[2].points) EXPECT_NEAR(std::hypot(p.x - 10.0f, p.y - 20.0f), 0.5f, 1e-5f);
  ASSERT_EQ(outlines[3].points.size(), 4u);
  EXPECT_TRUE(outlines[3].closed);
  for (const Vec2 p : outlines[3].points) {
    EXPECT_FLOAT_EQ(std::abs(p.x - 10.0f), 1.0f);
    EXPECT_FLOAT_EQ(std::abs(p.y - 20.0f), 2.0f);
  }
}

}  // namespace
}  // namespace surge
