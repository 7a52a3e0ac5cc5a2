// Shape validation: the checks every factory and validateShape apply, and the
// formatting and error helpers the shape files share.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <sstream>
#include <string>

#include "shape_checks.h"
#include "surge/error.h"
#include "surge/shapes.h"

namespace surge {
namespace detail {
namespace {

// Size-relative degeneracy threshold for polygons: an edge shorter than kRelTol * D, or an
// area below kRelTol * D^2 (D = bounding-box diagonal), is treated as zero. Float vertices
// carry ~6e-8 relative rounding, so anything this small is noise, not geometry.
constexpr double kRelTol = 1e-6;
// |sin(turn)| up to this counts as "straight" (collinear vertex allowed). Keeps the
// half-plane containment test exact to ~1e-6 * D even for slightly reflex float vertices.
constexpr double kSinTol = 1e-6;

}  // namespace

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(9);
  os << v;
  return os.str();
}
std::string fmt(Vec2 v) {
  // One stream (not "(" + ...): GCC 12 emits a false -Wrestrict on that concatenation.
  std::ostringstream os;
  os.precision(9);
  os << '(' << v.x << ", " << v.y << ')';
  return os.str();
}

[[noreturn]] void failShape(const std::string& message) { throw Error(ErrorCode::kInvalidShape, message); }
[[noreturn]] void failArg(const std::string& message) { throw Error(ErrorCode::kInvalidArgument, message); }

void checkTransform(const Transform& xf) {
  if (!isFinite(xf.position) || !std::isfinite(xf.angle)) {
    failArg("transform is not finite: position " + fmt(xf.position) + ", angle " + fmt(xf.angle));
  }
}

void checkStride(float stride) {
  if (!std::isfinite(stride) || !(stride > 0.0f)) {
    failArg("stride must be finite and > 0, got " + fmt(stride));
  }
}

int checkPolygon(const std::vector<Vec2>& v, const std::string& what) {
  const std::size_t n = v.size();
  if (n < 3) failShape(what + ": has " + std::to_string(n) + " vertices, fewer than 3");
  for (std::size_t i = 0; i < n; ++i) {
    if (!isFinite(v[i])) {
      failShape(what + ": vertex " + std::to_string(i) + " " + fmt(v[i]) + " is not finite");
    }
  }
  double minX = v[0].x, maxX = v[0].x, minY = v[0].y, maxY = v[0].y;
  for (const Vec2& p : v) {
    minX = std::min(minX, double{p.x});
    maxX = std::max(maxX, double{p.x});
    minY = std::min(minY, double{p.y});
    maxY = std::max(maxY, double{p.y});
  }
  const double diag = std::hypot(maxX - minX, maxY - minY);

  // Differences of floats are exact in double, so the edge vectors below are exact.
  auto edgeX = [&](std::size_t i) { return double{v[(i + 1) % n].x} - v[i].x; };
  auto edgeY = [&](std::size_t i) { return double{v[(i + 1) % n].y} - v[i].y; };

  for (std::size_t i = 0; i < n; ++i) {
    if (std::hypot(edgeX(i), edgeY(i)) <= kRelTol * diag) {
      failShape(what + ": consecutive vertices " + std::to_string(i) + " " + fmt(v[i]) + " and " +
                std::to_string((i + 1) % n) + " " + fmt(v[(i + 1) % n]) + " are duplicates (or nearly coincident)");
    }
  }

  // Turn at vertex i between edge i-1 and edge i.
  std::size_t firstPos = n, firstNeg = n;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t p = (i + n - 1) % n;
    const double ax = edgeX(p), ay = edgeY(p), bx = edgeX(i), by = edgeY(i);
    const double sinTurn = (ax * by - ay * bx) / (std::hypot(ax, ay) * std::hypot(bx, by));
    if (sinTurn > kSinTol && firstPos == n) firstPos = i;
    if (sinTurn < -kSinTol && firstNeg == n) firstNeg = i;
  }
  if (firstPos == n && firstNeg == n) {
    failShape(what + ": all vertices are collinear (degenerate, zero area)");
  }
  if (firstPos != n && firstNeg != n) {
    failShape(what + ": is not convex (it turns left at vertex " + std::to_string(firstPos) + " and right at vertex " +
              std::to_string(firstNeg) + "; self-intersecting or concave)");
  }
  const int sign = firstPos != n ? 1 : -1;

  // With all turns one way, the outline is convex and simple iff it winds exactly once:
  // total turning 2*pi (a star polygon turns 4*pi or more). A straight-back fold (sin ~ 0,
  // pointing backwards) is a degenerate turn of pi and is rejected on its own.
  double turning = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t p = (i + n - 1) % n;
    const double ax = edgeX(p), ay = edgeY(p), bx = edgeX(i), by = edgeY(i);
    const double cr = sign * (ax * by - ay * bx), dt = ax * bx + ay * by;
    if (std::abs(cr) <= kSinTol * std::hypot(ax, ay) * std::hypot(bx, by) && dt < 0.0) {
      failShape(what + ": is not convex: it folds back on itself at vertex " + std::to_string(i) + " " + fmt(v[i]));
    }
    turning += std::atan2(cr, dt);
  }
  if (turning > 3.0 * std::numbers::pi) {
    failShape(what + ": is self-intersecting (non-convex): the outline winds around " +
              std::to_string(static_cast<long>(std::lround(turning / (2.0 * std::numbers::pi)))) + " times");
  }

  // Shoelace relative to vertex 0 (better conditioned far from the origin).
  double twiceArea = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double ax = double{v[i].x} - v[0].x, ay = double{v[i].y} - v[0].y;
    const double bx = double{v[i + 1].x} - v[0].x, by = double{v[i + 1].y} - v[0].y;
    twiceArea += ax * by - ay * bx;
  }
  if (std::abs(0.5 * twiceArea) <= kRelTol * diag * diag) {
    failShape(what + ": has near-zero area " + fmt(0.5 * twiceArea) +
              " m^2 for its size (degenerate, nearly collinear)");
  }
  return sign;
}

void checkCircle(const Shape& shape) {
  if (!isFinite(shape.center)) failShape("circle: centre " + fmt(shape.center) + " is not finite");
  if (!std::isfinite(shape.radius)) failShape("circle: radius " + fmt(shape.radius) + " is not finite");
  if (!(shape.radius > 0.0f)) failShape("circle: radius " + fmt(shape.radius) + " must be > 0");
}

void checkEdge(const Shape& shape) {
  const auto& v = shape.vertices;
  if (v.size() != 2) {
    failShape("edge: needs exactly 2 vertices, has " + std::to_string(v.size()));
  }
  for (std::size_t i = 0; i < 2; ++i) {
    if (!isFinite(v[i])) failShape("edge: vertex " + std::to_string(i) + " " + fmt(v[i]) + " is not finite");
  }
  if (v[0] == v[1]) failShape("edge: has zero length (both ends at " + fmt(v[0]) + ")");
}

void checkChain(const Shape& shape) {
  const auto& v = shape.vertices;
  const std::size_t n = v.size();
  const std::string what = shape.loop ? "loop chain" : "chain";
  if (n < 2) failShape(what + ": has " + std::to_string(n) + " vertices, needs at least 2");
  if (shape.loop && n < 3) {
    failShape(what + ": has " + std::to_string(n) + " vertices, a loop needs at least 3");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!isFinite(v[i])) {
      failShape(what + ": vertex " + std::to_string(i) + " " + fmt(v[i]) + " is not finite");
    }
  }
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (v[i] == v[i + 1]) {
      failShape(what + ": segment " + std::to_string(i) + " has zero length (duplicate vertices " + std::to_string(i) +
                " and " + std::to_string(i + 1) + " at " + fmt(v[i]) + ")");
    }
  }
  if (shape.loop && v[n - 1] == v[0]) {
    failShape(what + ": closing segment has zero length (the last vertex repeats the first " + fmt(v[0]) +
              "; a loop closes implicitly)");
  }
}

}  // namespace detail

using detail::checkChain;
using detail::checkCircle;
using detail::checkEdge;
using detail::checkPolygon;
using detail::failShape;

void validateShape(const Shape& shape) {
  switch (shape.type) {
    case ShapeType::kCircle:
      checkCircle(shape);
      return;
    case ShapeType::kPolygon:
      if (checkPolygon(shape.vertices, "polygon") < 0) {
        failShape(
            "polygon: vertices are clockwise; a stored polygon must be counter-clockwise "
            "(Shape::polygon normalises the winding)");
      }
      return;
    case ShapeType::kEdge:
      checkEdge(shape);
      return;
    case ShapeType::kChain:
      checkChain(shape);
      return;
  }
  failShape("shape: unknown type " + std::to_string(static_cast<int>(shape.type)));
}

bool isFilled(const Shape& shape) { return shape.type == ShapeType::kCircle || shape.type == ShapeType::kPolygon; }

}  // namespace surge
