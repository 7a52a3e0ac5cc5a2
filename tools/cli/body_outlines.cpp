#include "body_outlines.h"

#include <box2d/b2_body.h>
#include <box2d/b2_chain_shape.h>
#include <box2d/b2_circle_shape.h>
#include <box2d/b2_edge_shape.h>
#include <box2d/b2_fixture.h>
#include <box2d/b2_polygon_shape.h>

#include <cmath>

namespace surge::cli {
namespace {

Vec2 world(const b2Transform& xf, b2Vec2 local) {
  const b2Vec2 p = b2Mul(xf, local);
  return {p.x, p.y};
}

}  // namespace

std::vector<render::Outline> bodyOutlines(const b2World& w) {
  std::vector<render::Outline> outlines;
  for (const b2Body* body = w.GetBodyList(); body != nullptr; body = body->GetNext()) {
    const b2Transform& xf = body->GetTransform();
    for (const b2Fixture* f = body->GetFixtureList(); f != nullptr; f = f->GetNext()) {
      render::Outline outline;
      switch (f->GetType()) {
        case b2Shape::e_polygon: {
          const auto& polygon = *static_cast<const b2PolygonShape*>(f->GetShape());
          for (int32 i = 0; i < polygon.m_count; ++i) outline.points.push_back(world(xf, polygon.m_vertices[i]));
          outline.closed = true;
          break;
        }
        case b2Shape::e_circle: {
          const auto& circle = *static_cast<const b2CircleShape*>(f->GetShape());
          constexpr int kSides = 32;
          for (int k = 0; k < kSides; ++k) {
            const float angle = 6.2831853f * static_cast<float>(k) / kSides;
            outline.points.push_back(
                world(xf, circle.m_p + circle.m_radius * b2Vec2(std::cos(angle), std::sin(angle))));
          }
          outline.closed = true;
          break;
        }
        case b2Shape::e_edge: {
          const auto& edge = *static_cast<const b2EdgeShape*>(f->GetShape());
          outline.points = {world(xf, edge.m_vertex1), world(xf, edge.m_vertex2)};
          break;
        }
        case b2Shape::e_chain: {
          const auto& chain = *static_cast<const b2ChainShape*>(f->GetShape());
          for (int32 i = 0; i < chain.m_count; ++i) outline.points.push_back(world(xf, chain.m_vertices[i]));
          break;  // A loop repeats its first vertex at the end, so it closes by itself.
        }
        default:
          continue;
      }
      outlines.push_back(std::move(outline));
    }
  }
  return outlines;
}

}  // namespace surge::cli
