// The Shape factories: each builds a shape, validates it and normalises it (a polygon is
// stored counter-clockwise).

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "shape_checks.h"
#include "shape_frame.h"
#include "surge/shapes.h"

namespace surge {

using detail::checkChain;
using detail::checkCircle;
using detail::checkEdge;
using detail::checkPolygon;
using detail::failShape;
using detail::fmt;
using detail::Frame;

Shape Shape::circle(Vec2 center, float radius) {
  Shape shape;
  shape.type = ShapeType::kCircle;
  shape.center = center;
  shape.radius = radius;
  checkCircle(shape);
  return shape;
}

Shape Shape::box(float halfWidth, float halfHeight, Vec2 center, float angle) {
  if (!std::isfinite(halfWidth) || !std::isfinite(halfHeight)) {
    failShape("box: half extents (" + fmt(halfWidth) + ", " + fmt(halfHeight) + ") are not finite");
  }
  if (!(halfWidth > 0.0f) || !(halfHeight > 0.0f)) {
    failShape("box: half extents (" + fmt(halfWidth) + ", " + fmt(halfHeight) + ") must be > 0");
  }
  if (!isFinite(center)) failShape("box: centre " + fmt(center) + " is not finite");
  if (!std::isfinite(angle)) failShape("box: angle " + fmt(angle) + " is not finite");
  const Frame frame(Transform{center, angle});
  const double hx = halfWidth, hy = halfHeight;
  const double corners[4][2] = {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};  // CCW
  Shape shape;
  shape.type = ShapeType::kPolygon;
  shape.vertices.reserve(4);
  for (const auto& c : corners) {
    double wx, wy;
    frame.toWorld(c[0], c[1], wx, wy);
    shape.vertices.push_back({static_cast<float>(wx), static_cast<float>(wy)});
  }
  // Rounding to float can collapse a tiny box far from the origin: re-check it.
  if (checkPolygon(shape.vertices, "box") < 0) {
    std::reverse(shape.vertices.begin(), shape.vertices.end());
  }
  return shape;
}

Shape Shape::polygon(std::vector<Vec2> vertices) {
  Shape shape;
  shape.type = ShapeType::kPolygon;
  if (checkPolygon(vertices, "polygon") < 0) std::reverse(vertices.begin(), vertices.end());
  shape.vertices = std::move(vertices);
  return shape;
}

Shape Shape::edge(Vec2 a, Vec2 b) {
  Shape shape;
  shape.type = ShapeType::kEdge;
  shape.vertices = {a, b};
  checkEdge(shape);
  return shape;
}

Shape Shape::chain(std::vector<Vec2> vertices, bool loop) {
  Shape shape;
  shape.type = ShapeType::kChain;
  shape.vertices = std::move(vertices);
  shape.loop = loop;
  checkChain(shape);
  return shape;
}

}  // namespace surge
