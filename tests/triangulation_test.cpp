// Delaunay triangulation by Qhull: lattices (co-circular cells), random clouds against the
// empty-circle property, degenerate input (quiet, no triangles), duplicates, determinism.
#include "triangulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace surge::detail {
namespace {

using Triangles = std::vector<std::array<std::uint32_t, 3>>;
using Edge = std::pair<std::uint32_t, std::uint32_t>;

struct Points {
  std::vector<float> x, y;
  void add(float px, float py) { x.push_back(px), y.push_back(py); }
  std::size_t size() const { return x.size(); }
};

Points lattice(int nx, int ny, float pitch, float ox, float oy) {
  Points p;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) p.add(ox + static_cast<float>(i) * pitch, oy + static_cast<float>(j) * pitch);
  }
  return p;
}

double area2(const Points& p, const std::array<std::uint32_t, 3>& t) {
  const double ax = p.x[t[0]], ay = p.y[t[0]];
  return (p.x[t[1]] - ax) * (p.y[t[2]] - ay) - (p.y[t[1]] - ay) * (p.x[t[2]] - ax);
}

std::array<std::uint32_t, 3> sortedTriple(std::array<std::uint32_t, 3> t) {
  std::sort(t.begin(), t.end());
  return t;
}

// Shared checks: indices in range, distinct, CCW with positive area, smallest index first,
// list sorted by sorted triple, each edge in at most two triangles (once per direction).
// Returns the undirected edge use counts.
std::map<Edge, int> checkTriangulation(const Points& p, const Triangles& triangles) {
  std::map<Edge, int> uses;
  std::set<Edge> directed;
  for (std::size_t k = 0; k < triangles.size(); ++k) {
    const auto& t = triangles[k];
    for (std::uint32_t v : t) EXPECT_LT(v, p.size());
    EXPECT_TRUE(t[0] < t[1] && t[0] < t[2]) << "smallest index first, triangle " << k;
    EXPECT_GT(area2(p, t), 0.0) << "counter-clockwise, triangle " << k;
    if (k > 0) {
      EXPECT_LT(sortedTriple(triangles[k - 1]), sortedTriple(t)) << "canonical order at " << k;
    }
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = t[e], b = t[(e + 1) % 3];
      EXPECT_TRUE(directed.insert({a, b}).second) << "directed edge twice: overlapping triangles";
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  }
  return uses;
}

TEST(Triangulation, SquareLatticeGives162CcwTrianglesCoveringTheSquare) {
  const float pitch = 0.075f;
  const Points p = lattice(10, 10, pitch, 1.3f, -2.1f);
  DelaunayStatus status = DelaunayStatus::kQhullError;
  const Triangles triangles = delaunayTriangles(p.x, p.y, &status);
  EXPECT_EQ(status, DelaunayStatus::kOk);
  ASSERT_EQ(triangles.size(), 2u * 9u * 9u);
  const auto uses = checkTriangulation(p, triangles);

  // Each triangle is half a cell: two lattice-axis sides and one cell diagonal.
  double total = 0.0;
  const double cell = static_cast<double>(pitch) * pitch;
  for (const auto& t : triangles) {
    const double a = area2(p, t) / 2.0;
    EXPECT_NEAR(a, cell / 2.0, cell * 1e-4);
    total += a;
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t u = t[e], v = t[(e + 1) % 3];
      const int di = std::abs(static_cast<int>(u % 10) - static_cast<int>(v % 10));
      const int dj = std::abs(static_cast<int>(u / 10) - static_cast<int>(v / 10));
      EXPECT_TRUE(di <= 1 && dj <= 1) << "edge " << u << "-" << v << " is not within one cell";
    }
  }
  EXPECT_NEAR(total, 81.0 * cell, 81.0 * cell * 1e-4);

  // A triangulation of the square: boundary edges (used once) are exactly the 36 lattice
  // edges on the square's border; every other edge is shared by two triangles.
  int boundary = 0;
  std::set<std::uint32_t> used;
  for (const auto& [edge, count] : uses) {
    used.insert(edge.first), used.insert(edge.second);
    const auto onBorder = [](std::uint32_t a, std::uint32_t b) {
      const std::uint32_t ia = a % 10, ja = a / 10, ib = b % 10, jb = b / 10;
      return (ja == jb && (ja == 0 || ja == 9)) || (ia == ib && (ia == 0 || ia == 9));
    };
    if (count == 1) {
      ++boundary;
      EXPECT_TRUE(onBorder(edge.first, edge.second)) << edge.first << "-" << edge.second;
    } else {
      EXPECT_EQ(count, 2);
    }
  }
  EXPECT_EQ(boundary, 36);
  EXPECT_EQ(used.size(), 100u);
}

TEST(Triangulation, RandomCloudIsDelaunayAndCoversItsHull) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coord(-3.0f, 5.0f);
  Points p;
  for (int i = 0; i < 400; ++i) p.add(coord(rng), coord(rng));
  const Triangles triangles = delaunayTriangles(p.x, p.y);
  const auto uses = checkTriangulation(p, triangles);

  // Empty circumcircles (with a tolerance for points on the circle).
  for (const auto& t : triangles) {
    const double ax = p.x[t[0]], ay = p.y[t[0]];
    const double bx = p.x[t[1]] - ax, by = p.y[t[1]] - ay, cx = p.x[t[2]] - ax, cy = p.y[t[2]] - ay;
    for (std::uint32_t q = 0; q < p.size(); ++q) {
      if (q == t[0] || q == t[1] || q == t[2]) continue;
      const double qx = p.x[q] - ax, qy = p.y[q] - ay;
      const double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy, q2 = qx * qx + qy * qy;
      // det [b b^2; c c^2; q q^2] relative to a: negative iff q is inside (a, b, c CCW).
      const double inCircle = bx * (cy * q2 - c2 * qy) - by * (cx * q2 - c2 * qx) + b2 * (cx * qy - cy * qx);
      EXPECT_GE(inCircle, -1e-9) << "point " << q << " inside the circumcircle";
    }
  }
  // Every point is a vertex, and Euler's formula for a triangulated convex hull holds:
  // T = 2n - 2 - h with h hull edges (random points: no three on the hull collinear).
  std::set<std::uint32_t> used;
  std::size_t hull = 0;
  for (const auto& [edge, count] : uses) {
    used.insert(edge.first), used.insert(edge.second);
    EXPECT_LE(count, 2);
    hull += count == 1;
  }
  EXPECT_EQ(used.size(), p.size());
  EXPECT_EQ(triangles.size(), 2 * p.size() - 2 - hull);
}

TEST(Triangulation, SameInputGivesSameOutput) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> coord(0.0f, 10.0f);
  Points p = lattice(20, 20, 0.1f, 0.0f, 0.0f);  // Co-circular cells: Qt's choices must repeat too.
  for (int i = 0; i < 2000; ++i) p.add(coord(rng) + 3.0f, coord(rng));
  const Triangles first = delaunayTriangles(p.x, p.y);
  ASSERT_GT(first.size(), 2000u);
  for (int run = 0; run < 3; ++run) EXPECT_EQ(delaunayTriangles(p.x, p.y), first);
}

TEST(Triangulation, DegenerateInputGivesNoTrianglesQuietly) {
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  auto expectNone = [](const Points& p, DelaunayStatus expected, const char* what) {
    DelaunayStatus status = DelaunayStatus::kOk;
    EXPECT_TRUE(delaunayTriangles(p.x, p.y, &status).empty()) << what;
    EXPECT_EQ(status, expected) << what;
  };
  Points p;
  expectNone(p, DelaunayStatus::kDegenerate, "no points");
  p.add(1.0f, 2.0f);
  expectNone(p, DelaunayStatus::kDegenerate, "one point");
  p.add(2.0f, 2.5f);
  expectNone(p, DelaunayStatus::kDegenerate, "two points");
  p.add(3.0f, 3.0f);
  expectNone(p, DelaunayStatus::kDegenerate, "three collinear points");
  Points line;
  for (int i = 0; i < 50; ++i) line.add(0.1f * static_cast<float>(i), 0.2f * static_cast<float>(i));
  expectNone(line, DelaunayStatus::kDegenerate, "fifty collinear points");
  Points same;
  for (int i = 0; i < 10; ++i) same.add(0.5f, -0.25f);
  expectNone(same, DelaunayStatus::kDegenerate, "ten copies of one point");
  Points vertical;
  for (int i = 0; i < 10; ++i) vertical.add(4.0f, static_cast<float>(i));
  vertical.add(4.0f, 3.0f);  // And a duplicate on the line.
  expectNone(vertical, DelaunayStatus::kDegenerate, "vertical line");
  Points twoValid;
  twoValid.add(0.0f, 0.0f), twoValid.add(1.0f, 0.0f);
  twoValid.add(std::numeric_limits<float>::quiet_NaN(), 0.0f);
  twoValid.add(0.0f, std::numeric_limits<float>::infinity());
  expectNone(twoValid, DelaunayStatus::kDegenerate, "two finite points and two non-finite");

  // Off the line by far less than Qhull's precision: not collinear to the exact pre-check, so
  // Qhull itself sees a flat simplex and reports it (through its error return, silently).
  Points flat;
  for (int i = 0; i < 20; ++i) flat.add(static_cast<float>(i), i % 3 == 1 ? 1e-20f : 0.0f);
  expectNone(flat, DelaunayStatus::kDegenerate, "flat to Qhull's precision");

  // Nearly collinear (off the line by float rounding only): Qhull decides; whatever it
  // returns must be a valid triangulation, and it must stay quiet.
  Points nearly;
  for (int i = 0; i < 200; ++i) {
    const float t = 0.0137f * static_cast<float>(i);
    nearly.add(1.0f + t, 2.0f + 0.3f * t);
  }
  DelaunayStatus status = DelaunayStatus::kOk;
  const Triangles slivers = delaunayTriangles(nearly.x, nearly.y, &status);
  checkTriangulation(nearly, slivers);

  const std::string out = testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
}

TEST(Triangulation, DuplicatePointsDoNotCrash) {
  testing::internal::CaptureStderr();
  const Points base = lattice(5, 5, 1.0f, 0.0f, 0.0f);
  Points p;
  for (std::size_t i = 0; i < base.size(); ++i) {
    p.add(base.x[i], base.y[i]);
    p.add(base.x[i], base.y[i]);
  }
  p.add(2.0f, 2.0f);  // A third copy of an interior point.
  DelaunayStatus status = DelaunayStatus::kQhullError;
  const Triangles triangles = delaunayTriangles(p.x, p.y, &status);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(status, DelaunayStatus::kOk);
  checkTriangulation(p, triangles);
  // One vertex per location: the 5x5 lattice's 32 triangles, between distinct locations.
  EXPECT_EQ(triangles.size(), 2u * 4u * 4u);
  std::set<std::pair<float, float>> locations;
  for (const auto& t : triangles) {
    for (std::uint32_t v : t) locations.insert({p.x[v], p.y[v]});
  }
  EXPECT_EQ(locations.size(), 25u);
}

TEST(Triangulation, NonFinitePointsAreLeftOut) {
  const Points base = lattice(10, 10, 0.5f, -1.0f, -1.0f);
  // Insert non-finite points at the front and in the middle; indices of the rest shift.
  Points p;
  p.add(std::numeric_limits<float>::quiet_NaN(), 1.0f);
  std::vector<std::uint32_t> indexOfBase;
  for (std::size_t i = 0; i < base.size(); ++i) {
    if (i == 37) p.add(std::numeric_limits<float>::infinity(), 0.0f);
    indexOfBase.push_back(static_cast<std::uint32_t>(p.size()));
    p.add(base.x[i], base.y[i]);
  }
  const Triangles triangles = delaunayTriangles(p.x, p.y);
  ASSERT_EQ(triangles.size(), 162u);
  checkTriangulation(p, triangles);
  for (const auto& t : triangles) {
    for (std::uint32_t v : t) EXPECT_TRUE(std::isfinite(p.x[v]) && std::isfinite(p.y[v])) << v;
  }
  // Same triangles as without the non-finite points, through the index shift.
  Triangles expected = delaunayTriangles(base.x, base.y);
  for (auto& t : expected) {
    for (std::uint32_t& v : t) v = indexOfBase[v];
  }
  EXPECT_EQ(triangles, expected);
}

}  // namespace
}  // namespace surge::detail
