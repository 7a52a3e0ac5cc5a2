#include "surge/box2d/shape_distance.h"

#include <box2d/b2_chain_shape.h>
#include <box2d/b2_circle_shape.h>
#include <box2d/b2_edge_shape.h>
#include <box2d/b2_polygon_shape.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace surge::box2d {
namespace {

// `v` scaled to unit length, or `fallback` when `v` has no direction (zero or non-finite).
// Dividing by the largest component first: a tiny (even subnormal) vector's squared length
// would underflow to zero.
b2Vec2 unitOr(b2Vec2 v, b2Vec2 fallback) {
  if (!std::isfinite(v.x) || !std::isfinite(v.y)) return fallback;
  const float scale = std::max(std::abs(v.x), std::abs(v.y));
  if (scale == 0.0f) return fallback;
  const b2Vec2 scaled(v.x / scale, v.y / scale);
  const float length = std::sqrt(scaled.x * scaled.x + scaled.y * scaled.y);  // In [1, sqrt(2)].
  return b2Vec2(scaled.x / length, scaled.y / length);
}

ShapeDistance circleDistance(const b2CircleShape& circle, const b2Transform& xf, b2Vec2 p) {
  // World frame, so a point built as b2Mul(xf, m_p) is the centre exactly.
  const b2Vec2 offset = p - b2Mul(xf, circle.m_p);
  return {offset.Length() - circle.m_radius, unitOr(offset, b2Vec2(1.0f, 0.0f))};
}

// Distance and local-frame normal from `local` to the segment [v1, v2] (two-sided, no radius).
ShapeDistance segmentDistanceLocal(b2Vec2 v1, b2Vec2 v2, b2Vec2 local) {
  const b2Vec2 along = v2 - v1;
  const b2Vec2 fromV1 = local - v1;
  const float lengthSquared = b2Dot(along, along);
  if (!(lengthSquared > 0.0f)) {  // Degenerate edge: a point.
    return {fromV1.Length(), unitOr(fromV1, b2Vec2(1.0f, 0.0f))};
  }
  const auto leftNormal = [&] { return unitOr(b2Vec2(-along.y, along.x), b2Vec2(1.0f, 0.0f)); };
  const float t = b2Dot(fromV1, along) / lengthSquared;
  // The left normal is only the fallback direction at the ends (computed when needed).
  const auto towards = [&](b2Vec2 offset) {
    const b2Vec2 unit = unitOr(offset, b2Vec2(0.0f, 0.0f));  // (0, 0) only as the fallback.
    return unit.x == 0.0f && unit.y == 0.0f ? leftNormal() : unit;
  };
  if (t <= 0.0f) return {fromV1.Length(), towards(fromV1)};
  if (t >= 1.0f) {
    const b2Vec2 fromV2 = local - v2;
    return {fromV2.Length(), towards(fromV2)};
  }
  // Interior region: the exact perpendicular, not a difference of nearly equal points.
  const b2Vec2 normal = leftNormal();
  const float side = b2Dot(fromV1, normal);
  return {std::abs(side), side < 0.0f ? -normal : normal};
}

ShapeDistance edgeDistance(const b2EdgeShape& edge, const b2Transform& xf, b2Vec2 p) {
  const ShapeDistance local = segmentDistanceLocal(edge.m_vertex1, edge.m_vertex2, b2MulT(xf, p));
  return {local.distance - edge.m_radius, b2Mul(xf.q, local.normal)};
}

ShapeDistance polygonDistance(const b2PolygonShape& polygon, const b2Transform& xf, b2Vec2 p) {
  const int32 count = polygon.m_count;
  if (count < 3 || count > b2_maxPolygonVertices) {
    throw std::invalid_argument("surge::box2d::distanceToShape: b2PolygonShape has " + std::to_string(count) +
                                " vertices; expected 3 to " + std::to_string(b2_maxPolygonVertices) +
                                " (was b2PolygonShape::Set or SetAsBox called?)");
  }
  const b2Vec2 local = b2MulT(xf, p);

  // The least-penetrated face: the one with the largest separation.
  int32 bestFace = 0;
  float maxSeparation = b2Dot(polygon.m_normals[0], local - polygon.m_vertices[0]);
  for (int32 i = 1; i < count; ++i) {
    const float separation = b2Dot(polygon.m_normals[i], local - polygon.m_vertices[i]);
    if (separation > maxSeparation) {
      maxSeparation = separation;
      bestFace = i;
    }
  }
  if (!(maxSeparation > 0.0f)) {  // Inside or on the boundary (also catches NaN input).
    return {maxSeparation - polygon.m_radius, b2Mul(xf.q, polygon.m_normals[bestFace])};
  }

  // Outside: the closest boundary point lies on a face the point is in front of (a face with
  // positive separation, usually one or two): compare squared distances to those faces and
  // take one square root for the winner. Faces wholly behind the point cannot be closer.
  float bestSquared = b2_maxFloat;
  b2Vec2 bestOffset(0.0f, 0.0f);
  int32 closestFace = bestFace;
  for (int32 i = 0; i < count; ++i) {
    if (!(b2Dot(polygon.m_normals[i], local - polygon.m_vertices[i]) > 0.0f)) continue;
    const b2Vec2 v1 = polygon.m_vertices[i];
    const b2Vec2 along = polygon.m_vertices[i + 1 < count ? i + 1 : 0] - v1;
    const b2Vec2 fromV1 = local - v1;
    const float lengthSquared = b2Dot(along, along);
    const float t = lengthSquared > 0.0f ? std::clamp(b2Dot(fromV1, along) / lengthSquared, 0.0f, 1.0f) : 0.0f;
    const b2Vec2 offset = fromV1 - t * along;
    const float squared = b2Dot(offset, offset);
    if (squared < bestSquared) bestSquared = squared, bestOffset = offset, closestFace = i;
  }
  const b2Vec2 normal = unitOr(bestOffset, polygon.m_normals[closestFace]);
  return {std::sqrt(bestSquared) - polygon.m_radius, b2Mul(xf.q, normal)};
}

// The Debian libbox2d keeps its asserts, so a bad index would abort inside GetChildEdge: check here.
void requireChild(const b2Shape& shape, int32 childIndex) {
  const int32 childCount = shape.GetChildCount();
  if (childIndex < 0 || childIndex >= childCount) {
    throw std::out_of_range("surge::box2d::distanceToShape: child index " + std::to_string(childIndex) +
                            " out of range for a shape with " + std::to_string(childCount) + " children");
  }
}

}  // namespace

ShapeDistance distanceToShape(const b2Shape& shape, const b2Transform& xf, int32 childIndex, b2Vec2 p) {
  switch (shape.GetType()) {
    case b2Shape::e_circle:
      requireChild(shape, childIndex);
      return circleDistance(static_cast<const b2CircleShape&>(shape), xf, p);
    case b2Shape::e_polygon:
      requireChild(shape, childIndex);
      return polygonDistance(static_cast<const b2PolygonShape&>(shape), xf, p);
    case b2Shape::e_edge:
      requireChild(shape, childIndex);
      return edgeDistance(static_cast<const b2EdgeShape&>(shape), xf, p);
    case b2Shape::e_chain: {
      requireChild(shape, childIndex);
      b2EdgeShape edge;  // Carries the chain's m_radius.
      static_cast<const b2ChainShape&>(shape).GetChildEdge(&edge, childIndex);
      return edgeDistance(edge, xf, p);
    }
    default:
      break;
  }
  throw std::invalid_argument("surge::box2d::distanceToShape: unsupported b2Shape type " +
                              std::to_string(static_cast<int>(shape.GetType())) +
                              " (expected circle, edge, polygon or chain)");
}

}  // namespace surge::box2d
