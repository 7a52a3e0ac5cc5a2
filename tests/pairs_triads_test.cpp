// Spring pairs and elastic triads: creation on lattices and random clouds (against brute
// force), flag gating, long-triangle filtering, remapping after reorder and compaction,
// and the two solves (direction, magnitude, momentum, rotation invariance, degenerate cases).
#include "pairs_triads.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <tuple>
#include <vector>

#include "surge/particle_flags.h"
#include "triangulation.h"

namespace surge::detail {
namespace {

struct Particles {
  std::vector<float> x, y, vx, vy;
  std::vector<std::uint32_t> flags;
  void add(float px, float py, std::uint32_t f, float pvx = 0.0f, float pvy = 0.0f) {
    x.push_back(px), y.push_back(py), vx.push_back(pvx), vy.push_back(pvy), flags.push_back(f);
  }
  std::uint32_t size() const { return static_cast<std::uint32_t>(x.size()); }
};

constexpr float kDiameter = 0.1f;
constexpr float kPitch = 0.75f * kDiameter;

void addLattice(Particles& p, int nx, int ny, std::uint32_t flags, float ox = 0.0f, float oy = 0.0f) {
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) p.add(ox + static_cast<float>(i) * kPitch, oy + static_cast<float>(j) * kPitch, flags);
  }
}

ParticlePairs pairsOf(const Particles& p, GroupRange range, float diameter = kDiameter) {
  ParticlePairs pairs;
  appendPairs(p.x.data(), p.y.data(), p.flags.data(), range, diameter, kSpringParticle, pairs);
  return pairs;
}

ParticleTriads triadsOf(const Particles& p, GroupRange range, float maxDistance = 2.0f * kDiameter) {
  ParticleTriads triads;
  appendElasticTriads(p.x.data(), p.y.data(), p.flags.data(), range, maxDistance, triads);
  return triads;
}

using PairTuple = std::tuple<std::uint32_t, std::uint32_t, std::uint32_t, float, float>;
std::vector<PairTuple> tuples(const ParticlePairs& pairs) {
  std::vector<PairTuple> list;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    list.emplace_back(pairs.a[k], pairs.b[k], pairs.flags[k], pairs.strength[k], pairs.restLength[k]);
  }
  return list;
}

using TriadTuple = std::tuple<std::uint32_t, std::uint32_t, std::uint32_t, std::uint32_t, float, float, float, float,
                              float, float, float>;
std::vector<TriadTuple> tuples(const ParticleTriads& t) {
  std::vector<TriadTuple> list;
  for (std::size_t k = 0; k < t.size(); ++k) {
    list.emplace_back(t.a[k], t.b[k], t.c[k], t.flags[k], t.strength[k], t.restAX[k], t.restAY[k], t.restBX[k],
                      t.restBY[k], t.restCX[k], t.restCY[k]);
  }
  return list;
}

// ---- Pairs ------------------------------------------------------------------------------

TEST(PairsTriads, SpringPairsOnLatticeAreTheAxisNeighbours) {
  const int nx = 7, ny = 5;
  Particles p;
  // Three particles before the group, right next to it: not in the range, never paired.
  p.add(-0.5f * kPitch, 0.0f, kSpringParticle);
  p.add(0.0f, -0.5f * kPitch, kSpringParticle);
  p.add(0.0f, 0.0f, kSpringParticle);
  const std::uint32_t first = p.size();
  addLattice(p, nx, ny, kSpringParticle | kViscousParticle);
  p.add(0.5f * kPitch, 0.5f * kPitch, kSpringParticle);  // And one after.
  const ParticlePairs pairs = pairsOf(p, {first, static_cast<std::uint32_t>(nx * ny), 0.8f});

  ASSERT_EQ(pairs.size(), static_cast<std::size_t>((nx - 1) * ny + nx * (ny - 1)));
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const std::uint32_t a = pairs.a[k], b = pairs.b[k];
    ASSERT_TRUE(a >= first && b < first + nx * ny) << a << " " << b;
    EXPECT_LT(a, b);
    if (k > 0) {
      EXPECT_LT(std::make_pair(pairs.a[k - 1], pairs.b[k - 1]), std::make_pair(a, b)) << "(a, b) order";
    }
    const std::uint32_t la = a - first, lb = b - first;
    const bool horizontal = lb == la + 1 && la / nx == lb / nx;
    const bool vertical = lb == la + nx;
    EXPECT_TRUE(horizontal || vertical) << la << "-" << lb;
    EXPECT_NEAR(pairs.restLength[k], kPitch, 1e-6f);
    EXPECT_EQ(pairs.flags[k], kSpringParticle | kViscousParticle);
    EXPECT_EQ(pairs.strength[k], 0.8f);
  }
}

TEST(PairsTriads, SpringPairsNeedTheSpringFlagOnEitherParticle) {
  const int n = 5;
  Particles p;
  addLattice(p, n, n, kViscousParticle);
  EXPECT_EQ(pairsOf(p, {0, n * n, 1.0f}).size(), 0u);

  const std::uint32_t centre = 2 * n + 2;
  p.flags[centre] |= kSpringParticle;
  const ParticlePairs pairs = pairsOf(p, {0, n * n, 1.0f});
  ASSERT_EQ(pairs.size(), 4u);  // The centre's four axis neighbours.
  const std::uint32_t expectedOther[4] = {centre - n, centre - 1, centre + 1, centre + n};
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_TRUE(pairs.a[k] == centre || pairs.b[k] == centre);
    EXPECT_EQ(pairs.a[k] == centre ? pairs.b[k] : pairs.a[k], expectedOther[k]);
    EXPECT_EQ(pairs.flags[k], kSpringParticle | kViscousParticle);
  }
}

TEST(PairsTriads, SpringPairsAreStrictlyCloserThanADiameter) {
  Particles p;
  p.add(0.0f, 0.0f, kSpringParticle);
  p.add(1.0f, 0.0f, kSpringParticle);  // Exactly one diameter: no pair.
  p.add(0.0f, -0.99f, kSpringParticle);  // Just inside.
  const ParticlePairs pairs = pairsOf(p, {0, 3, 1.0f}, 1.0f);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs.a[0], 0u);
  EXPECT_EQ(pairs.b[0], 2u);
  EXPECT_FLOAT_EQ(pairs.restLength[0], 0.99f);
}

TEST(PairsTriads, SpringPairsMatchBruteForceOnARandomCloud) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> coord(-1.5f, 0.7f);
  std::uniform_int_distribution<int> coin(0, 3);
  Particles p;
  for (int i = 0; i < 3000; ++i) p.add(coord(rng), coord(rng), coin(rng) == 0 ? kSpringParticle : kWaterParticle);
  const GroupRange range{200, 2500, 0.5f};
  const float diameter = 0.05f;
  ParticlePairs pairs;
  pairs.a.push_back(7), pairs.b.push_back(9), pairs.flags.push_back(0), pairs.strength.push_back(1.0f),
      pairs.restLength.push_back(1.0f);  // Appending keeps what was there.
  appendPairs(p.x.data(), p.y.data(), p.flags.data(), range, diameter, kSpringParticle, pairs);

  std::vector<PairTuple> expected{{7, 9, 0, 1.0f, 1.0f}};
  for (std::uint32_t a = range.first; a < range.first + range.count; ++a) {
    for (std::uint32_t b = a + 1; b < range.first + range.count; ++b) {
      const float dx = p.x[b] - p.x[a], dy = p.y[b] - p.y[a];
      const float d2 = dx * dx + dy * dy;
      if (d2 < diameter * diameter && ((p.flags[a] | p.flags[b]) & kSpringParticle)) {
        expected.emplace_back(a, b, p.flags[a] | p.flags[b], 0.5f, std::sqrt(d2));
      }
    }
  }
  ASSERT_GT(expected.size(), 1000u);
  EXPECT_EQ(tuples(pairs), expected);
}

TEST(PairsTriads, TheBoundOnPairsPerParticleRefusesADensePackingAndKeepsEveryOrdinaryOne) {
  // Strides 0.35 D and 0.3 D: a square lattice pairs each inner particle with 24 and 36.
  for (const float strideInDiameters : {0.35f, 0.3f}) {
    Particles p;
    for (int j = 0; j < 20; ++j) {
      for (int i = 0; i < 20; ++i) p.add(i * strideInDiameters * kDiameter, j * strideInDiameters * kDiameter, kSpringParticle);
    }
    const GroupRange range{0, p.size(), 1.0f};
    ParticlePairs bounded;
    bounded.a.push_back(7), bounded.b.push_back(9), bounded.flags.push_back(0), bounded.strength.push_back(1.0f),
        bounded.restLength.push_back(1.0f);
    const bool within = appendPairs(p.x.data(), p.y.data(), p.flags.data(), range, kDiameter, kSpringParticle, bounded,
                                    kMaxPairsPerParticle);
    if (strideInDiameters > 0.32f) {
      EXPECT_TRUE(within);
      std::vector<PairTuple> expected{{7, 9, 0, 1.0f, 1.0f}};
      for (const PairTuple& t : tuples(pairsOf(p, range))) expected.push_back(t);
      ASSERT_GT(expected.size(), 4000u);
      EXPECT_EQ(tuples(bounded), expected) << "within the bound, the bound changes nothing";
    } else {
      EXPECT_FALSE(within);
      EXPECT_EQ(bounded.size(), 1u) << "a refusal appends nothing";
    }
  }
}

TEST(PairsTriads, APileIsRefusedWithoutListingItsPairs) {
  // 200,000 particles within a diameter: all 2e10 pairs would take minutes and 400 GB; the
  // search stops at the first particle over the bound.
  Particles p;
  for (int i = 0; i < 200000; ++i) p.add(1e-7f * static_cast<float>(i % 1000), 1e-7f * static_cast<float>(i / 1000), kBarrierParticle);
  ParticlePairs pairs;
  EXPECT_FALSE(appendPairs(p.x.data(), p.y.data(), p.flags.data(), {0, p.size(), 1.0f}, kDiameter, kPairFlags, pairs,
                           kMaxPairsPerParticle));
  EXPECT_EQ(pairs.size(), 0u);
}

TEST(PairsTriads, SpringPairsOfALargeGroup) {
  // 102,400 particles: a quadratic search would take minutes; the grid takes milliseconds.
  const int n = 320;
  Particles p;
  addLattice(p, n, n, kSpringParticle, -12.0f, 40.0f);
  const ParticlePairs pairs = pairsOf(p, {0, static_cast<std::uint32_t>(n * n), 1.0f});
  EXPECT_EQ(pairs.size(), static_cast<std::size_t>(2 * (n - 1) * n));
  const ParticleTriads triads = triadsOf(p, {0, static_cast<std::uint32_t>(n * n), 1.0f});
  Particles q;
  addLattice(q, n, n, kElasticParticle, -12.0f, 40.0f);
  EXPECT_EQ(triadsOf(q, {0, static_cast<std::uint32_t>(n * n), 1.0f}).size(),
            static_cast<std::size_t>(2 * (n - 1) * (n - 1)));
  EXPECT_EQ(triads.size(), 0u);  // Spring particles only: no triads.
}

// ---- Triads -----------------------------------------------------------------------------

TEST(PairsTriads, ElasticTriadsOnLatticeHalveEveryCell) {
  const int nx = 8, ny = 6;
  Particles p;
  p.add(0.0f, 0.0f, kElasticParticle);  // Outside the range.
  const std::uint32_t first = p.size();
  addLattice(p, nx, ny, kElasticParticle | kTensileParticle, 2.0f, -1.0f);
  const ParticleTriads triads = triadsOf(p, {first, static_cast<std::uint32_t>(nx * ny), 0.6f});
  ASSERT_EQ(triads.size(), static_cast<std::size_t>(2 * (nx - 1) * (ny - 1)));
  for (std::size_t k = 0; k < triads.size(); ++k) {
    const std::uint32_t v[3] = {triads.a[k], triads.b[k], triads.c[k]};
    for (std::uint32_t i : v) ASSERT_TRUE(i >= first && i < first + nx * ny);
    EXPECT_EQ(triads.flags[k], kElasticParticle | kTensileParticle);
    EXPECT_EQ(triads.strength[k], 0.6f);
    const float ox[3] = {triads.restAX[k], triads.restBX[k], triads.restCX[k]};
    const float oy[3] = {triads.restAY[k], triads.restBY[k], triads.restCY[k]};
    const float cx = (p.x[v[0]] + p.x[v[1]] + p.x[v[2]]) / 3.0f, cy = (p.y[v[0]] + p.y[v[1]] + p.y[v[2]]) / 3.0f;
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(ox[j], p.x[v[j]] - cx, 2e-6f);
      EXPECT_NEAR(oy[j], p.y[v[j]] - cy, 2e-6f);
    }
    EXPECT_NEAR(ox[0] + ox[1] + ox[2], 0.0f, 1e-6f);
    EXPECT_NEAR(oy[0] + oy[1] + oy[2], 0.0f, 1e-6f);
    const float area2 = (ox[1] - ox[0]) * (oy[2] - oy[0]) - (oy[1] - oy[0]) * (ox[2] - ox[0]);
    EXPECT_NEAR(area2, kPitch * kPitch, 1e-6f) << "counter-clockwise half cell";
  }
  // Deterministic: the same group again gives the same triads.
  EXPECT_EQ(tuples(triadsOf(p, {first, static_cast<std::uint32_t>(nx * ny), 0.6f})), tuples(triads));
}

TEST(PairsTriads, ElasticTriadsNeedTheElasticFlagOnSomeVertex) {
  const int n = 6;
  Particles p;
  addLattice(p, n, n, kSpringParticle);
  EXPECT_EQ(triadsOf(p, {0, n * n, 1.0f}).size(), 0u);
  const std::uint32_t special = 2 * n + 3;
  p.flags[special] |= kElasticParticle;
  const ParticleTriads triads = triadsOf(p, {0, n * n, 1.0f});
  std::size_t touching = 0;
  for (const auto& t : delaunayTriangles(p.x, p.y)) touching += t[0] == special || t[1] == special || t[2] == special;
  ASSERT_GE(touching, 4u);
  ASSERT_EQ(triads.size(), touching);
  for (std::size_t k = 0; k < triads.size(); ++k) {
    EXPECT_TRUE(triads.a[k] == special || triads.b[k] == special || triads.c[k] == special);
    EXPECT_EQ(triads.flags[k], kSpringParticle | kElasticParticle);
  }
}

TEST(PairsTriads, ElasticTriadsDropLongTriangles) {
  Particles p;
  addLattice(p, 3, 3, kElasticParticle);
  addLattice(p, 3, 3, kElasticParticle, 10.0f * kDiameter, 4.0f * kDiameter);
  // The Delaunay triangulation bridges the clusters; only the 2 * 2 * 4 in-cluster triangles stay.
  ASSERT_GT(delaunayTriangles(p.x, p.y).size(), 16u);
  const ParticleTriads triads = triadsOf(p, {0, p.size(), 1.0f});
  ASSERT_EQ(triads.size(), 16u);
  for (std::size_t k = 0; k < triads.size(); ++k) {
    const bool firstCluster = triads.a[k] < 9;
    EXPECT_EQ(triads.b[k] < 9, firstCluster);
    EXPECT_EQ(triads.c[k] < 9, firstCluster);
  }
  // A longer limit keeps the bridges as well.
  EXPECT_GT(triadsOf(p, {0, p.size(), 1.0f}, 20.0f * kDiameter).size(), 16u);
}

TEST(PairsTriads, ElasticTriadsOfARotatedLatticeHaveNoSlivers) {
  for (const float angle : {0.3f, 2.0f}) {
    const int nx = 10, ny = 8;
    const float cs = std::cos(angle), sn = std::sin(angle);
    Particles p;
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const float u = static_cast<float>(i) * kPitch, v = static_cast<float>(j) * kPitch;
        p.add(31.0f + cs * u - sn * v, -47.0f + sn * u + cs * v, kElasticParticle);
      }
    }
    // Rounding bends the border rows: Qhull's triangulation has slivers along them.
    ASSERT_GT(delaunayTriangles(p.x, p.y).size(), static_cast<std::size_t>(2 * (nx - 1) * (ny - 1))) << angle;
    const ParticleTriads triads = triadsOf(p, {0, p.size(), 1.0f});
    EXPECT_EQ(triads.size(), static_cast<std::size_t>(2 * (nx - 1) * (ny - 1))) << angle;
  }
}

TEST(PairsTriads, ElasticTriadsKeepThinButNotFlatTriangles) {
  Particles p;
  p.add(0.0f, 0.0f, kElasticParticle);
  p.add(0.1f, 0.0f, kElasticParticle);
  p.add(0.05f, 0.1f * 2.0f * static_cast<float>(kMinTriadHeightRatio), kElasticParticle);  // Height 2x the limit.
  EXPECT_EQ(triadsOf(p, {0, 3, 1.0f}).size(), 1u);
  p.y[2] = 0.1f * 0.5f * static_cast<float>(kMinTriadHeightRatio);  // Half the limit.
  EXPECT_EQ(triadsOf(p, {0, 3, 1.0f}).size(), 0u);
}

TEST(PairsTriads, TooFewOrCollinearParticlesMakeNoTriads) {
  Particles p;
  for (int i = 0; i < 12; ++i) p.add(kPitch * static_cast<float>(i), 0.0f, kElasticParticle);
  EXPECT_EQ(triadsOf(p, {0, 2, 1.0f}).size(), 0u);
  EXPECT_EQ(triadsOf(p, {0, p.size(), 1.0f}).size(), 0u);
  p.add(0.5f * kPitch, kPitch, kElasticParticle);
  EXPECT_EQ(triadsOf(p, {0, p.size(), 1.0f}).size(), 2u);  // Of its fan, only the two short triangles.
}

// ---- Remapping --------------------------------------------------------------------------

TEST(PairsTriads, RemapUnderAPermutationKeepsThePositions) {
  const int nx = 9, ny = 7;
  Particles p;
  addLattice(p, nx, ny, kSpringParticle | kElasticParticle);
  const std::uint32_t n = p.size();
  const ParticlePairs pairs0 = pairsOf(p, {0, n, 1.0f});
  const ParticleTriads triads0 = triadsOf(p, {0, n, 1.0f});
  ASSERT_GT(pairs0.size(), 0u);
  ASSERT_GT(triads0.size(), 0u);

  std::vector<std::uint32_t> newIndexOfOld(n);
  std::iota(newIndexOfOld.begin(), newIndexOfOld.end(), 0u);
  std::mt19937 rng(5);
  std::shuffle(newIndexOfOld.begin(), newIndexOfOld.end(), rng);
  std::vector<float> x(n), y(n);
  for (std::uint32_t i = 0; i < n; ++i) x[newIndexOfOld[i]] = p.x[i], y[newIndexOfOld[i]] = p.y[i];

  ParticlePairs pairs = pairs0;
  ParticleTriads triads = triads0;
  remapPairs(pairs, newIndexOfOld);
  remapTriads(triads, newIndexOfOld);
  ASSERT_EQ(pairs.size(), pairs0.size());
  ASSERT_EQ(triads.size(), triads0.size());
  std::size_t moved = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    EXPECT_EQ(x[pairs.a[k]], p.x[pairs0.a[k]]);
    EXPECT_EQ(y[pairs.a[k]], p.y[pairs0.a[k]]);
    EXPECT_EQ(x[pairs.b[k]], p.x[pairs0.b[k]]);
    EXPECT_EQ(y[pairs.b[k]], p.y[pairs0.b[k]]);
    EXPECT_EQ(pairs.restLength[k], pairs0.restLength[k]);
    moved += pairs.a[k] != pairs0.a[k];
  }
  EXPECT_GT(moved, 0u);
  for (std::size_t k = 0; k < triads.size(); ++k) {
    EXPECT_EQ(x[triads.a[k]], p.x[triads0.a[k]]);
    EXPECT_EQ(y[triads.b[k]], p.y[triads0.b[k]]);
    EXPECT_EQ(x[triads.c[k]], p.x[triads0.c[k]]);
    EXPECT_EQ(y[triads.c[k]], p.y[triads0.c[k]]);
    EXPECT_EQ(triads.restBX[k], triads0.restBX[k]);
  }
  // Back again: the original lists.
  std::vector<std::uint32_t> inverse(n);
  for (std::uint32_t i = 0; i < n; ++i) inverse[newIndexOfOld[i]] = i;
  remapPairs(pairs, inverse);
  remapTriads(triads, inverse);
  EXPECT_EQ(tuples(pairs), tuples(pairs0));
  EXPECT_EQ(tuples(triads), tuples(triads0));
}

TEST(PairsTriads, RemapAfterCompactionDropsTheTouchedInOrder) {
  const int nx = 9, ny = 7;
  Particles p;
  addLattice(p, nx, ny, kSpringParticle | kElasticParticle);
  const std::uint32_t n = p.size();
  const ParticlePairs pairs0 = pairsOf(p, {0, n, 1.0f});
  const ParticleTriads triads0 = triadsOf(p, {0, n, 1.0f});

  std::vector<bool> removed(n, false);
  for (std::uint32_t i : {0u, 10u, 11u, 31u, 62u}) removed[i] = true;
  std::vector<std::uint32_t> newIndexOfOld(n);
  std::uint32_t next = 0;
  for (std::uint32_t i = 0; i < n; ++i) newIndexOfOld[i] = removed[i] ? kRemovedIndex : next++;

  std::vector<PairTuple> expectedPairs;
  for (auto [a, b, f, s, r] : tuples(pairs0)) {
    if (!removed[a] && !removed[b]) expectedPairs.emplace_back(newIndexOfOld[a], newIndexOfOld[b], f, s, r);
  }
  std::vector<TriadTuple> expectedTriads;
  for (TriadTuple t : tuples(triads0)) {
    auto& [a, b, c, f, s, ax, ay, bx, by, cx, cy] = t;
    if (removed[a] || removed[b] || removed[c]) continue;
    a = newIndexOfOld[a], b = newIndexOfOld[b], c = newIndexOfOld[c];
    expectedTriads.push_back(t);
  }
  ASSERT_LT(expectedPairs.size(), pairs0.size());
  ASSERT_GT(expectedPairs.size(), 0u);
  ASSERT_LT(expectedTriads.size(), triads0.size());

  ParticlePairs pairs = pairs0;
  ParticleTriads triads = triads0;
  remapPairs(pairs, newIndexOfOld);
  remapTriads(triads, newIndexOfOld);
  EXPECT_EQ(tuples(pairs), expectedPairs);
  EXPECT_EQ(tuples(triads), expectedTriads);
  // Every array has the new size (solves read them all).
  EXPECT_EQ(pairs.restLength.size(), pairs.size());
  EXPECT_EQ(triads.restCY.size(), triads.size());

  // Indices outside the table count as removed; everything removed leaves nothing.
  remapPairs(pairs, std::span<const std::uint32_t>(newIndexOfOld.data(), 0));
  EXPECT_EQ(pairs.size(), 0u);
  pairs = pairs0;
  pairs.clear();
  triads.clear();
  EXPECT_EQ(pairs.size() + triads.size() + triads.restAX.size() + pairs.restLength.size(), 0u);
}

// ---- Spring solve -----------------------------------------------------------------------

ParticlePairs onePair(std::uint32_t a, std::uint32_t b, float restLength, float strength = 1.0f,
                      std::uint32_t flags = kSpringParticle) {
  ParticlePairs pairs;
  pairs.a.push_back(a), pairs.b.push_back(b), pairs.flags.push_back(flags), pairs.strength.push_back(strength),
      pairs.restLength.push_back(restLength);
  return pairs;
}

float predictedDistance(const Particles& p, std::uint32_t a, std::uint32_t b, float dt) {
  const float dx = (p.x[b] + dt * p.vx[b]) - (p.x[a] + dt * p.vx[a]);
  const float dy = (p.y[b] + dt * p.vy[b]) - (p.y[a] + dt * p.vy[a]);
  return std::sqrt(dx * dx + dy * dy);
}

void springs(const ParticlePairs& pairs, Particles& p, float dt, float strength) {
  solveSprings(pairs, p.x.data(), p.y.data(), p.vx.data(), p.vy.data(), dt, strength);
}

TEST(PairsTriads, SpringSolveMovesAStretchedOrCompressedPairTowardsRestLength) {
  const float dt = 1.0f / 60.0f, springStrength = 0.25f, pairStrength = 0.8f;
  for (const float restLength : {1.0f, 2.5f}) {  // Stretched, then compressed.
    Particles p;
    p.add(0.1f, 0.0f, kSpringParticle, 0.3f, -0.1f);
    p.add(1.6f, 0.2f, kSpringParticle, -0.2f, 0.4f);
    const float before = predictedDistance(p, 0, 1, dt);
    const Particles old = p;
    springs(onePair(0, 1, restLength, pairStrength), p, dt, springStrength);
    // The predicted separation moves by 2 dt k (L - r) = 2 springStrength pairStrength (L - r).
    const float after = predictedDistance(p, 0, 1, dt);
    EXPECT_NEAR(after, before + 2.0f * springStrength * pairStrength * (restLength - before), 1e-5f);
    EXPECT_LT(std::abs(after - restLength), std::abs(before - restLength));
    // Equal and opposite, along the pair.
    const float dax = p.vx[0] - old.vx[0], day = p.vy[0] - old.vy[0];
    const float dbx = p.vx[1] - old.vx[1], dby = p.vy[1] - old.vy[1];
    EXPECT_NEAR(dax + dbx, 0.0f, 1e-6f);
    EXPECT_NEAR(day + dby, 0.0f, 1e-6f);
    EXPECT_GT(std::hypot(dax, day), 1.0f);
    const float ux = (old.x[1] + dt * old.vx[1]) - (old.x[0] + dt * old.vx[0]);
    const float uy = (old.y[1] + dt * old.vy[1]) - (old.y[0] + dt * old.vy[0]);
    EXPECT_NEAR(dax * uy - day * ux, 0.0f, 1e-4f) << "along the predicted separation";
  }
}

TEST(PairsTriads, SpringSolveLeavesAPairAtRestLengthAlone) {
  const float dt = 0.5f;  // Exact predicted positions: r == restLength to the bit.
  Particles p;
  p.add(0.0f, 0.0f, kSpringParticle, 0.5f, 0.25f);
  p.add(1.0f, 0.0f, kSpringParticle, 0.5f, 0.25f);
  springs(onePair(0, 1, 1.0f), p, dt, 0.25f);
  EXPECT_EQ(p.vx, (std::vector<float>{0.5f, 0.5f}));
  EXPECT_EQ(p.vy, (std::vector<float>{0.25f, 0.25f}));

  // A pair made where the particles stand, at rest: no change beyond rounding.
  Particles q;
  q.add(0.31f, -0.27f, kSpringParticle);
  q.add(0.35f, -0.22f, kSpringParticle);
  springs(pairsOf(q, {0, 2, 1.0f}), q, 1.0f / 60.0f, 0.25f);
  for (float v : {q.vx[0], q.vy[0], q.vx[1], q.vy[1]}) EXPECT_NEAR(v, 0.0f, 1e-5f);
}

TEST(PairsTriads, SpringSolveNeedsTheSpringFlagAndAPositiveStep) {
  Particles p;
  p.add(0.0f, 0.0f, kSpringParticle, 0.1f, 0.0f);
  p.add(2.0f, 0.0f, kSpringParticle, 0.0f, 0.0f);
  const Particles old = p;
  springs(onePair(0, 1, 1.0f, 1.0f, kViscousParticle), p, 1.0f / 60.0f, 0.25f);
  EXPECT_EQ(p.vx, old.vx);
  springs(onePair(0, 1, 1.0f), p, 0.0f, 0.25f);
  EXPECT_EQ(p.vx, old.vx);
  springs(onePair(0, 1, 1.0f), p, 1.0f / 60.0f, 0.25f);
  EXPECT_NE(p.vx, old.vx);
}

TEST(PairsTriads, SpringSolveOfCoincidentParticlesIsFinite) {
  Particles p;
  p.add(1.0f, 1.0f, kSpringParticle, 0.2f, -0.3f);
  p.add(1.0f, 1.0f, kSpringParticle, 0.2f, -0.3f);  // Predicted positions coincide: r == 0.
  p.add(1.0f, 1.0f, kSpringParticle, 0.2f, -0.3f);
  p.x[2] += 1e-30f;  // Not representable next to 1: coincides too.
  Particles q;
  q.add(0.0f, 0.0f, kSpringParticle);
  q.add(1e-18f, 0.0f, kSpringParticle);  // Tiny but non-zero separation: a direction.
  q.add(3.0f, 0.0f, kSpringParticle);
  q.add(3.0f, 1e-37f, kSpringParticle);  // Its square underflows: r == 0 as well.
  springs(onePair(0, 1, 0.5f), p, 1.0f / 60.0f, 0.25f);
  springs(onePair(1, 2, 0.5f), p, 1.0f / 60.0f, 0.25f);
  springs(onePair(0, 1, 0.5f), q, 1.0f, 0.25f);
  springs(onePair(2, 3, 0.5f), q, 1.0f, 0.25f);
  for (const Particles* s : {&p, &q}) {
    for (std::size_t i = 0; i < s->vx.size(); ++i) {
      EXPECT_TRUE(std::isfinite(s->vx[i]) && std::isfinite(s->vy[i])) << i;
    }
  }
  EXPECT_EQ(p.vx[0], 0.2f);
  EXPECT_EQ(p.vy[1], -0.3f);
  EXPECT_NEAR(q.vx[0], -0.125f, 1e-6f);  // Pushed apart along +x: k (L - r) = 0.25 * 0.5.
  EXPECT_NEAR(q.vx[1], 0.125f, 1e-6f);
  EXPECT_EQ(q.vy[2], 0.0f);
  EXPECT_EQ(q.vy[3], 0.0f);
}

TEST(PairsTriads, SpringSolveIsSerialInCreationOrder) {
  // A chain 0-1-2, both pairs stretched: the second pair sees the first's update.
  Particles p;
  p.add(0.0f, 0.0f, kSpringParticle);
  p.add(1.5f, 0.0f, kSpringParticle);
  p.add(3.2f, 0.4f, kSpringParticle);
  ParticlePairs chain = onePair(0, 1, 1.0f);
  chain.a.push_back(1), chain.b.push_back(2), chain.flags.push_back(kSpringParticle), chain.strength.push_back(1.0f),
      chain.restLength.push_back(1.0f);
  const float dt = 1.0f / 60.0f;
  Particles together = p, oneByOne = p, reversed = p;
  springs(chain, together, dt, 0.25f);
  springs(onePair(0, 1, 1.0f), oneByOne, dt, 0.25f);
  springs(onePair(1, 2, 1.0f), oneByOne, dt, 0.25f);
  springs(onePair(1, 2, 1.0f), reversed, dt, 0.25f);
  springs(onePair(0, 1, 1.0f), reversed, dt, 0.25f);
  EXPECT_EQ(together.vx, oneByOne.vx);
  EXPECT_EQ(together.vy, oneByOne.vy);
  EXPECT_NE(together.vx, reversed.vx);
  float momentumX = 0.0f, momentumY = 0.0f;
  for (int i = 0; i < 3; ++i) momentumX += together.vx[i], momentumY += together.vy[i];
  EXPECT_NEAR(momentumX, 0.0f, 1e-5f);
  EXPECT_NEAR(momentumY, 0.0f, 1e-5f);
}

// ---- Elastic solve ----------------------------------------------------------------------

void elastic(const ParticleTriads& triads, Particles& p, float dt, float strength) {
  solveElastic(triads, p.x.data(), p.y.data(), p.vx.data(), p.vy.data(), dt, strength);
}

// Residual of the best rigid fit of the rest offsets to the predicted triangle:
// min over rotations of sum |(p_i - centroid) - R o_i|^2.
double shapeError(const ParticleTriads& t, std::size_t k, const Particles& p, float dt) {
  const std::uint32_t v[3] = {t.a[k], t.b[k], t.c[k]};
  const double ox[3] = {t.restAX[k], t.restBX[k], t.restCX[k]}, oy[3] = {t.restAY[k], t.restBY[k], t.restCY[k]};
  double px[3], py[3], mx = 0.0, my = 0.0;
  for (int j = 0; j < 3; ++j) {
    px[j] = p.x[v[j]] + static_cast<double>(dt) * p.vx[v[j]];
    py[j] = p.y[v[j]] + static_cast<double>(dt) * p.vy[v[j]];
    mx += px[j] / 3.0, my += py[j] / 3.0;
  }
  double s = 0.0, c = 0.0, sum = 0.0;
  for (int j = 0; j < 3; ++j) {
    px[j] -= mx, py[j] -= my;
    s += ox[j] * py[j] - oy[j] * px[j];
    c += ox[j] * px[j] + oy[j] * py[j];
  }
  const double angle = std::atan2(s, c);
  for (int j = 0; j < 3; ++j) {
    const double rx = std::cos(angle) * ox[j] - std::sin(angle) * oy[j];
    const double ry = std::sin(angle) * ox[j] + std::cos(angle) * oy[j];
    sum += (px[j] - rx) * (px[j] - rx) + (py[j] - ry) * (py[j] - ry);
  }
  return sum;
}

// One triad made from a triangle at rest, its particles then placed by `place`.
struct TriadScene {
  Particles p;
  ParticleTriads triads;
};

TriadScene restTriad() {
  TriadScene s;
  s.p.add(0.0f, 0.0f, kElasticParticle);
  s.p.add(0.08f, 0.01f, kElasticParticle);
  s.p.add(0.03f, 0.07f, kElasticParticle);
  s.triads = triadsOf(s.p, {0, 3, 0.9f});
  EXPECT_EQ(s.triads.size(), 1u);
  return s;
}

TEST(PairsTriads, ElasticSolveIgnoresRigidMotion) {
  TriadScene s = restTriad();
  const float angle = 1.1f, cs = std::cos(angle), sn = std::sin(angle);
  for (std::size_t i = 0; i < 3; ++i) {
    const float x = s.p.x[i], y = s.p.y[i];
    s.p.x[i] = 3.0f + cs * x - sn * y;
    s.p.y[i] = -2.0f + sn * x + cs * y;
    s.p.vx[i] = 0.7f;  // Translating: the predicted triangle is rotated and moved only.
    s.p.vy[i] = -1.3f;
  }
  const Particles old = s.p;
  elastic(s.triads, s.p, 1.0f / 60.0f, 0.25f);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.p.vx[i], old.vx[i], 1e-4f) << i;
    EXPECT_NEAR(s.p.vy[i], old.vy[i], 1e-4f) << i;
  }
}

TEST(PairsTriads, ElasticSolvePushesADeformedTriadBack) {
  const float dt = 1.0f / 60.0f, elasticStrength = 0.25f;
  TriadScene s = restTriad();
  // Rotate a little, stretch one vertex, and give everyone some velocity.
  const float angle = -0.4f, cs = std::cos(angle), sn = std::sin(angle);
  for (std::size_t i = 0; i < 3; ++i) {
    const float x = s.p.x[i], y = s.p.y[i];
    s.p.x[i] = cs * x - sn * y, s.p.y[i] = sn * x + cs * y;
    s.p.vx[i] = 0.1f * static_cast<float>(i), s.p.vy[i] = -0.05f;
  }
  s.p.x[1] += 0.03f, s.p.y[2] -= 0.02f;
  const Particles old = s.p;
  const double before = shapeError(s.triads, 0, s.p, dt);
  ASSERT_GT(before, 1e-5);
  elastic(s.triads, s.p, dt, elasticStrength);
  const double after = shapeError(s.triads, 0, s.p, dt);
  // Each predicted vertex moves a quarter of the way (dt k = 0.25 * 0.9) to its fitted rest
  // place, so the residual shrinks by at least (1 - 0.225)^2.
  EXPECT_LT(after, before * (1.0 - 0.225) * (1.0 - 0.225) * 1.001);
  float momentumX = 0.0f, momentumY = 0.0f;
  for (std::size_t i = 0; i < 3; ++i) momentumX += s.p.vx[i] - old.vx[i], momentumY += s.p.vy[i] - old.vy[i];
  EXPECT_NEAR(momentumX, 0.0f, 1e-5f);
  EXPECT_NEAR(momentumY, 0.0f, 1e-5f);
  EXPECT_GT(std::abs(s.p.vx[1] - old.vx[1]), 0.1f);
}

TEST(PairsTriads, ElasticSolveOfALatticeConservesMomentum) {
  const int n = 12;
  Particles p;
  addLattice(p, n, n, kElasticParticle);
  const ParticleTriads triads = triadsOf(p, {0, static_cast<std::uint32_t>(n * n), 1.0f});
  std::mt19937 rng(9);
  std::normal_distribution<float> jitter(0.0f, 0.01f), speed(0.0f, 0.5f);
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    p.x[i] += jitter(rng), p.y[i] += jitter(rng), p.vx[i] = speed(rng), p.vy[i] = speed(rng);
    mx += p.vx[i], my += p.vy[i];
  }
  const float dt = 1.0f / 60.0f;
  double errorBefore = 0.0, errorAfter = 0.0;
  for (std::size_t k = 0; k < triads.size(); ++k) errorBefore += shapeError(triads, k, p, dt);
  elastic(triads, p, dt, 0.25f);
  for (std::size_t k = 0; k < triads.size(); ++k) errorAfter += shapeError(triads, k, p, dt);
  double mx2 = 0.0, my2 = 0.0;
  for (std::size_t i = 0; i < p.x.size(); ++i) mx2 += p.vx[i], my2 += p.vy[i];
  EXPECT_NEAR(mx2, mx, 1e-3);
  EXPECT_NEAR(my2, my, 1e-3);
  EXPECT_LT(errorAfter, errorBefore * 0.8);
}

TEST(PairsTriads, ElasticSolveOfACollapsedTriadIsFinite) {
  TriadScene s = restTriad();
  for (std::size_t i = 0; i < 3; ++i) s.p.x[i] = 0.5f, s.p.y[i] = 0.5f, s.p.vx[i] = 0.0f, s.p.vy[i] = 0.0f;
  const float dt = 1.0f / 60.0f;
  elastic(s.triads, s.p, dt, 0.25f);
  // No best rotation: the unrotated rest shape, v = k o.
  const float k = 0.25f / dt * 0.9f;
  EXPECT_NEAR(s.p.vx[1], k * s.triads.restBX[0], 1e-4f);
  EXPECT_NEAR(s.p.vy[2], k * s.triads.restCY[0], 1e-4f);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(std::isfinite(s.p.vx[i]) && std::isfinite(s.p.vy[i]));
}

TEST(PairsTriads, ElasticSolveNeedsTheElasticFlag) {
  TriadScene s = restTriad();
  s.p.x[0] -= 0.05f;
  s.triads.flags[0] = kSpringParticle;
  const Particles old = s.p;
  elastic(s.triads, s.p, 1.0f / 60.0f, 0.25f);
  EXPECT_EQ(s.p.vx, old.vx);
  s.triads.flags[0] = kElasticParticle;
  elastic(s.triads, s.p, 1.0f / 60.0f, 0.25f);
  EXPECT_NE(s.p.vx, old.vx);
}

TEST(PairsTriads, SpringsAndElasticTriadsAreDisjointUnlessAParticleIsInBoth) {
  Particles p;
  addLattice(p, 6, 6, kSpringParticle);
  addLattice(p, 6, 6, kElasticParticle, 1.0f, 0.0f);
  const ParticlePairs pairs = pairsOf(p, {0, 36, 1.0f});
  const ParticleTriads triads = triadsOf(p, {36, 36, 1.0f});
  ASSERT_GT(pairs.size(), 0u);
  ASSERT_GT(triads.size(), 0u);
  AlignedArray<std::uint8_t> marks;
  EXPECT_TRUE(springsAndElasticDisjoint(pairs, triads, p.size(), marks));
  // One pair reaching into the elastic block.
  ParticlePairs crossing = pairs;
  crossing.a.push_back(5), crossing.b.push_back(36), crossing.flags.push_back(kSpringParticle);
  crossing.strength.push_back(1.0f), crossing.restLength.push_back(0.1f);
  EXPECT_FALSE(springsAndElasticDisjoint(crossing, triads, p.size(), marks));
  // Entries without their solve's flag move nothing, so they do not count.
  crossing.flags[crossing.size() - 1] = kElasticParticle;
  EXPECT_TRUE(springsAndElasticDisjoint(crossing, triads, p.size(), marks));
  ParticleTriads inert = triads;
  for (std::uint32_t& f : inert.flags) f = kSpringParticle;
  crossing.flags[crossing.size() - 1] = kSpringParticle;
  EXPECT_TRUE(springsAndElasticDisjoint(crossing, inert, p.size(), marks));
}

}  // namespace
}  // namespace surge::detail
