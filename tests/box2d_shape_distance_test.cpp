// surge::box2d::distanceToShape against a brute-force oracle: the shape's boundary sampled
// densely in world space (double precision, built from the shape's defining data, not from
// the code under test), the distance taken as the minimum over the samples and the normal
// as the direction between the point and its nearest samples.
#include <box2d/box2d.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "surge/box2d/shape_distance.h"

namespace surge::box2d {
namespace {

// Boundary samples per shape: the spacing sets the oracle's own accuracy.
constexpr int kBoundarySamples = 20000;
// The normal tolerance of the brief; the oracle's angular error (spacing / distance) is added.
constexpr double kNormalTolerance = 1e-3;
// Below this distance to the boundary the direction to the nearest sample means little.
constexpr double kMinDistanceForNormal = 1e-3;
constexpr int kMaxReported = 6;

struct DVec {
  double x = 0;
  double y = 0;
};
DVec operator-(DVec a, DVec b) { return {a.x - b.x, a.y - b.y}; }
DVec operator+(DVec a, DVec b) { return {a.x + b.x, a.y + b.y}; }
DVec operator*(double s, DVec a) { return {s * a.x, s * a.y}; }
double dot(DVec a, DVec b) { return a.x * b.x + a.y * b.y; }
double cross(DVec a, DVec b) { return a.x * b.y - a.y * b.x; }
double length(DVec a) { return std::hypot(a.x, a.y); }
DVec toD(b2Vec2 v) { return {v.x, v.y}; }
b2Vec2 toF(DVec v) { return b2Vec2(static_cast<float>(v.x), static_cast<float>(v.y)); }

// The transform's definition (rotate, then translate), evaluated in double.
DVec toWorld(const b2Transform& xf, b2Vec2 local) {
  const double c = xf.q.c, s = xf.q.s;
  return {c * local.x - s * local.y + xf.p.x, s * local.x + c * local.y + xf.p.y};
}

// What distanceToShape should return for a point, per the sampled boundary.
struct Oracle {
  std::vector<DVec> samples;           // World points on the shape's core boundary (no skin).
  double spacing = 0;                  // Largest gap between neighbouring samples.
  std::function<bool(DVec)> inside;    // Solid shapes only; empty for edges and chains.
  double radius = 0;                   // Skin subtracted from the core distance.
  std::vector<DVec> interestingSpots;  // World vertices / segment ends, to probe nearby.
};

// Samples the world segment [a, b] with both ends, at most `step` apart.
void sampleSegment(DVec a, DVec b, double step, Oracle& oracle) {
  const double len = length(b - a);
  const int gaps = std::max(1, static_cast<int>(std::ceil(len / step)));
  for (int k = 0; k <= gaps; ++k) oracle.samples.push_back(a + (static_cast<double>(k) / gaps) * (b - a));
  oracle.spacing = std::max(oracle.spacing, len / gaps);
}

Oracle circleOracle(b2Vec2 localCenter, double radius, const b2Transform& xf) {
  Oracle oracle;
  const DVec center = toWorld(xf, localCenter);
  for (int k = 0; k < kBoundarySamples; ++k) {
    const double angle = 2 * std::numbers::pi * k / kBoundarySamples;
    oracle.samples.push_back({center.x + radius * std::cos(angle), center.y + radius * std::sin(angle)});
  }
  oracle.spacing = 2 * std::numbers::pi * radius / kBoundarySamples;
  oracle.inside = [center, radius](DVec p) { return length(p - center) < radius; };
  oracle.interestingSpots = {center};
  return oracle;
}

// A closed convex outline through `localVertices` (either winding), skin `radius`.
Oracle polygonOracle(const std::vector<b2Vec2>& localVertices, double radius, const b2Transform& xf) {
  Oracle oracle;
  std::vector<DVec> world;
  for (b2Vec2 v : localVertices) world.push_back(toWorld(xf, v));
  double perimeter = 0, twiceArea = 0;
  for (std::size_t i = 0; i < world.size(); ++i) {
    const DVec a = world[i], b = world[(i + 1) % world.size()];
    perimeter += length(b - a);
    twiceArea += cross(a, b);
  }
  for (std::size_t i = 0; i < world.size(); ++i) {
    sampleSegment(world[i], world[(i + 1) % world.size()], perimeter / kBoundarySamples, oracle);
  }
  const double orientation = twiceArea > 0 ? 1.0 : -1.0;
  oracle.inside = [world, orientation](DVec p) {
    for (std::size_t i = 0; i < world.size(); ++i) {
      const DVec a = world[i], b = world[(i + 1) % world.size()];
      if (orientation * cross(b - a, p - a) <= 0) return false;
    }
    return true;
  };
  oracle.radius = radius;
  oracle.interestingSpots = world;
  return oracle;
}

Oracle segmentOracle(b2Vec2 localA, b2Vec2 localB, double radius, const b2Transform& xf) {
  Oracle oracle;
  const DVec a = toWorld(xf, localA), b = toWorld(xf, localB);
  sampleSegment(a, b, length(b - a) / kBoundarySamples, oracle);
  oracle.radius = radius;
  oracle.interestingSpots = {a, b};
  return oracle;
}

// Empty if `result` (for world point `p`) agrees with the oracle; otherwise what is wrong.
std::string checkPoint(const Oracle& oracle, b2Vec2 p, const ShapeDistance& result) {
  std::ostringstream error;
  error.precision(9);
  const double normalLength = length(toD(result.normal));
  if (!std::isfinite(result.distance) || !std::isfinite(result.normal.x) || !std::isfinite(result.normal.y) ||
      std::abs(normalLength - 1.0) > 1e-5) {
    error << "non-finite or non-unit result: distance " << result.distance << ", normal (" << result.normal.x << ", "
          << result.normal.y << ")";
    return error.str();
  }

  const DVec point = toD(p);
  double nearest = INFINITY;
  for (DVec q : oracle.samples) nearest = std::min(nearest, length(point - q));
  const bool inside = oracle.inside && oracle.inside(point);
  const double expectedDistance = (inside ? -nearest : nearest) - oracle.radius;
  // The nearest sample lies at most spacing / 2 along the boundary from the true nearest
  // point: it overestimates the distance by at most (spacing / 2)^2 / (2 * distance), and
  // by spacing / 2 when the point is about on the boundary. 1e-5: float rounding.
  const double h = oracle.spacing;
  const double distanceTolerance = 1e-5 + h * h / (2 * std::max(nearest, h));
  if (std::abs(result.distance - expectedDistance) > distanceTolerance) {
    error << "distance " << result.distance << ", expected " << expectedDistance << " ("
          << (inside ? "inside" : "outside") << ", tolerance " << distanceTolerance << ")";
    return error.str();
  }

  if (nearest < kMinDistanceForNormal) return {};
  // Any sample about as near as the nearest one is a valid foot point: ties (a point on the
  // medial axis of a polygon, equidistant from two faces) accept either face.
  const double normalTolerance = kNormalTolerance + h / nearest;
  double bestMismatch = INFINITY;
  for (DVec q : oracle.samples) {
    const double d = length(point - q);
    if (d > nearest + distanceTolerance) continue;
    const DVec fromShape = inside ? (1 / d) * (q - point) : (1 / d) * (point - q);
    bestMismatch = std::min(bestMismatch, length(fromShape - toD(result.normal)));
  }
  if (bestMismatch > normalTolerance) {
    error << "normal (" << result.normal.x << ", " << result.normal.y << ") is " << bestMismatch
          << " from the direction to the nearest boundary samples (" << (inside ? "inside" : "outside") << ", distance "
          << nearest << ", tolerance " << normalTolerance << ")";
    return error.str();
  }
  return {};
}

// Points around the shape: uniform in its bounding box grown by `margin`, a set forced
// inside (solid shapes), and a cluster around every vertex / segment end.
std::vector<b2Vec2> probePoints(const Oracle& oracle, double margin, std::mt19937& rng) {
  DVec lower{INFINITY, INFINITY}, upper{-INFINITY, -INFINITY};
  for (DVec q : oracle.samples) {
    lower = {std::min(lower.x, q.x), std::min(lower.y, q.y)};
    upper = {std::max(upper.x, q.x), std::max(upper.y, q.y)};
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto inBox = [&](double grow) {
    return DVec{lower.x - grow + unit(rng) * (upper.x - lower.x + 2 * grow),
                lower.y - grow + unit(rng) * (upper.y - lower.y + 2 * grow)};
  };
  std::vector<b2Vec2> points;
  for (int k = 0; k < 500; ++k) points.push_back(toF(inBox(margin)));
  if (oracle.inside) {
    for (int found = 0, tries = 0; found < 200 && tries < 100000; ++tries) {
      const DVec p = inBox(0.0);
      if (oracle.inside(p)) {
        points.push_back(toF(p));
        ++found;
      }
    }
  }
  for (DVec spot : oracle.interestingSpots) {
    for (int k = 0; k < 60; ++k) {
      const double angle = 2 * std::numbers::pi * unit(rng);
      const double r = 0.15 * unit(rng);
      points.push_back(toF({spot.x + r * std::cos(angle), spot.y + r * std::sin(angle)}));
    }
  }
  return points;
}

// Runs every point through distanceToShape and the oracle; reports the first few mismatches.
void expectMatchesOracle(const b2Shape& shape, const b2Transform& xf, int32 childIndex, const Oracle& oracle,
                         const std::vector<b2Vec2>& points) {
  int failures = 0, insideCount = 0;
  std::ostringstream report;
  for (b2Vec2 p : points) {
    if (oracle.inside && oracle.inside(toD(p))) ++insideCount;
    const std::string error = checkPoint(oracle, p, distanceToShape(shape, xf, childIndex, p));
    if (error.empty()) continue;
    if (++failures <= kMaxReported) report << "\n  at (" << p.x << ", " << p.y << "): " << error;
  }
  EXPECT_EQ(failures, 0) << failures << " of " << points.size() << " points disagree:" << report.str();
  if (oracle.inside) {
    EXPECT_GE(insideCount, 200) << "too few inside points to test the inside branch";
  }
}

void expectUnitFinite(const ShapeDistance& result) {
  EXPECT_TRUE(std::isfinite(result.distance));
  EXPECT_TRUE(std::isfinite(result.normal.x) && std::isfinite(result.normal.y));
  EXPECT_NEAR(std::hypot(result.normal.x, result.normal.y), 1.0, 1e-6);
}

b2PolygonShape makePolygon(const std::vector<b2Vec2>& vertices) {
  b2PolygonShape polygon;
  polygon.Set(vertices.data(), static_cast<int32>(vertices.size()));
  return polygon;
}

const b2Transform kIdentity(b2Vec2(0.0f, 0.0f), b2Rot(0.0f));

// An irregular convex hexagon, listed out of order on purpose (b2PolygonShape::Set builds
// the hull); its outline in counter-clockwise order follows.
const std::vector<b2Vec2> kHexagonScrambled = {{1.1f, 0.8f},  {-1.2f, -0.4f}, {1.4f, -0.2f},
                                               {-0.2f, 1.1f}, {0.3f, -0.9f},  {-1.0f, 0.6f}};
const std::vector<b2Vec2> kHexagonOutline = {{-1.2f, -0.4f}, {0.3f, -0.9f}, {1.4f, -0.2f},
                                             {1.1f, 0.8f},   {-0.2f, 1.1f}, {-1.0f, 0.6f}};

TEST(ShapeDistance, CircleMatchesBruteForce) {
  std::mt19937 rng(20240611);
  b2CircleShape circle;
  circle.m_p.Set(0.4f, -0.3f);
  circle.m_radius = 0.75f;
  const b2Transform xf(b2Vec2(-2.0f, 1.5f), b2Rot(1.1f));
  const Oracle oracle = circleOracle(circle.m_p, circle.m_radius, xf);
  expectMatchesOracle(circle, xf, 0, oracle, probePoints(oracle, 1.0, rng));
}

TEST(ShapeDistance, CircleCentreAndBoundary) {
  b2CircleShape circle;
  circle.m_radius = 0.5f;
  const ShapeDistance atOrigin = distanceToShape(circle, kIdentity, 0, b2Vec2(0.0f, 0.0f));
  EXPECT_EQ(atOrigin.distance, -0.5f);
  EXPECT_EQ(atOrigin.normal.x, 1.0f);
  EXPECT_EQ(atOrigin.normal.y, 0.0f);

  // The world centre of a moved circle, from Box2D's own transform.
  circle.m_p.Set(0.25f, -1.5f);
  const b2Transform xf(b2Vec2(3.0f, -7.0f), b2Rot(2.3f));
  const ShapeDistance atCentre = distanceToShape(circle, xf, 0, b2Mul(xf, circle.m_p));
  EXPECT_EQ(atCentre.distance, -0.5f);
  EXPECT_EQ(atCentre.normal.x, 1.0f);
  EXPECT_EQ(atCentre.normal.y, 0.0f);

  // A hair off the centre: still a unit normal, never NaN.
  const b2Vec2 nearCentre = b2Mul(xf, circle.m_p) + b2Vec2(1e-30f, -1e-32f);
  expectUnitFinite(distanceToShape(circle, xf, 0, nearCentre));

  const DVec center = toWorld(xf, circle.m_p);
  for (int k = 0; k < 16; ++k) {
    const double angle = 2 * std::numbers::pi * k / 16;
    const b2Vec2 onBoundary = toF({center.x + 0.5 * std::cos(angle), center.y + 0.5 * std::sin(angle)});
    const ShapeDistance result = distanceToShape(circle, xf, 0, onBoundary);
    expectUnitFinite(result);
    EXPECT_NEAR(result.distance, 0.0, 1e-5);
    EXPECT_NEAR(result.normal.x, std::cos(angle), 1e-4);
    EXPECT_NEAR(result.normal.y, std::sin(angle), 1e-4);
  }
}

TEST(ShapeDistance, BoxMatchesBruteForce) {
  std::mt19937 rng(7);
  b2PolygonShape box;
  box.SetAsBox(1.0f, 0.5f);
  ASSERT_EQ(box.m_radius, b2_polygonRadius);
  const std::vector<b2Vec2> outline = {{-1.0f, -0.5f}, {1.0f, -0.5f}, {1.0f, 0.5f}, {-1.0f, 0.5f}};
  const Oracle oracle = polygonOracle(outline, b2_polygonRadius, kIdentity);
  expectMatchesOracle(box, kIdentity, 0, oracle, probePoints(oracle, 1.0, rng));
}

TEST(ShapeDistance, BoxBoundaryAndCorners) {
  b2PolygonShape box;
  box.SetAsBox(1.0f, 0.5f);
  struct Case {
    b2Vec2 point;
    std::vector<b2Vec2> acceptedNormals;  // A corner may report either adjacent face.
  };
  const std::vector<Case> cases = {
      {{1.0f, 0.2f}, {{1.0f, 0.0f}}},
      {{-1.0f, -0.3f}, {{-1.0f, 0.0f}}},
      {{0.3f, 0.5f}, {{0.0f, 1.0f}}},
      {{-0.7f, -0.5f}, {{0.0f, -1.0f}}},
      {{1.0f, 0.5f}, {{1.0f, 0.0f}, {0.0f, 1.0f}}},
      {{-1.0f, -0.5f}, {{-1.0f, 0.0f}, {0.0f, -1.0f}}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(::testing::Message() << "point (" << c.point.x << ", " << c.point.y << ")");
    const ShapeDistance result = distanceToShape(box, kIdentity, 0, c.point);
    expectUnitFinite(result);
    EXPECT_NEAR(result.distance, -b2_polygonRadius, 1e-6);
    const bool accepted = std::any_of(c.acceptedNormals.begin(), c.acceptedNormals.end(), [&](b2Vec2 n) {
      return std::abs(n.x - result.normal.x) < 1e-6f && std::abs(n.y - result.normal.y) < 1e-6f;
    });
    EXPECT_TRUE(accepted) << "normal (" << result.normal.x << ", " << result.normal.y << ")";
  }
  // Deep inside, at the centre: least-penetrated faces are the long ones (depth 0.5).
  const ShapeDistance centre = distanceToShape(box, kIdentity, 0, b2Vec2(0.0f, 0.0f));
  EXPECT_NEAR(centre.distance, -0.5 - b2_polygonRadius, 1e-6);
  EXPECT_NEAR(std::abs(centre.normal.y), 1.0, 1e-6);
}

TEST(ShapeDistance, RotatedIrregularPolygonMatchesBruteForce) {
  std::mt19937 rng(99);
  const b2PolygonShape polygon = makePolygon(kHexagonScrambled);
  ASSERT_EQ(polygon.m_count, 6);
  const b2Transform xf(b2Vec2(3.5f, -2.0f), b2Rot(0.7f));
  const Oracle oracle = polygonOracle(kHexagonOutline, polygon.m_radius, xf);
  expectMatchesOracle(polygon, xf, 0, oracle, probePoints(oracle, 1.5, rng));

  // Points on the world boundary (float rounding puts them a hair off): about -m_radius.
  for (std::size_t i = 0; i < kHexagonOutline.size(); ++i) {
    const b2Vec2 a = kHexagonOutline[i], b = kHexagonOutline[(i + 1) % kHexagonOutline.size()];
    for (float t : {0.0f, 0.3f, 0.5f, 0.9f}) {
      const b2Vec2 onBoundary = toF(toWorld(xf, a + t * (b - a)));
      const ShapeDistance result = distanceToShape(polygon, xf, 0, onBoundary);
      expectUnitFinite(result);
      EXPECT_NEAR(result.distance, -b2_polygonRadius, 1e-5) << "face " << i << ", t " << t;
    }
  }
}

TEST(ShapeDistance, ThinTriangleMatchesBruteForce) {
  // Sharp corners: long vertex regions and a medial axis close to the faces.
  std::mt19937 rng(3);
  const std::vector<b2Vec2> outline = {{0.0f, 0.0f}, {3.0f, 0.0f}, {0.2f, 0.4f}};
  const b2PolygonShape triangle = makePolygon(outline);
  const b2Transform xf(b2Vec2(-1.0f, 4.0f), b2Rot(-2.0f));
  const Oracle oracle = polygonOracle(outline, triangle.m_radius, xf);
  expectMatchesOracle(triangle, xf, 0, oracle, probePoints(oracle, 1.0, rng));
}

TEST(ShapeDistance, PolygonRadiusIsSubtracted) {
  // Box2D wants b2_polygonRadius, but the skin is honoured whatever it is.
  std::mt19937 rng(11);
  b2PolygonShape polygon = makePolygon(kHexagonScrambled);
  polygon.m_radius = 0.2f;
  const b2Transform xf(b2Vec2(0.5f, 0.5f), b2Rot(-0.4f));
  const Oracle oracle = polygonOracle(kHexagonOutline, 0.2, xf);
  expectMatchesOracle(polygon, xf, 0, oracle, probePoints(oracle, 1.0, rng));
}

TEST(ShapeDistance, EdgeMatchesBruteForce) {
  std::mt19937 rng(5);
  b2EdgeShape edge;
  edge.SetTwoSided(b2Vec2(-0.8f, 0.3f), b2Vec2(1.2f, -0.4f));
  ASSERT_EQ(edge.m_radius, b2_polygonRadius);
  const b2Transform xf(b2Vec2(1.0f, 2.0f), b2Rot(2.5f));
  const Oracle oracle = segmentOracle(edge.m_vertex1, edge.m_vertex2, edge.m_radius, xf);
  std::vector<b2Vec2> points = probePoints(oracle, 1.0, rng);
  // Beyond both ends, about on the segment's line and off it.
  const DVec a = oracle.interestingSpots[0], b = oracle.interestingSpots[1];
  const DVec along = (1 / length(b - a)) * (b - a), left{-along.y, along.x};
  std::uniform_real_distribution<double> beyond(0.0, 0.6), off(-0.3, 0.3);
  for (int k = 0; k < 100; ++k) {
    points.push_back(toF(b + beyond(rng) * along + off(rng) * left));
    points.push_back(toF(a - beyond(rng) * along + off(rng) * left));
  }
  expectMatchesOracle(edge, xf, 0, oracle, points);
}

TEST(ShapeDistance, OneSidedEdgeIsMeasuredTwoSided) {
  std::mt19937 rng(6);
  b2EdgeShape edge;
  edge.SetOneSided(b2Vec2(-2.0f, 0.0f), b2Vec2(-1.0f, 0.0f), b2Vec2(1.0f, 0.5f), b2Vec2(2.0f, 0.0f));
  const Oracle oracle = segmentOracle(edge.m_vertex1, edge.m_vertex2, edge.m_radius, kIdentity);
  expectMatchesOracle(edge, kIdentity, 0, oracle, probePoints(oracle, 1.0, rng));
}

TEST(ShapeDistance, PointOnEdgeGetsLeftNormal) {
  // Exactly representable points on the segment (identity transform): the left normal.
  struct Case {
    b2Vec2 v1, v2, point;
  };
  const std::vector<Case> cases = {
      {{-1.0f, 0.5f}, {2.0f, 0.5f}, {0.3f, 0.5f}},   // Horizontal.
      {{0.0f, 0.0f}, {1.0f, 1.0f}, {0.25f, 0.25f}},  // Diagonal.
      {{0.0f, 2.0f}, {0.0f, -1.0f}, {0.0f, 0.75f}},  // Vertical, pointing down.
      {{-1.0f, 0.5f}, {2.0f, 0.5f}, {-1.0f, 0.5f}},  // The first end.
      {{-1.0f, 0.5f}, {2.0f, 0.5f}, {2.0f, 0.5f}},   // The second end.
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(::testing::Message() << "edge (" << c.v1.x << ", " << c.v1.y << ") -> (" << c.v2.x << ", " << c.v2.y
                                      << "), point (" << c.point.x << ", " << c.point.y << ")");
    b2EdgeShape edge;
    edge.SetTwoSided(c.v1, c.v2);
    const ShapeDistance result = distanceToShape(edge, kIdentity, 0, c.point);
    expectUnitFinite(result);
    EXPECT_NEAR(result.distance, -b2_polygonRadius, 1e-7);
    const double dx = c.v2.x - c.v1.x, dy = c.v2.y - c.v1.y, len = std::hypot(dx, dy);
    EXPECT_NEAR(result.normal.x, -dy / len, 1e-6);
    EXPECT_NEAR(result.normal.y, dx / len, 1e-6);
  }

  // Moved and rotated: on the segment up to float rounding, so perpendicular (either side).
  b2EdgeShape edge;
  edge.SetTwoSided(b2Vec2(-0.8f, 0.3f), b2Vec2(1.2f, -0.4f));
  const b2Transform xf(b2Vec2(1.0f, 2.0f), b2Rot(2.5f));
  const DVec a = toWorld(xf, edge.m_vertex1), b = toWorld(xf, edge.m_vertex2);
  const DVec along = (1 / length(b - a)) * (b - a);
  for (double t : {0.0, 0.1, 0.5, 0.77, 1.0}) {
    const ShapeDistance result = distanceToShape(edge, xf, 0, toF(a + t * (b - a)));
    expectUnitFinite(result);
    EXPECT_NEAR(result.distance, -b2_polygonRadius, 1e-5) << "t " << t;
    if (t > 0.0 && t < 1.0) {
      EXPECT_NEAR(dot(toD(result.normal), along), 0.0, 1e-3) << "t " << t;
    }
  }
}

TEST(ShapeDistance, ChainLoopChildrenMatchBruteForce) {
  std::mt19937 rng(13);
  // A non-convex loop: children are still measured one edge at a time.
  const std::vector<b2Vec2> loop = {{0.0f, 0.0f}, {2.0f, 0.0f}, {2.0f, 1.5f}, {1.0f, 0.6f}, {0.0f, 1.5f}};
  b2ChainShape chain;
  chain.CreateLoop(loop.data(), static_cast<int32>(loop.size()));
  ASSERT_EQ(chain.GetChildCount(), static_cast<int32>(loop.size()));  // The closing edge included.
  const b2Transform xf(b2Vec2(-3.0f, 0.5f), b2Rot(0.3f));
  for (int32 i = 0; i < chain.GetChildCount(); ++i) {
    SCOPED_TRACE(::testing::Message() << "child " << i);
    const b2Vec2 from = loop[i], to = loop[(i + 1) % loop.size()];
    const Oracle oracle = segmentOracle(from, to, chain.m_radius, xf);
    expectMatchesOracle(chain, xf, i, oracle, probePoints(oracle, 0.8, rng));
  }
}

TEST(ShapeDistance, OpenChainChildrenMatchBruteForce) {
  std::mt19937 rng(17);
  const std::vector<b2Vec2> vertices = {{-2.0f, 0.0f}, {-1.0f, 0.3f}, {0.5f, -0.2f}, {2.0f, 0.4f}};
  b2ChainShape chain;
  chain.CreateChain(vertices.data(), static_cast<int32>(vertices.size()), b2Vec2(-3.0f, 0.0f), b2Vec2(3.0f, 0.0f));
  chain.m_radius = 0.05f;  // Carried over to the child edges.
  ASSERT_EQ(chain.GetChildCount(), static_cast<int32>(vertices.size()) - 1);
  const b2Transform xf(b2Vec2(0.2f, -0.1f), b2Rot(-1.2f));
  for (int32 i = 0; i < chain.GetChildCount(); ++i) {
    SCOPED_TRACE(::testing::Message() << "child " << i);
    const Oracle oracle = segmentOracle(vertices[i], vertices[i + 1], 0.05, xf);
    expectMatchesOracle(chain, xf, i, oracle, probePoints(oracle, 0.8, rng));
  }
}

TEST(ShapeDistance, NonFinitePointKeepsNormalFinite) {
  b2CircleShape circle;
  circle.m_radius = 0.5f;
  const b2PolygonShape polygon = makePolygon(kHexagonScrambled);
  b2EdgeShape edge;
  edge.SetTwoSided(b2Vec2(-1.0f, 0.0f), b2Vec2(1.0f, 0.2f));
  const b2Transform xf(b2Vec2(0.5f, -0.5f), b2Rot(0.9f));
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (const b2Shape* shape : std::vector<const b2Shape*>{&circle, &polygon, &edge}) {
    for (b2Vec2 p : {b2Vec2(nan, 0.0f), b2Vec2(0.0f, nan), b2Vec2(inf, 1.0f), b2Vec2(-inf, inf)}) {
      const ShapeDistance result = distanceToShape(*shape, xf, 0, p);
      EXPECT_TRUE(std::isfinite(result.normal.x) && std::isfinite(result.normal.y))
          << "shape type " << shape->GetType() << ", point (" << p.x << ", " << p.y << ")";
      EXPECT_NEAR(std::hypot(result.normal.x, result.normal.y), 1.0, 1e-6);
    }
  }
}

// A shape type this code does not know.
class UnknownShape : public b2Shape {
 public:
  UnknownShape() {
    m_type = e_typeCount;
    m_radius = 0.0f;
  }
  b2Shape* Clone(b2BlockAllocator*) const override { return nullptr; }
  int32 GetChildCount() const override { return 1; }
  bool TestPoint(const b2Transform&, const b2Vec2&) const override { return false; }
  bool RayCast(b2RayCastOutput*, const b2RayCastInput&, const b2Transform&, int32) const override { return false; }
  void ComputeAABB(b2AABB*, const b2Transform&, int32) const override {}
  void ComputeMass(b2MassData*, float) const override {}
};

template <typename Exception>
void expectThrowMentioning(const std::function<void()>& fn, const std::string& needle) {
  try {
    fn();
    ADD_FAILURE() << "no exception; expected one mentioning '" << needle << "'";
  } catch (const Exception& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(ShapeDistance, RejectsUnknownTypesAndBadInput) {
  const b2Vec2 p(0.5f, 0.5f);
  expectThrowMentioning<std::invalid_argument>([&] { distanceToShape(UnknownShape(), kIdentity, 0, p); },
                                               "unsupported b2Shape type");
  expectThrowMentioning<std::invalid_argument>([&] { distanceToShape(b2PolygonShape(), kIdentity, 0, p); },
                                               "0 vertices");

  b2CircleShape circle;
  circle.m_radius = 1.0f;
  expectThrowMentioning<std::out_of_range>([&] { distanceToShape(circle, kIdentity, 1, p); }, "child index 1");
  const std::vector<b2Vec2> vertices = {{0.0f, 0.0f}, {1.0f, 0.0f}, {1.0f, 1.0f}};
  b2ChainShape chain;
  chain.CreateChain(vertices.data(), 3, b2Vec2(-1.0f, 0.0f), b2Vec2(2.0f, 1.0f));
  expectThrowMentioning<std::out_of_range>([&] { distanceToShape(chain, kIdentity, 2, p); }, "2 children");
  expectThrowMentioning<std::out_of_range>([&] { distanceToShape(chain, kIdentity, -1, p); }, "child index -1");
}

}  // namespace
}  // namespace surge::box2d
