#pragma once
/// @file shape_distance.h
/// Point-to-shape signed distance and normal for Box2D 2.4.1 shapes (circle, polygon, edge,
/// chain child). Box2D 2.4 has no such query (LiquidFun patched a ComputeDistance into its
/// shapes); this is Surge's own. Units: metres for distances and coordinates.

#include <box2d/b2_math.h>
#include <box2d/b2_shape.h>
#include <box2d/b2_types.h>

#include "surge/export.h"

namespace surge::box2d {

/// Result of distanceToShape().
struct ShapeDistance {
  /// Signed distance (metre) from the point to the shape's surface, skin radius included:
  /// positive outside, zero on the surface, negative inside (circles and polygons only;
  /// edges and chains have no inside, so there it is only negative within m_radius).
  float distance;
  /// Unit normal (world frame) pointing from the shape toward the point; for a point
  /// inside, the outward normal of the nearest surface. Always finite and unit length.
  b2Vec2 normal;
};

/// Signed distance and normal from the world point `p` (metre) to child `childIndex` of
/// `shape` placed in the world by `xf`.
///
/// - b2CircleShape: |p - c| - m_radius. At the centre exactly the normal is (1, 0), the world x axis.
/// - b2PolygonShape: outside, the distance to the closest boundary point (face or vertex
///   region) and the direction from it to `p`; inside, minus the depth below the
///   least-penetrated face, with that face's normal. The skin m_radius (b2_polygonRadius)
///   is subtracted in both cases.
/// - b2EdgeShape: distance to the closest point of the segment minus m_radius, two-sided
///   (the one-sided flag and ghost vertices are ignored). A point on the segment gets the
///   segment's left normal (m_vertex2 - m_vertex1 turned by +90 degrees).
/// - b2ChainShape: child i is the edge from vertex i to i + 1 (b2ChainShape::GetChildEdge),
///   measured as a two-sided edge.
///
/// `p` must be finite; otherwise the distance is unspecified (the normal stays finite).
/// @throws std::out_of_range if `childIndex` is not in [0, shape.GetChildCount()).
/// @throws std::invalid_argument on a shape type other than the four above, or a polygon
///         whose m_count is not in [3, b2_maxPolygonVertices] (e.g. one never Set).
SURGE_API ShapeDistance distanceToShape(const b2Shape& shape, const b2Transform& xf, int32 childIndex, b2Vec2 p);

}  // namespace surge::box2d
