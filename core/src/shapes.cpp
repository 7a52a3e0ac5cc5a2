#include "surge/shapes.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <sstream>
#include <string>

#include "surge/error.h"

namespace surge {
namespace {

// Size-relative degeneracy threshold for polygons: an edge shorter than kRelTol * D, or an
// area below kRelTol * D^2 (D = bounding-box diagonal), is treated as zero. Float vertices
// carry ~6e-8 relative rounding, so anything this small is noise, not geometry.
constexpr double kRelTol = 1e-6;
// |sin(turn)| up to this counts as "straight" (collinear vertex allowed). Keeps the
// half-plane containment test exact to ~1e-6 * D even for slightly reflex float vertices.
constexpr double kSinTol = 1e-6;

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

// Rigid transform evaluated in double (cos/sin of the float angle in double), so all
// containment decisions use one accurate, consistent frame.
struct Frame {
  double c, s, tx, ty;
  explicit Frame(const Transform& xf)
      : c(std::cos(static_cast<double>(xf.angle))),
        s(std::sin(static_cast<double>(xf.angle))),
        tx(xf.position.x),
        ty(xf.position.y) {}
  void toWorld(double lx, double ly, double& wx, double& wy) const {
    wx = c * lx - s * ly + tx;
    wy = s * lx + c * ly + ty;
  }
  void toLocal(double wx, double wy, double& lx, double& ly) const {
    const double dx = wx - tx, dy = wy - ty;
    lx = c * dx + s * dy;
    ly = -s * dx + c * dy;
  }
};

// Validates a polygon outline; returns +1 if counter-clockwise, -1 if clockwise.
// `what` prefixes messages ("polygon", "box").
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

// A validated filled shape placed in the world with a tolerance: the single inside test
// shared by shapeContains and fillShape, plus the analytic row intervals fillShape uses to
// avoid testing every lattice point.
class Region {
 public:
  Region(const Shape& shape, const Transform& xf, double tol)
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

  /// The inside test, world point in double.
  bool contains(double wx, double wy) const {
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

  /// World bounding box of every point contains() can accept (approximately; callers add
  /// one lattice step of slack).
  void worldBounds(double& minX, double& maxX, double& minY, double& maxY) const {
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

  /// The x interval of the horizontal world line at `wy` inside the region (up to
  /// rounding; contains() has the final word). Empty when xLo > xHi.
  void rowInterval(double wy, double& xLo, double& xHi) const {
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

 private:
  const Shape& shape_;
  Frame frame_;
  double tol_;
  bool circle_;
  double rt_ = 0, wcx_ = 0, wcy_ = 0;                 // circle: radius + tol, world centre
  double minX_ = 0, maxX_ = 0, minY_ = 0, maxY_ = 0;  // polygon: local box grown by tol
};

// Lattice coordinate i * stride, rounded once to float (as emitted), back in double.
// NaN if it does not fit in a float (contains() then rejects it).
double latticeCoord(std::int64_t i, double stride) {
  const double d = static_cast<double>(i) * stride;
  if (std::abs(d) > double{FLT_MAX}) return NAN;
  return static_cast<float>(d);
}

std::int64_t latticeIndex(double v, const char* axis) {
  if (!(std::abs(v) <= kMaxLatticeIndex)) {
    failArg(std::string("fillShape: lattice index along ") + axis + " would be " + fmt(v) + ", beyond +-" +
            fmt(kMaxLatticeIndex) + " (shape too far from the origin for this stride)");
  }
  return static_cast<std::int64_t>(v);
}

void fillRegion(const Shape& shape, const Transform& xf, float stride, std::vector<Vec2>& out) {
  const double s = stride;
  const Region region(shape, xf, fillTolerance(stride));
  double minX, maxX, minY, maxY;
  region.worldBounds(minX, maxX, minY, maxY);
  // One step of slack each side: the exact decision is contains(), not these bounds.
  const std::int64_t iMin = latticeIndex(std::ceil(minX / s), "x") - 1;
  const std::int64_t iMax = latticeIndex(std::floor(maxX / s), "x") + 1;
  const std::int64_t jMin = latticeIndex(std::ceil(minY / s), "y") - 1;
  const std::int64_t jMax = latticeIndex(std::floor(maxY / s), "y") + 1;

  auto clampIndex = [&](double v) {
    if (!(v > static_cast<double>(iMin))) return iMin;  // also NaN
    if (v > static_cast<double>(iMax)) return iMax;
    return static_cast<std::int64_t>(v);
  };
  // Inclusive index range [lo, hi] of row j: analytic interval, then the ends are settled
  // by contains() so the result is exactly {i : contains(i * s, y)}.
  auto rowRange = [&](double y, std::int64_t& lo, std::int64_t& hi) {
    double xLo, xHi;
    region.rowInterval(y, xLo, xHi);
    lo = clampIndex(std::ceil(xLo / s));
    hi = clampIndex(std::floor(xHi / s));
    auto in = [&](std::int64_t i) { return region.contains(latticeCoord(i, s), y); };
    while (lo > iMin && in(lo - 1)) --lo;
    while (lo <= hi && !in(lo)) ++lo;
    while (hi < iMax && in(hi + 1)) ++hi;
    while (hi >= lo && !in(hi)) --hi;
  };

  // Pass 1: count (and refuse absurd outputs) before touching `out`.
  std::size_t count = 0;
  for (std::int64_t j = jMin; j <= jMax; ++j) {
    const double y = latticeCoord(j, s);
    if (std::isnan(y)) continue;
    std::int64_t lo, hi;
    rowRange(y, lo, hi);
    if (hi >= lo) count += static_cast<std::size_t>(hi - lo + 1);
    if (count > kMaxFillPoints) {
      failArg("fillShape: more than " + std::to_string(kMaxFillPoints) + " lattice points (stride " + fmt(stride) +
              " is too small for this shape)");
    }
  }
  // Pass 2: emit, row-major (j ascending, then i ascending).
  out.reserve(out.size() + count);
  for (std::int64_t j = jMin; j <= jMax; ++j) {
    const double y = latticeCoord(j, s);
    if (std::isnan(y)) continue;
    std::int64_t lo, hi;
    rowRange(y, lo, hi);
    for (std::int64_t i = lo; i <= hi; ++i) {
      out.push_back({static_cast<float>(latticeCoord(i, s)), static_cast<float>(y)});
    }
  }
}

void strokeShape(const Shape& shape, const Transform& xf, float stride, std::vector<Vec2>& out) {
  const auto& v = shape.vertices;
  const std::size_t n = v.size();
  const bool loop = shape.type == ShapeType::kChain && shape.loop;
  const std::size_t segments = loop ? n : n - 1;
  const Frame frame(xf);
  std::vector<double> wx(n), wy(n);
  for (std::size_t k = 0; k < n; ++k) {
    frame.toWorld(v[k].x, v[k].y, wx[k], wy[k]);
    if (!(std::abs(wx[k]) <= double{FLT_MAX}) || !(std::abs(wy[k]) <= double{FLT_MAX})) {
      failArg("fillShape: transformed vertex " + std::to_string(k) + " is outside the float range");
    }
  }
  // Intervals per segment: ceil(L / stride), minus a 1e-4 slack so a length that is a
  // multiple of the stride up to rounding does not get a spurious extra interval.
  std::vector<double> intervals(segments);
  double total = loop ? 0.0 : 1.0;
  for (std::size_t k = 0; k < segments; ++k) {
    const Vec2 a = v[k], b = v[(k + 1) % n];
    const double len = std::hypot(double{b.x} - a.x, double{b.y} - a.y);
    intervals[k] = std::max(1.0, std::ceil(len / stride - double{kFillToleranceFactor}));
    total += intervals[k];
  }
  if (total > static_cast<double>(kMaxFillPoints)) {
    failArg("fillShape: stroke would have " + fmt(total) + " points, more than " + std::to_string(kMaxFillPoints) +
            " (stride " + fmt(stride) + " is too small)");
  }
  out.reserve(out.size() + static_cast<std::size_t>(total));
  for (std::size_t k = 0; k < segments; ++k) {
    const std::size_t b = (k + 1) % n;
    const double dx = wx[b] - wx[k], dy = wy[b] - wy[k];
    const auto m = static_cast<std::int64_t>(intervals[k]);
    // The segment's end is the next segment's start: emit [0, m) only.
    for (std::int64_t q = 0; q < m; ++q) {
      const double t = static_cast<double>(q) / static_cast<double>(m);
      out.push_back({static_cast<float>(wx[k] + dx * t), static_cast<float>(wy[k] + dy * t)});
    }
  }
  if (!loop) out.push_back({static_cast<float>(wx[n - 1]), static_cast<float>(wy[n - 1])});
}

}  // namespace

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

float fillTolerance(float stride) { return kFillToleranceFactor * stride; }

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

void fillShape(const Shape& shape, const Transform& xf, float stride, std::vector<Vec2>& out) {
  checkStride(stride);
  checkTransform(xf);
  validateShape(shape);
  if (isFilled(shape)) {
    fillRegion(shape, xf, stride, out);
  } else {
    strokeShape(shape, xf, stride, out);
  }
}

}  // namespace surge
