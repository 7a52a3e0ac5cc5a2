// Queries (AABB, shape, ray, computeAabb) against brute force over random clouds, before and
// after steps and API moves, and across a grid so sparse that the query scans instead.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "surge/particle_system.h"

namespace surge {
namespace {

constexpr float kRadius = 0.05f;

ParticleSystem cloud(std::uint32_t count, float extent, std::uint32_t seed, float spread = 1.0f) {
  ParticleSystemDef def;
  def.radius = kRadius;
  def.gravity = {0.0f, 0.0f};
  ParticleSystem s(def);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-extent, extent);
  std::vector<Vec2> positions(count);
  for (std::uint32_t k = 0; k < count; ++k) positions[k] = {u(rng) * spread, u(rng)};
  ParticleBatchDef batch;
  batch.positions = positions;
  s.createParticles(batch);
  return s;
}

std::vector<std::uint32_t> bruteBox(const ParticleSystem& s, const Aabb& box) {
  std::vector<std::uint32_t> found;
  for (std::uint32_t i = 0; i < s.particleCount(); ++i) {
    const float x = s.positionX()[i], y = s.positionY()[i];
    if (box.lower.x < x && x < box.upper.x && box.lower.y < y && y < box.upper.y) found.push_back(i);
  }
  return found;
}

// Hits by the definition: the first point of the segment within a diameter of the centre.
std::vector<std::pair<std::uint32_t, double>> bruteRay(const ParticleSystem& s, Vec2 a, Vec2 b) {
  std::vector<std::pair<std::uint32_t, double>> hits;
  const double reach = 2.0 * kRadius;
  for (std::uint32_t i = 0; i < s.particleCount(); ++i) {
    const double cx = s.positionX()[i], cy = s.positionY()[i];
    const double dx = double{b.x} - a.x, dy = double{b.y} - a.y;
    // Closest approach, then back along the segment to the reach circle.
    const double along = ((cx - a.x) * dx + (cy - a.y) * dy) / (dx * dx + dy * dy);
    const double qx = a.x + along * dx - cx, qy = a.y + along * dy - cy;
    const double miss2 = qx * qx + qy * qy;
    if (miss2 > reach * reach) continue;
    const double t = along - std::sqrt(reach * reach - miss2) / std::hypot(dx, dy);
    if (t >= 0.0 && t <= 1.0) hits.push_back({i, t});
  }
  std::sort(hits.begin(), hits.end(), [](auto& x, auto& y) { return x.second != y.second ? x.second < y.second : x.first < y.first; });
  return hits;
}

void expectQueriesMatchBruteForce(const ParticleSystem& s, std::uint32_t seed, float extent) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-extent, extent), size(0.0f, extent / 3.0f);
  for (int k = 0; k < 40; ++k) {
    const Vec2 c{u(rng), u(rng)};
    const Aabb box{{c.x - size(rng), c.y - size(rng)}, {c.x + size(rng), c.y + size(rng)}};
    ASSERT_EQ(s.queryAabb(box), bruteBox(s, box)) << "box " << k;
    const Shape shape = k % 2 == 0 ? Shape::circle({0.0f, 0.0f}, size(rng) + 0.01f)
                                   : Shape::box(size(rng) + 0.01f, size(rng) + 0.01f);
    const Transform xf{c, u(rng)};
    std::vector<std::uint32_t> inside;
    for (std::uint32_t i = 0; i < s.particleCount(); ++i)
      if (shapeContains(shape, xf, {s.positionX()[i], s.positionY()[i]})) inside.push_back(i);
    ASSERT_EQ(s.queryShape(shape, xf), inside) << "shape " << k;
    const Vec2 a{u(rng), u(rng)}, b{u(rng), u(rng)};
    const auto expected = bruteRay(s, a, b);
    const auto hits = s.rayCast(a, b);
    ASSERT_EQ(hits.size(), expected.size()) << "ray " << k;
    for (std::size_t h = 0; h < hits.size(); ++h) {
      EXPECT_EQ(hits[h].index, expected[h].first);
      EXPECT_NEAR(hits[h].fraction, expected[h].second, 1e-5);
      const float cx = s.positionX()[hits[h].index], cy = s.positionY()[hits[h].index];
      EXPECT_NEAR(std::hypot(hits[h].point.x - cx, hits[h].point.y - cy), 2.0f * kRadius, 1e-4f);
      EXPECT_NEAR(std::hypot(hits[h].normal.x, hits[h].normal.y), 1.0f, 1e-5f);
    }
    const auto closest = s.rayCastClosest(a, b);
    ASSERT_EQ(closest.has_value(), !expected.empty());
    if (closest) {
      EXPECT_EQ(closest->index, expected.front().first);
    }
  }
}

TEST(Queries, MatchBruteForceOnARandomCloud) {
  ParticleSystem s = cloud(5000, 3.0f, 1);
  expectQueriesMatchBruteForce(s, 2, 3.0f);
  const Aabb box = s.computeAabb();
  float lo = 1e9f, hi = -1e9f;
  for (std::uint32_t i = 0; i < s.particleCount(); ++i) lo = std::min(lo, s.positionX()[i]), hi = std::max(hi, s.positionX()[i]);
  EXPECT_EQ(box.lower.x, lo - 2.0f * kRadius);
  EXPECT_EQ(box.upper.x, hi + 2.0f * kRadius);
}

TEST(Queries, FollowStepsAndMovesBetweenThem) {
  ParticleSystem s = cloud(3000, 2.0f, 3);
  s.step(1.0f / 60.0f, 3);  // The cloud spreads: positions change after the index's build.
  expectQueriesMatchBruteForce(s, 4, 2.0f);
  s.step(1.0f / 60.0f, 3);
  expectQueriesMatchBruteForce(s, 5, 2.0f);
  const ParticleHandle moved = s.handleAt(0);
  s.setPosition(moved, {10.0f, 10.0f});
  const std::vector<std::uint32_t> found = s.queryAabb({{9.9f, 9.9f}, {10.1f, 10.1f}});
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(s.handleAt(found[0]).slot, moved.slot);
  ParticleDef extra;
  extra.position = {-10.0f, -10.0f};
  s.createParticle(extra);
  EXPECT_EQ(s.queryAabb({{-10.1f, -10.1f}, {-9.9f, -9.9f}}).size(), 1u);
}

TEST(Queries, ASparseCloudIsScannedWithTheSameResults) {
  // 500 particles over 2000 rows of cells: a query spanning more rows than there are
  // particles scans them all; spread over 2e5 m in x, the grid also needs 64-bit keys.
  ParticleSystem s = cloud(500, 100.0f, 6, 1000.0f);
  ParticleSystem tall = cloud(500, 100.0f, 6);
  expectQueriesMatchBruteForce(s, 7, 100.0f);
  expectQueriesMatchBruteForce(tall, 8, 100.0f);
}

TEST(Queries, EdgeCases) {
  ParticleSystemDef def;
  def.radius = kRadius;
  ParticleSystem empty(def);
  EXPECT_TRUE(empty.queryAabb({{-1.0f, -1.0f}, {1.0f, 1.0f}}).empty());
  EXPECT_TRUE(empty.rayCast({0.0f, 0.0f}, {1.0f, 0.0f}).empty());
  EXPECT_GT(empty.computeAabb().lower.x, empty.computeAabb().upper.x);
  ParticleSystem s = cloud(100, 1.0f, 9);
  EXPECT_TRUE(s.rayCast({0.0f, 0.0f}, {0.0f, 0.0f}).empty()) << "a zero-length ray hits nothing";
  EXPECT_THROW(s.queryAabb({{std::nanf(""), 0.0f}, {1.0f, 1.0f}}), Error);
  EXPECT_THROW(s.rayCast({0.0f, 0.0f}, {INFINITY, 0.0f}), Error);
  // Stopping early.
  int visited = 0;
  s.queryAabb({{-2.0f, -2.0f}, {2.0f, 2.0f}}, [&](std::uint32_t) { return ++visited < 3; });
  EXPECT_EQ(visited, 3);
}

}  // namespace
}  // namespace surge

namespace surge {
namespace {

// Against the definition over contacts(): m / 2 x sum of vn^2 for closing pairs.
TEST(Queries, CollisionEnergyIsLiquidFunsSumOverClosingContacts) {
  ParticleSystemDef def;
  def.radius = kRadius;
  ParticleSystem s(def);
  const Shape drop = Shape::box(0.3f, 0.3f);
  ParticleGroupDef g;
  g.shape = &drop, g.position = {0.0f, 1.0f}, g.linearVelocity = {0.0f, -3.0f};
  s.createGroup(g);
  const Shape floor = Shape::box(1.0f, 0.05f);
  ParticleGroupDef wall;
  wall.shape = &floor, wall.flags = kWallParticle;
  s.createGroup(wall);
  double peak = 0.0;
  for (int step = 0; step < 40; ++step) {
    s.step(1.0f / 60.0f, 3);
    const ParticleSystem::ContactList c = s.contacts();
    double sum = 0.0;
    for (std::size_t k = 0; k < c.a.size(); ++k) {
      const double vn = (double{s.velocityX()[c.b[k]]} - s.velocityX()[c.a[k]]) * c.normalX[k] +
                        (double{s.velocityY()[c.b[k]]} - s.velocityY()[c.a[k]]) * c.normalY[k];
      if (vn < 0.0) sum += vn * vn;
    }
    const double stride = 0.75 * 2.0 * kRadius;
    const double expected = 0.5 * def.density * stride * stride * sum;
    EXPECT_NEAR(s.collisionEnergy(), expected, 1e-12 + 1e-9 * expected) << "step " << step;
    peak = std::max(peak, expected);
  }
  EXPECT_GT(peak, 0.0) << "the drop hits the floor";
}

}  // namespace
}  // namespace surge

namespace surge {
namespace {

// Removing particles moves the survivors, so the last substep's contacts (which name indices)
// are dropped until the next step: no query reads a removed particle's slot.
TEST(Queries, ContactsAndCollisionEnergyForgetContactsOfRemovedParticles) {
  ParticleSystemDef def;
  def.radius = 0.05f;
  ParticleSystem s(def);
  const Shape box = Shape::box(0.5f, 0.5f);
  ParticleGroupDef g;
  g.shape = &box, g.linearVelocity = {0.0f, -1.0f};
  s.createGroup(g);
  s.step(1.0f / 60.0f, 3);
  ASSERT_FALSE(s.contacts().a.empty());
  ASSERT_GT(s.collisionEnergy(), 0.0);
  s.destroyParticlesInShape(Shape::box(0.4f, 0.5f), Transform{});
  EXPECT_TRUE(s.contacts().a.empty());
  EXPECT_EQ(s.collisionEnergy(), 0.0);
  s.step(1.0f / 60.0f, 3);
  const auto after = s.contacts();
  ASSERT_FALSE(after.a.empty());
  for (std::size_t k = 0; k < after.a.size(); ++k) EXPECT_LT(after.b[k], s.particleCount());
}

}  // namespace
}  // namespace surge
