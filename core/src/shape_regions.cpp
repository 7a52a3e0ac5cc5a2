// Where a placed shape lies: the Region inside test and row intervals, shapeContains and
// the outward-rounded bounding box shapeAabb.

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstddef>

#include "shape_checks.h"
#include "shape_frame.h"
#include "shape_region.h"
#include "surge/shapes.h"

namespace surge {
namespace detail {

Region::Region(const Shape& shape, const Transform& xf, double tol)
    : shape_(shape), frame_(xf), tol_(tol), circle_(shape.type == ShapeType::kCircle) {
  if (circle_) {
    rt_ = double{shape.radius} + tol;
    frame_.toWorld(shape.center.x, shape.center.y, wcx_, wcy_);
  } else {
    const auto& v = shape.vertices;
    minX_ = maxX_ = v[0].x;
    minY_ = maxY_ = v[0].y;
    for (const Vec2& p : v) {
      minX_ = std::min(minX_, double{p.x});
      maxX_ = std::max(maxX_, double{p.x});
      minY_ = std::min(minY_, double{p.y});
      maxY_ = std::max(maxY_, double{p.y});
    }
    // Also clip to the local bounding box grown by tol: without it the tolerance band
    // would extend far beyond sharp vertices (miter of offset half-planes).
    minX_ -= tol;
    maxX_ += tol;
    minY_ -= tol;
    maxY_ += tol;
  }
}

bool Region::contains(double wx, double wy) const {
  if (!std::isfinite(wx) || !std::isfinite(wy)) return false;
  double lx, ly;
  frame_.toLocal(wx, wy, lx, ly);
  if (circle_) {
    const double dx = lx - shape_.center.x, dy = ly - shape_.center.y;
    return dx * dx + dy * dy <= rt_ * rt_;
  }
  if (lx < minX_ || lx > maxX_ || ly < minY_ || ly > maxY_) return false;
  const auto& v = shape_.vertices;
  const std::size_t n = v.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 a = v[k], b = v[(k + 1) % n];
    const double ex = double{b.x} - a.x, ey = double{b.y} - a.y;
    // CCW: inside is to the left; allow a signed distance of -tol.
    if (ex * (ly - a.y) - ey * (lx - a.x) < -tol_ * std::sqrt(ex * ex + ey * ey)) return false;
  }
  return true;
}

void Region::worldBounds(double& minX, double& maxX, double& minY, double& maxY) const {
  if (circle_) {
    minX = wcx_ - rt_;
    maxX = wcx_ + rt_;
    minY = wcy_ - rt_;
    maxY = wcy_ + rt_;
    return;
  }
  minX = minY = INFINITY;
  maxX = maxY = -INFINITY;
  const double xs[2] = {minX_, maxX_}, ys[2] = {minY_, maxY_};
  for (double lx : xs) {
    for (double ly : ys) {
      double wx, wy;
      frame_.toWorld(lx, ly, wx, wy);
      minX = std::min(minX, wx);
      maxX = std::max(maxX, wx);
      minY = std::min(minY, wy);
      maxY = std::max(maxY, wy);
    }
  }
}

void Region::rowInterval(double wy, double& xLo, double& xHi) const {
  xLo = -INFINITY;
  xHi = INFINITY;
  if (circle_) {
    const double dy = wy - wcy_, q = rt_ * rt_ - dy * dy;
    if (q < 0.0) {
      xLo = xHi = wcx_;
      xLo = std::nextafter(xHi, INFINITY);  // empty, but near the centre
      return;
    }
    const double h = std::sqrt(q);
    xLo = wcx_ - h;
    xHi = wcx_ + h;
    return;
  }
  // Local point along the row: (ax + x * dx, ay + x * dy).
  const double dyw = wy - frame_.ty;
  const double ax = frame_.s * dyw - frame_.c * frame_.tx, dx = frame_.c;
  const double ay = frame_.c * dyw + frame_.s * frame_.tx, dy = -frame_.s;
  // Keep x with g0 + x * g1 >= 0.
  auto clip = [&](double g0, double g1) {
    if (g1 > 0.0) {
      xLo = std::max(xLo, -g0 / g1);
    } else if (g1 < 0.0) {
      xHi = std::min(xHi, -g0 / g1);
    } else if (g0 < 0.0) {
      xLo = INFINITY;
      xHi = -INFINITY;
    }
  };
  clip(ax - minX_, dx);
  clip(maxX_ - ax, -dx);
  clip(ay - minY_, dy);
  clip(maxY_ - ay, -dy);
  const auto& v = shape_.vertices;
  const std::size_t n = v.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 a = v[k], b = v[(k + 1) % n];
    const double ex = double{b.x} - a.x, ey = double{b.y} - a.y;
    clip(ex * (ay - a.y) - ey * (ax - a.x) + tol_ * std::sqrt(ex * ex + ey * ey), ex * dy - ey * dx);
  }
}

}  // namespace detail

namespace {

// Rounds a double to the float at or below (Down) / at or above (Up) it.
float roundDown(double d) {
  if (d < -double{FLT_MAX}) return -INFINITY;
  if (d > double{FLT_MAX}) return FLT_MAX;
  float f = static_cast<float>(d);
  if (double{f} > d) f = std::nextafter(f, -INFINITY);
  return f;
}
float roundUp(double d) {
  if (d > double{FLT_MAX}) return INFINITY;
  if (d < -double{FLT_MAX}) return -FLT_MAX;
  float f = static_cast<float>(d);
  if (double{f} < d) f = std::nextafter(f, INFINITY);
  return f;
}

}  // namespace

using detail::checkTransform;
using detail::failArg;
using detail::fmt;
using detail::Frame;
using detail::Region;

Aabb shapeAabb(const Shape& shape, const Transform& xf) {
  validateShape(shape);
  checkTransform(xf);
  const Frame frame(xf);
  double minX, maxX, minY, maxY;
  if (shape.type == ShapeType::kCircle) {
    double cx, cy;
    frame.toWorld(shape.center.x, shape.center.y, cx, cy);
    minX = cx - shape.radius;
    maxX = cx + shape.radius;
    minY = cy - shape.radius;
    maxY = cy + shape.radius;
  } else {
    minX = minY = INFINITY;
    maxX = maxY = -INFINITY;
    for (const Vec2& p : shape.vertices) {
      double wx, wy;
      frame.toWorld(p.x, p.y, wx, wy);
      minX = std::min(minX, wx);
      maxX = std::max(maxX, wx);
      minY = std::min(minY, wy);
      maxY = std::max(maxY, wy);
    }
  }
  return {{roundDown(minX), roundDown(minY)}, {roundUp(maxX), roundUp(maxY)}};
}

bool shapeContains(const Shape& shape, const Transform& xf, Vec2 worldPoint, float tolerance) {
  validateShape(shape);
  checkTransform(xf);
  if (!std::isfinite(tolerance) || !(tolerance >= 0.0f)) {
    failArg("shapeContains: tolerance must be finite and >= 0, got " + fmt(tolerance));
  }
  if (!isFilled(shape)) return false;
  return Region(shape, xf, tolerance).contains(worldPoint.x, worldPoint.y);
}

}  // namespace surge
