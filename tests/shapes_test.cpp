#include "surge/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "surge/error.h"

namespace surge {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// The lattice coordinate as the spec defines it: i * stride, rounded once to float.
float latticeCoord(long i, float stride) { return static_cast<float>(i) * stride; }

std::vector<Vec2> fill(const Shape& shape, const Transform& xf, float stride) {
  std::vector<Vec2> out;
  fillShape(shape, xf, stride, out);
  return out;
}

// Expects `fn` to throw surge::Error with `code` and a message containing `needle`.
void expectError(const std::function<void()>& fn, ErrorCode code, const std::string& needle) {
  try {
    fn();
    ADD_FAILURE() << "no exception; expected one mentioning '" << needle << "'";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message '" << e.what() << "' does not mention '" << needle << "'";
  }
}
void expectInvalidShape(const std::function<void()>& fn, const std::string& needle) {
  expectError(fn, ErrorCode::kInvalidShape, needle);
}

void expectRowMajor(const std::vector<Vec2>& pts) {
  for (std::size_t k = 1; k < pts.size(); ++k) {
    const Vec2 a = pts[k - 1], b = pts[k];
    ASSERT_TRUE(a.y < b.y || (a.y == b.y && a.x < b.x))
        << "order broken at " << k << ": (" << a.x << ", " << a.y << ") then (" << b.x << ", " << b.y << ")";
  }
}

// Compares a fill against an independent oracle `margin` (signed distance-like, metres,
// > 0 inside) over the whole lattice of the shape's AABB: lattice points clearly inside
// must be present, clearly outside absent; every output point must be a lattice point
// with index-based coordinates; the output equals the shapeContains(fillTolerance) set.
void expectMatchesOracle(const Shape& shape, const Transform& xf, float stride,
                         const std::function<double(double, double)>& margin) {
  const std::vector<Vec2> out = fill(shape, xf, stride);
  expectRowMajor(out);
  std::set<std::pair<long, long>> got;
  for (const Vec2& p : out) {
    const long i = std::lround(p.x / stride), j = std::lround(p.y / stride);
    ASSERT_EQ(p.x, latticeCoord(i, stride));
    ASSERT_EQ(p.y, latticeCoord(j, stride));
    ASSERT_TRUE(got.insert({i, j}).second) << "duplicate point";
    EXPECT_GE(margin(p.x, p.y), -2e-4 * stride) << "point outside: " << p.x << ", " << p.y;
  }
  const Aabb box = shapeAabb(shape, xf);
  const long i0 = static_cast<long>(std::floor(box.lower.x / stride)) - 2;
  const long i1 = static_cast<long>(std::ceil(box.upper.x / stride)) + 2;
  const long j0 = static_cast<long>(std::floor(box.lower.y / stride)) - 2;
  const long j1 = static_cast<long>(std::ceil(box.upper.y / stride)) + 2;
  std::size_t containsCount = 0, clearlyInside = 0;
  for (long j = j0; j <= j1; ++j) {
    for (long i = i0; i <= i1; ++i) {
      const float x = latticeCoord(i, stride), y = latticeCoord(j, stride);
      const double m = margin(x, y);
      const bool present = got.count({i, j}) != 0;
      if (m > 1e-3 * stride) {
        ++clearlyInside;
        EXPECT_TRUE(present) << "missing inside point " << x << ", " << y;
      }
      if (m < -1e-3 * stride) {
        EXPECT_FALSE(present) << "outside point " << x << ", " << y;
      }
      const bool c = shapeContains(shape, xf, {x, y}, fillTolerance(stride));
      EXPECT_EQ(c, present) << "fill and shapeContains disagree at " << x << ", " << y;
      containsCount += c;
    }
  }
  EXPECT_EQ(containsCount, out.size());
  EXPECT_GT(clearlyInside, 100u) << "test shape too small to be meaningful";
}

// Oracle helpers (independent of the implementation: plain double maths).
void worldToLocal(const Transform& xf, double x, double y, double& lx, double& ly) {
  const double c = std::cos(double{xf.angle}), s = std::sin(double{xf.angle});
  const double dx = x - xf.position.x, dy = y - xf.position.y;
  lx = c * dx + s * dy;
  ly = -s * dx + c * dy;
}
// Min signed distance to the edges of a CCW convex polygon (local frame).
double polygonMargin(const std::vector<Vec2>& v, double x, double y) {
  double m = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < v.size(); ++k) {
    const Vec2 a = v[k], b = v[(k + 1) % v.size()];
    const double ex = double{b.x} - a.x, ey = double{b.y} - a.y;
    m = std::min(m, (ex * (y - a.y) - ey * (x - a.x)) / std::hypot(ex, ey));
  }
  return m;
}

// ---------------------------------------------------------------- lattice fill

TEST(ShapesFill, BoxExactCount10082) {
  const float s = 0.075f;
  const float w = std::sqrt(5000.0f) * s, h = 2.0f * w;
  const auto pts = fill(Shape::box(w / 2, h / 2, {w / 2, h / 2}), Transform{}, s);
  ASSERT_EQ(pts.size(), 10082u);  // 71 x 142, both x = 0 and y = 0 included
  EXPECT_EQ(pts.front().x, 0.0f);
  EXPECT_EQ(pts.front().y, 0.0f);
  EXPECT_EQ(pts[70].x, latticeCoord(70, s));
  EXPECT_EQ(pts[70].y, 0.0f);
  EXPECT_EQ(pts[71].x, 0.0f);
  EXPECT_EQ(pts[71].y, latticeCoord(1, s));
  EXPECT_EQ(pts.back().x, latticeCoord(70, s));
  EXPECT_EQ(pts.back().y, latticeCoord(141, s));
  expectRowMajor(pts);
}

TEST(ShapesFill, BoxExactCount100k) {
  const float s = 0.075f;
  const float w = std::sqrt(50000.0f) * s, h = 2.0f * w;
  const auto pts = fill(Shape::box(w / 2, h / 2, {w / 2, h / 2}), Transform{}, s);
  ASSERT_EQ(pts.size(), 100352u);  // 224 x 448
  EXPECT_EQ(pts.back().x, latticeCoord(223, s));
  EXPECT_EQ(pts.back().y, latticeCoord(447, s));
  // Index-based coordinates: never accumulated.
  for (std::size_t k = 0; k < pts.size(); ++k) {
    ASSERT_EQ(pts[k].x, latticeCoord(static_cast<long>(k % 224), s));
    ASSERT_EQ(pts[k].y, latticeCoord(static_cast<long>(k / 224), s));
  }
}

TEST(ShapesFill, BoundaryOnLatticeIsIncluded) {
  // Every edge lies exactly on lattice lines (up to float rounding of i * 0.1f).
  EXPECT_EQ(fill(Shape::box(0.15f, 0.1f, {0.15f, 0.1f}), Transform{}, 0.1f).size(), 12u);  // 4x3
  EXPECT_EQ(fill(Shape::box(1.0f, 1.0f), Transform{}, 0.5f).size(), 25u);                  // 5x5
  EXPECT_EQ(fill(Shape::box(1.0f, 1.0f), Transform{{0.25f, 0.0f}, 0.0f}, 0.5f).size(), 20u);
  // A box smaller than the stride around a lattice point holds just that point.
  const auto one = fill(Shape::box(0.01f, 0.01f, {0.5f, 0.5f}), Transform{}, 0.5f);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].x, 0.5f);
  // ... and one between lattice points holds none.
  EXPECT_TRUE(fill(Shape::box(0.01f, 0.01f, {0.25f, 0.25f}), Transform{}, 0.5f).empty());
  // A box rotated by a quarter turn covers the same lattice (rotation rounding absorbed).
  EXPECT_EQ(fill(Shape::box(1.0f, 0.5f), Transform{{}, std::numbers::pi_v<float> / 2}, 0.5f).size(),
            15u);  // 3 (x) x 5 (y)
}

TEST(ShapesFill, RowMajorOrderAndAppend) {
  std::vector<Vec2> out = {{42.0f, 42.0f}};
  fillShape(Shape::box(0.5f, 0.25f, {}, 0.3f), Transform{{1.0f, 2.0f}, 0.2f}, 0.05f, out);
  ASSERT_GT(out.size(), 100u);
  EXPECT_EQ(out[0].x, 42.0f);  // appended, not replaced
  expectRowMajor(std::vector<Vec2>(out.begin() + 1, out.end()));
  // Explicit small case: 3 x 2 box, rows bottom to top, each left to right.
  const auto pts = fill(Shape::box(1.0f, 0.5f, {1.0f, 0.5f}), Transform{}, 1.0f);
  const std::vector<Vec2> expected = {{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {2, 1}};
  ASSERT_EQ(pts.size(), expected.size());
  for (std::size_t k = 0; k < pts.size(); ++k) EXPECT_TRUE(pts[k] == expected[k]) << k;
}

TEST(ShapesFill, CircleMatchesAreaAndBruteForce) {
  const Vec2 c = {0.123f, -0.456f};
  const float r = 1.7f, s = 0.05f;
  const Shape circle = Shape::circle(c, r);
  const auto pts = fill(circle, Transform{}, s);
  const double expected = std::numbers::pi * r * r / (s * s);  // ~3631.7
  // Lattice-count error of a disc is far below its perimeter in lattice steps (~214).
  EXPECT_NEAR(static_cast<double>(pts.size()), expected, 30.0);
  for (const Vec2& p : pts) EXPECT_LE(std::hypot(p.x - c.x, p.y - c.y), r + 2e-4 * s);
  expectMatchesOracle(circle, Transform{}, s, [&](double x, double y) { return r - std::hypot(x - c.x, y - c.y); });
  // Rotated and translated: the centre moves, the lattice stays world-aligned.
  const Transform xf{{-3.3f, 2.1f}, 0.7f};
  expectMatchesOracle(circle, xf, s, [&](double x, double y) {
    double lx, ly;
    worldToLocal(xf, x, y, lx, ly);
    return r - std::hypot(lx - c.x, ly - c.y);
  });
  // Lattice-centred circle: boundary points (+-r, 0), (0, +-r) exactly on the lattice.
  const auto centred = fill(Shape::circle({}, 1.0f), Transform{}, 0.5f);
  EXPECT_EQ(centred.size(), 13u);  // 1 + 4 + 4 + 4 (includes (+-1, 0), (0, +-1))
}

TEST(ShapesFill, RotatedBoxMatchesBruteForce) {
  const float hx = 0.8f, hy = 0.3f, boxAngle = 0.4f;
  const Vec2 bc = {0.1f, 0.2f};
  const Shape box = Shape::box(hx, hy, bc, boxAngle);
  const Transform xf{{1.5f, -0.7f}, 1.1f};
  expectMatchesOracle(box, xf, 0.037f, [&](double x, double y) {
    double lx, ly;
    worldToLocal(xf, x, y, lx, ly);
    double bx, by;
    worldToLocal(Transform{bc, boxAngle}, lx, ly, bx, by);
    return std::min(hx - std::abs(bx), hy - std::abs(by));
  });
  // The count approximates area / stride^2.
  const auto pts = fill(box, xf, 0.037f);
  EXPECT_NEAR(static_cast<double>(pts.size()), 4.0 * hx * hy / (0.037 * 0.037), 40.0);
}

TEST(ShapesFill, RotatedTranslatedPolygonMatchesBruteForce) {
  // Irregular convex hexagon given clockwise: the factory must normalise it.
  std::vector<Vec2> cw = {{0.0f, 1.0f}, {0.9f, 0.6f}, {1.1f, -0.4f}, {0.2f, -1.2f}, {-0.8f, -0.7f}, {-1.0f, 0.3f}};
  const Shape poly = Shape::polygon(cw);
  std::vector<Vec2> ccw(cw.rbegin(), cw.rend());
  ASSERT_GT(polygonMargin(poly.vertices, 0.0, 0.0), 0.0) << "not stored counter-clockwise";
  const Transform xf{{10.25f, -4.5f}, -2.3f};
  expectMatchesOracle(poly, xf, 0.041f, [&](double x, double y) {
    double lx, ly;
    worldToLocal(xf, x, y, lx, ly);
    return polygonMargin(ccw, lx, ly);
  });
}

TEST(ShapesFill, ManyVertexPolygonAccepted) {
  std::vector<Vec2> v;
  const int n = 1000;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * std::numbers::pi * k / n;
    v.push_back({static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a))});
  }
  const Shape poly = Shape::polygon(v);
  const auto pts = fill(poly, Transform{}, 0.02f);
  EXPECT_NEAR(static_cast<double>(pts.size()), std::numbers::pi / (0.02 * 0.02), 40.0);
}

TEST(ShapesFill, InvalidArguments) {
  const Shape box = Shape::box(1.0f, 1.0f);
  std::vector<Vec2> out = {{7.0f, 7.0f}};
  for (float stride : {0.0f, -0.1f, kNaN, kInf}) {
    expectError([&] { fillShape(box, Transform{}, stride, out); }, ErrorCode::kInvalidArgument, "stride");
  }
  expectError(
      [&] {
        fillShape(box, Transform{{kNaN, 0.0f}, 0.0f}, 0.1f, out);
      },
      ErrorCode::kInvalidArgument, "transform");
  expectError([&] { fillShape(box, Transform{{}, kInf}, 0.1f, out); }, ErrorCode::kInvalidArgument, "transform");
  // 4e8 points > 2^28: refused before allocating.
  expectError([&] { fillShape(Shape::box(5000.0f, 5000.0f), Transform{}, 0.5f, out); }, ErrorCode::kInvalidArgument,
              "lattice points");
  // Lattice indices too large for float coordinates.
  expectError(
      [&] {
        fillShape(Shape::circle({1e6f, 0.0f}, 1.0f), Transform{}, 1e-3f, out);
      },
      ErrorCode::kInvalidArgument, "lattice index");
  // Too many stroke points.
  expectError(
      [&] {
        fillShape(Shape::edge({0, 0}, {1e6f, 0}), Transform{}, 1e-3f, out);
      },
      ErrorCode::kInvalidArgument, "stroke");
  ASSERT_EQ(out.size(), 1u);  // unchanged on error
  EXPECT_EQ(out[0].x, 7.0f);
  // An invalid hand-built shape is rejected by fillShape too.
  expectInvalidShape(
      [&] {
        fillShape(Shape{ShapeType::kCircle, {}, -1.0f, {}, false}, Transform{}, 0.1f, out);
      },
      "radius");
}

// ---------------------------------------------------------------- containment

TEST(ShapesContains, PolygonVerticesAndEdgesInclusive) {
  const Shape tri = Shape::polygon({{0.0f, 0.0f}, {2.0f, 0.0f}, {0.5f, 1.5f}});
  for (const Transform& xf : {Transform{}, Transform{{3.0f, -1.0f}, 0.9f}}) {
    for (std::size_t k = 0; k < 3; ++k) {
      const Vec2 a = tri.vertices[k], b = tri.vertices[(k + 1) % 3];
      EXPECT_TRUE(shapeContains(tri, xf, xf.apply(a))) << "vertex " << k;
      const Vec2 mid = {0.5f * (a.x + b.x), 0.5f * (a.y + b.y)};
      EXPECT_TRUE(shapeContains(tri, xf, xf.apply(mid))) << "edge " << k;
    }
    EXPECT_TRUE(shapeContains(tri, xf, xf.apply({0.8f, 0.5f})));
    // Just outside each edge (1 mm), beyond the tolerance.
    EXPECT_FALSE(shapeContains(tri, xf, xf.apply({1.0f, -1e-3f})));
    EXPECT_FALSE(shapeContains(tri, xf, xf.apply({-1e-3f, 0.5f})));
    EXPECT_FALSE(shapeContains(tri, xf, xf.apply({1.25f + 1e-3f, 0.75f + 1e-3f})));
    EXPECT_FALSE(shapeContains(tri, xf, xf.apply({5.0f, 5.0f})));
  }
  // Exactly on the boundary with zero tolerance (identity: exact arithmetic).
  EXPECT_TRUE(shapeContains(tri, Transform{}, {2.0f, 0.0f}, 0.0f));
  EXPECT_TRUE(shapeContains(tri, Transform{}, {1.0f, 0.0f}, 0.0f));
  EXPECT_FALSE(shapeContains(tri, Transform{}, {1.0f, -1e-6f}, 0.0f));
  // The tolerance is honoured: 1e-6 outside is inside with 1e-5, outside with 1e-7.
  EXPECT_TRUE(shapeContains(tri, Transform{}, {1.0f, -1e-6f}, 1e-5f));
  EXPECT_FALSE(shapeContains(tri, Transform{}, {1.0f, -1e-6f}, 1e-7f));
  // Tolerance does not extend far past a sharp vertex.
  const Shape sliver = Shape::polygon({{0.0f, 0.0f}, {1.0f, 0.0f}, {1.0f, 0.01f}});
  EXPECT_FALSE(shapeContains(sliver, Transform{}, {-2e-3f, 0.0f}, 1e-3f));
}

TEST(ShapesContains, CircleEdgesChainsAndArguments) {
  const Shape c = Shape::circle({1.0f, 0.0f}, 0.5f);
  const Transform xf{{0.0f, 2.0f}, std::numbers::pi_v<float> / 2};  // centre -> (0, 3)
  EXPECT_TRUE(shapeContains(c, xf, {0.0f, 3.0f}));
  EXPECT_TRUE(shapeContains(c, xf, {0.5f, 3.0f}));  // on the boundary
  EXPECT_TRUE(shapeContains(c, xf, {0.0f, 2.5f}));
  EXPECT_FALSE(shapeContains(c, xf, {0.501f, 3.0f}));
  // Exactly on the circle with zero tolerance (identity: exact arithmetic) is inside.
  const Shape unit = Shape::circle({}, 1.0f);
  EXPECT_TRUE(shapeContains(unit, Transform{}, {1.0f, 0.0f}, 0.0f));
  EXPECT_TRUE(shapeContains(unit, Transform{}, {0.0f, -1.0f}, 0.0f));
  EXPECT_FALSE(shapeContains(unit, Transform{}, {1.0f + 1e-6f, 0.0f}, 0.0f));
  EXPECT_FALSE(shapeContains(c, xf, {1.0f, 0.0f}));  // local centre, not transformed
  EXPECT_FALSE(shapeContains(c, xf, {kNaN, 3.0f}));
  EXPECT_FALSE(shapeContains(c, xf, {kInf, 3.0f}));
  EXPECT_FALSE(shapeContains(Shape::edge({0, 0}, {1, 0}), Transform{}, {0.5f, 0.0f}));
  EXPECT_FALSE(shapeContains(Shape::chain({{0, 0}, {1, 0}, {1, 1}}, true), Transform{}, {0.9f, 0.1f}));
  expectError([&] { shapeContains(c, xf, {0, 0}, -1.0f); }, ErrorCode::kInvalidArgument, "tolerance");
  expectError([&] { shapeContains(c, xf, {0, 0}, kNaN); }, ErrorCode::kInvalidArgument, "tolerance");
  expectError([&] { shapeContains(c, Transform{{}, kNaN}, {0, 0}); }, ErrorCode::kInvalidArgument, "transform");
  EXPECT_TRUE(isFilled(c));
  EXPECT_TRUE(isFilled(Shape::box(1, 1)));
  EXPECT_FALSE(isFilled(Shape::edge({0, 0}, {1, 0})));
  EXPECT_FALSE(isFilled(Shape::chain({{0, 0}, {1, 0}}, false)));
}

TEST(ShapesAabb, TransformedShapes) {
  const Aabb a = shapeAabb(Shape::circle({1.0f, 0.0f}, 0.5f), Transform{{0.0f, 2.0f}, std::numbers::pi_v<float> / 2});
  EXPECT_NEAR(a.lower.x, -0.5f, 1e-6f);
  EXPECT_NEAR(a.upper.x, 0.5f, 1e-6f);
  EXPECT_NEAR(a.lower.y, 2.5f, 1e-6f);
  EXPECT_NEAR(a.upper.y, 3.5f, 1e-6f);
  // A 2 x 2 box turned 45 degrees spans +-sqrt(2).
  const Aabb b = shapeAabb(Shape::box(1.0f, 1.0f), Transform{{5.0f, 0.0f}, std::numbers::pi_v<float> / 4});
  EXPECT_NEAR(b.lower.x, 5.0f - std::numbers::sqrt2_v<float>, 1e-5f);
  EXPECT_NEAR(b.upper.y, std::numbers::sqrt2_v<float>, 1e-5f);
  const Aabb e = shapeAabb(Shape::chain({{0, 0}, {2, 1}, {-1, 3}}, false), Transform{});
  EXPECT_EQ(e.lower.x, -1.0f);
  EXPECT_EQ(e.lower.y, 0.0f);
  EXPECT_EQ(e.upper.x, 2.0f);
  EXPECT_EQ(e.upper.y, 3.0f);
  // Every fill point lies inside the AABB.
  const Shape poly = Shape::polygon({{0, 0}, {1, 0.2f}, {0.7f, 1}, {-0.3f, 0.8f}});
  const Transform xf{{0.3f, 0.1f}, 2.0f};
  const Aabb p = shapeAabb(poly, xf);
  for (const Vec2& q : fill(poly, xf, 0.03f)) {
    EXPECT_TRUE(q.x >= p.lower.x && q.x <= p.upper.x && q.y >= p.lower.y && q.y <= p.upper.y);
  }
}

// ---------------------------------------------------------------- stroking

// Distances between consecutive points.
std::vector<double> gaps(const std::vector<Vec2>& pts) {
  std::vector<double> d;
  for (std::size_t k = 1; k < pts.size(); ++k) {
    d.push_back(std::hypot(double{pts[k].x} - pts[k - 1].x, double{pts[k].y} - pts[k - 1].y));
  }
  return d;
}

TEST(ShapesStroke, EdgeCountsAndSpacing) {
  // Length 1, stride 0.3: ceil(3.33) = 4 intervals, 5 points spaced 0.25.
  auto pts = fill(Shape::edge({0, 0}, {1, 0}), Transform{}, 0.3f);
  ASSERT_EQ(pts.size(), 5u);
  for (double g : gaps(pts)) EXPECT_NEAR(g, 0.25, 1e-6);
  EXPECT_TRUE(pts.front() == (Vec2{0, 0}));
  EXPECT_TRUE(pts.back() == (Vec2{1, 0}));
  // Length an exact multiple of the stride: no extra interval.
  EXPECT_EQ(fill(Shape::edge({0, 0}, {1, 0}), Transform{}, 0.25f).size(), 5u);
  EXPECT_EQ(fill(Shape::edge({0, 0}, {0.3f, 0.4f}), Transform{}, 0.1f).size(), 6u);  // len 0.5
  // Shorter than the stride: just both ends.
  EXPECT_EQ(fill(Shape::edge({0, 0}, {0.01f, 0}), Transform{}, 1.0f).size(), 2u);
  // Transformed: ends follow xf; spacing <= stride.
  const Transform xf{{2.0f, 1.0f}, 0.6f};
  pts = fill(Shape::edge({-1, 0.5f}, {2, -0.3f}), xf, 0.07f);
  const double len = std::hypot(3.0, 0.8);
  ASSERT_EQ(pts.size(), static_cast<std::size_t>(std::ceil(len / 0.07)) + 1);
  EXPECT_NEAR(pts.front().x, xf.apply({-1, 0.5f}).x, 1e-5);
  EXPECT_NEAR(pts.back().y, xf.apply({2, -0.3f}).y, 1e-5);
  for (double g : gaps(pts)) {
    EXPECT_LE(g, 0.07 * (1 + 1e-4));
    EXPECT_NEAR(g, len / (pts.size() - 1), 1e-5);
  }
}

TEST(ShapesStroke, OpenChainSharesVertices) {
  // Segments of length 1 and 2, stride 0.5: 2 + 4 intervals, 7 points.
  const auto pts = fill(Shape::chain({{0, 0}, {1, 0}, {1, 2}}, false), Transform{}, 0.5f);
  ASSERT_EQ(pts.size(), 7u);
  EXPECT_TRUE(pts[2] == (Vec2{1, 0}));  // shared vertex once
  EXPECT_TRUE(pts.back() == (Vec2{1, 2}));
  for (double g : gaps(pts)) EXPECT_NEAR(g, 0.5, 1e-6);
  std::set<std::pair<float, float>> unique;
  for (const Vec2& p : pts) unique.insert({p.x, p.y});
  EXPECT_EQ(unique.size(), pts.size());
}

TEST(ShapesStroke, LoopChainDoesNotRepeatFirstVertex) {
  // Unit square, stride 0.3: 4 intervals per side, 16 points; the loop closes implicitly.
  const Shape square = Shape::chain({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, true);
  const auto pts = fill(square, Transform{}, 0.3f);
  ASSERT_EQ(pts.size(), 16u);
  EXPECT_TRUE(pts.front() == (Vec2{0, 0}));
  EXPECT_TRUE(pts[4] == (Vec2{1, 0}));
  EXPECT_NEAR(pts.back().x, 0.0, 1e-7);
  EXPECT_NEAR(pts.back().y, 0.25, 1e-7);
  auto g = gaps(pts);
  g.push_back(std::hypot(double{pts.back().x} - pts.front().x, double{pts.back().y} - pts.front().y));
  for (double d : g) EXPECT_NEAR(d, 0.25, 1e-6);
  // Same chain, open: 3 sides, 13 points.
  EXPECT_EQ(fill(Shape::chain(square.vertices, false), Transform{}, 0.3f).size(), 13u);
}

// ---------------------------------------------------------------- validation

TEST(ShapesValidation, CircleAndBox) {
  expectInvalidShape([] { Shape::circle({0, 0}, 0.0f); }, "radius");
  expectInvalidShape([] { Shape::circle({0, 0}, -1.0f); }, "> 0");
  expectInvalidShape([] { Shape::circle({0, 0}, kNaN); }, "not finite");
  expectInvalidShape([] { Shape::circle({0, 0}, kInf); }, "not finite");
  expectInvalidShape([] { Shape::circle({kNaN, 0}, 1.0f); }, "centre");
  expectInvalidShape([] { Shape::circle({0, kInf}, 1.0f); }, "not finite");
  expectInvalidShape([] { Shape::box(0.0f, 1.0f); }, "> 0");
  expectInvalidShape([] { Shape::box(1.0f, -1.0f); }, "> 0");
  expectInvalidShape([] { Shape::box(kNaN, 1.0f); }, "not finite");
  expectInvalidShape([] { Shape::box(1.0f, kInf); }, "not finite");
  expectInvalidShape([] { Shape::box(1.0f, 1.0f, {kNaN, 0}); }, "centre");
  expectInvalidShape([] { Shape::box(1.0f, 1.0f, {}, kInf); }, "angle");
  expectInvalidShape([] { Shape::box(1e-8f, 1.0f); }, "box");  // too thin: near-zero area
  EXPECT_NO_THROW(Shape::circle({1, 2}, 1e-3f));
  EXPECT_NO_THROW(Shape::box(1.0f, 2.0f, {3, 4}, 0.5f));
}

TEST(ShapesValidation, Polygon) {
  expectInvalidShape([] { Shape::polygon({}); }, "fewer than 3");
  expectInvalidShape([] { Shape::polygon({{0, 0}, {1, 0}}); }, "fewer than 3");
  expectInvalidShape([] { Shape::polygon({{0, 0}, {1, 0}, {kNaN, 1}}); }, "not finite");
  expectInvalidShape([] { Shape::polygon({{0, 0}, {kInf, 0}, {0, 1}}); }, "not finite");
  expectInvalidShape([] { Shape::polygon({{0, 0}, {1, 0}, {2, 0}}); }, "collinear");
  expectInvalidShape([] { Shape::polygon({{0, 0}, {1, 1}, {2, 2}, {3, 3}}); }, "collinear");
  // Nearly collinear: 1e-7 m off a 2 m line.
  expectInvalidShape([] { Shape::polygon({{0, 0}, {1, 1e-7f}, {2, 0}}); }, "area");
  expectInvalidShape([] { Shape::polygon({{0, 0}, {1, 0}, {1, 0}, {0, 1}}); }, "duplicate");
  expectInvalidShape([] { Shape::polygon({{0, 0}, {1, 0}, {0, 1}, {0, 0}}); }, "duplicate");
  // Concave (arrow head) and self-intersecting (bow tie, pentagram).
  expectInvalidShape([] { Shape::polygon({{0, 0}, {2, 1}, {0, 2}, {1, 1}}); }, "not convex");
  expectInvalidShape([] { Shape::polygon({{0, 0}, {1, 1}, {1, 0}, {0, 1}}); }, "not convex");
  std::vector<Vec2> star;
  for (int k = 0; k < 5; ++k) {
    const double a = 2.0 * std::numbers::pi * (2 * k) / 5;  // every second pentagon vertex
    star.push_back({static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a))});
  }
  expectInvalidShape([&] { Shape::polygon(star); }, "self-intersecting");
  expectInvalidShape([] { Shape::polygon({{0, 0}, {2, 0}, {1, 0}, {1, 1}}); }, "convex");  // fold
  // Valid: either winding, normalised to CCW; collinear intermediate vertex allowed.
  const Shape cw = Shape::polygon({{0, 0}, {0, 1}, {1, 1}, {1, 0}});
  EXPECT_GT(polygonMargin(cw.vertices, 0.5, 0.5), 0.0);
  EXPECT_NO_THROW(Shape::polygon({{0, 0}, {0.5f, 0}, {1, 0}, {1, 1}, {0, 1}}));
}

TEST(ShapesValidation, EdgeAndChain) {
  expectInvalidShape([] { Shape::edge({1, 2}, {1, 2}); }, "zero length");
  expectInvalidShape([] { Shape::edge({kNaN, 0}, {1, 2}); }, "not finite");
  expectInvalidShape([] { Shape::chain({}, false); }, "at least 2");
  expectInvalidShape([] { Shape::chain({{0, 0}}, false); }, "at least 2");
  expectInvalidShape([] { Shape::chain({{0, 0}, {1, 0}}, true); }, "at least 3");
  expectInvalidShape([] { Shape::chain({{0, 0}, {1, 0}, {1, 0}, {2, 2}}, false); }, "zero length");
  expectInvalidShape([] { Shape::chain({{0, 0}, {1, 0}, {1, 1}, {0, 0}}, true); }, "closing segment");
  expectInvalidShape([] { Shape::chain({{0, 0}, {1, kInf}}, false); }, "not finite");
  EXPECT_NO_THROW(Shape::chain({{0, 0}, {1, 0}}, false));
  EXPECT_NO_THROW(Shape::chain({{0, 0}, {1, 0}, {1, 1}, {0, 0}}, false));  // open may revisit
}

TEST(ShapesValidation, HandBuiltShapes) {
  EXPECT_NO_THROW(validateShape(Shape{ShapeType::kCircle, {1, 1}, 2.0f, {}, false}));
  EXPECT_NO_THROW(validateShape(Shape{ShapeType::kPolygon, {}, 0, {{0, 0}, {1, 0}, {0, 1}}, false}));
  expectInvalidShape([] { validateShape(Shape{}); }, "radius");  // default circle: radius 0
  expectInvalidShape(
      [] {
        validateShape(Shape{ShapeType::kPolygon, {}, 0, {{0, 0}, {0, 1}, {1, 0}}, false});
      },
      "clockwise");
  expectInvalidShape([] { validateShape(Shape{ShapeType::kPolygon, {}, 0, {}, false}); }, "fewer than 3");
  expectInvalidShape(
      [] {
        validateShape(Shape{ShapeType::kPolygon, {}, 0, {{0, 0}, {2, 1}, {0, 2}, {1, 1}}, false});
      },
      "not convex");
  expectInvalidShape(
      [] {
        validateShape(Shape{ShapeType::kEdge, {}, 0, {{0, 0}, {1, 0}, {2, 0}}, false});
      },
      "exactly 2");
  expectInvalidShape([] { validateShape(Shape{ShapeType::kChain, {}, 0, {{0, 0}, {1, 0}}, true}); }, "at least 3");
  // The other entry points validate too.
  expectInvalidShape(
      [] {
        shapeAabb(Shape{ShapeType::kEdge, {}, 0, {{0, 0}, {0, 0}}, false}, Transform{});
      },
      "zero length");
  expectInvalidShape(
      [] {
        shapeContains(Shape{ShapeType::kPolygon, {}, 0, {}, false}, Transform{}, {0, 0});
      },
      "fewer than 3");
}

}  // namespace
}  // namespace surge
