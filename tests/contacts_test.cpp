// Contact generation against brute force, and the scalar against the SIMD kernel.
#include "contacts.h"
#include "kernels/contact_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <random>
#include <set>
#include <tuple>
#include <utility>

#include "surge/parallel/executor.h"
#include "surge/particle_system.h"
#include "system_state.h"
#include "test_access.h"

namespace surge {
namespace {

using Pair = std::pair<std::uint32_t, std::uint32_t>;

// Pairs closer than a diameter, by their handles' slots (indices change with sorting).
std::set<Pair> bruteForcePairs(const ParticleSystem& system, float diameter) {
  std::set<Pair> pairs;
  const auto x = system.positionX(), y = system.positionY();
  for (std::uint32_t i = 0; i < x.size(); ++i) {
    for (std::uint32_t j = i + 1; j < x.size(); ++j) {
      const float dx = x[j] - x[i], dy = y[j] - y[i];
      if (dx * dx + dy * dy < diameter * diameter) {
        const std::uint32_t a = system.handleAt(i).slot, b = system.handleAt(j).slot;
        pairs.insert({std::min(a, b), std::max(a, b)});
      }
    }
  }
  return pairs;
}

std::set<Pair> enginePairs(const ParticleSystem& system) {
  std::set<Pair> pairs;
  const auto list = system.contacts();
  for (std::size_t c = 0; c < list.a.size(); ++c) {
    EXPECT_LT(list.a[c], list.b[c]);
    const std::uint32_t a = system.handleAt(list.a[c]).slot, b = system.handleAt(list.b[c]).slot;
    const bool inserted = pairs.insert({std::min(a, b), std::max(a, b)}).second;
    EXPECT_TRUE(inserted) << "contact found twice";
  }
  return pairs;
}

ParticleSystem randomCloud(std::uint32_t n, float extent, std::uint32_t seed, float radius = 0.05f) {
  ParticleSystemDef def;
  def.radius = radius;
  // No forces: particles stay where they are, so the contacts match the final positions.
  def.gravity = {0.0f, 0.0f};
  def.pressureStrength = 0.0f;
  def.dampingStrength = 0.0f;
  ParticleSystem system(def);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> coord(-extent, extent);
  std::vector<Vec2> positions(n);
  for (Vec2& p : positions) p = {coord(rng), coord(rng)};
  ParticleBatchDef batch;
  batch.positions = positions;
  system.createParticles(batch);
  return system;
}

TEST(Contacts, MatchBruteForceOnRandomClouds) {
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    // Dense and sparse clouds.
    const float extent = seed % 2 ? 1.0f : 4.0f;
    ParticleSystem system = randomCloud(3000, extent, seed);
    system.step(1.0f / 60.0f, 1);
    const auto expected = bruteForcePairs(system, 0.1f);
    const auto found = enginePairs(system);
    ASSERT_GT(expected.size(), 100u);
    EXPECT_EQ(found, expected) << "seed " << seed;
  }
}

TEST(Contacts, NegativeAndFarCoordinates) {
  ParticleSystemDef def;
  def.radius = 0.5f;
  def.gravity = {0, 0};
  def.pressureStrength = 0.0f;
  def.dampingStrength = 0.0f;
  ParticleSystem system(def);
  // Two clusters very far apart, one at negative coordinates: keys must not wrap.
  std::vector<Vec2> positions;
  for (int k = 0; k < 50; ++k) positions.push_back({-1.0e6f + 0.3f * k, -2.0e5f + 0.2f * (k % 7)});
  for (int k = 0; k < 50; ++k) positions.push_back({3.0e6f + 0.3f * k, 1.0e6f + 0.2f * (k % 5)});
  ParticleBatchDef batch;
  batch.positions = positions;
  system.createParticles(batch);
  system.step(1.0f / 60.0f, 1);
  EXPECT_FALSE(detail::TestAccess::state(system).grid.narrowKeys);
  EXPECT_EQ(enginePairs(system), bruteForcePairs(system, 1.0f));
}

TEST(Contacts, CoincidentParticlesGiveFiniteNormals) {
  ParticleSystemDef def;
  def.radius = 0.05f;
  ParticleSystem system(def);
  std::vector<Vec2> positions(8, Vec2{1.0f, 1.0f});
  ParticleBatchDef batch;
  batch.positions = positions;
  system.createParticles(batch);
  system.step(1.0f / 60.0f, 1);
  const auto list = system.contacts();
  EXPECT_EQ(list.a.size(), 28u);
  for (std::size_t c = 0; c < list.a.size(); ++c) {
    EXPECT_TRUE(std::isfinite(list.normalX[c]) && std::isfinite(list.normalY[c]));
    EXPECT_FLOAT_EQ(list.normalX[c] * list.normalX[c] + list.normalY[c] * list.normalY[c], 1.0f);
  }
  for (float x : system.positionX()) EXPECT_TRUE(std::isfinite(x));
}

// Whether slot c's a (sideB false) or b (sideB true) is marked a wall particle in the
// buffer's wall bits.
bool isWallSide(const detail::ContactBuffer& contacts, std::size_t c, bool sideB) {
  return (contacts.wallBits[c / detail::kSolveBatch] & detail::wallBit(c, sideB)) != 0;
}

// With wall flags the search tags wall indices and the finish pass turns the tags into
// wall bits: they must be the bits computeWallBits finds from the flags themselves, the
// indices must come out untagged, and skipping wall pairs must drop exactly those pairs.
template <class Lanes>
void checkWallSharesFromTags() {
  ParticleSystem system = randomCloud(4000, 1.5f, 7);
  system.step(1.0f / 60.0f, 1);
  detail::SystemState& s = detail::TestAccess::state(system);
  const std::size_t n = system.particleCount();
  std::vector<std::uint32_t> flags(n + 64, 0);
  std::mt19937 rng(11);
  for (std::size_t i = 0; i < n; ++i) flags[i] = rng() % 3 == 0 ? kWallParticle : kWaterParticle;
  std::size_t wallPairs = 0;
  // Real contacts of a solve-layout buffer as (a, b, weight bits, shareA, shareB), sorted:
  // the layout's slot order depends on the count, so lists are compared as sets.
  using Row = std::tuple<std::uint32_t, std::uint32_t, std::uint32_t, float, float>;
  auto rows = [](const detail::ContactBuffer& c, bool dropWallPairs, const std::vector<std::uint32_t>& flags) {
    std::vector<Row> out;
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (detail::isPaddingContact(c.a[k], c.b[k])) continue;
      if (dropWallPairs && (flags[c.a[k]] & kWallParticle) && (flags[c.b[k]] & kWallParticle)) continue;
      out.emplace_back(c.a[k], c.b[k], std::bit_cast<std::uint32_t>(c.weight[k]), c.wallShares(k).a, c.wallShares(k).b);
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  for (std::size_t t = 0; t < s.tiles.size(); ++t) {
    detail::ContactBuffer plain, tagged, skipped;
    detail::SearchHits scratch;
    detail::ContactInputs in{s.particles.positionX.data(), s.particles.positionY.data(), 0.1f};
    detail::findTileContacts<Lanes>(s.grid, s.keys, in, s.tiles[t], scratch, plain);
    in.wallFlags = flags.data();
    detail::findTileContacts<Lanes>(s.grid, s.keys, in, s.tiles[t], scratch, tagged);
    in.skipWallPairs = true;
    detail::findTileContacts<Lanes>(s.grid, s.keys, in, s.tiles[t], scratch, skipped);
    ASSERT_EQ(plain.size(), tagged.size());
    ASSERT_EQ(tagged.wallBits.size(), detail::ContactBuffer::batchCount(tagged.size()));
    detail::ContactBuffer expected = tagged;
    detail::computeWallBits(expected, flags.data());
    for (std::size_t c = 0; c < tagged.size(); ++c) {
      ASSERT_EQ(plain.a[c], tagged.a[c]);
      ASSERT_EQ(plain.b[c], tagged.b[c]);
      ASSERT_EQ(plain.weight[c], tagged.weight[c]);
      ASSERT_EQ(isWallSide(tagged, c, false), isWallSide(expected, c, false)) << "contact " << c;
      ASSERT_EQ(isWallSide(tagged, c, true), isWallSide(expected, c, true)) << "contact " << c;
      const bool real = !detail::isPaddingContact(tagged.a[c], tagged.b[c]);
      if (real && (flags[tagged.a[c]] & kWallParticle) && (flags[tagged.b[c]] & kWallParticle)) ++wallPairs;
    }
    // Skipping wall pairs drops exactly those, and the rest keep their weights and shares.
    for (std::size_t c = 0; c < skipped.size(); ++c) ASSERT_LT(std::max(skipped.a[c], skipped.b[c]), n);
    ASSERT_EQ(rows(skipped, false, flags), rows(tagged, true, flags)) << "tile " << t;
  }
  EXPECT_GT(wallPairs, 100u);
}

TEST(Contacts, WallTagsGiveTheSharesOfTheFlagsScalar) { checkWallSharesFromTags<simd::ScalarLanes>(); }
#if SURGE_SIMD
TEST(Contacts, WallTagsGiveTheSharesOfTheFlagsSimd) { checkWallSharesFromTags<simd::WideLanes>(); }
#endif

#if SURGE_SIMD
TEST(Contacts, ScalarAndSimdKernelsGiveTheSameBits) {
  ParticleSystem system = randomCloud(5000, 2.0f, 42);
  system.step(1.0f / 60.0f, 1);
  detail::SystemState& s = detail::TestAccess::state(system);
  const std::size_t n = system.particleCount();
  const detail::ContactInputs in{s.particles.positionX.data(), s.particles.positionY.data(), 0.1f};
  for (std::size_t t = 0; t < s.tiles.size(); ++t) {
    std::vector<float> weightScalar(n + 1, 0.0f), weightWide(n + 1, 0.0f);
    detail::ContactBuffer scalar, wide;
    detail::SearchHits scratch;
    detail::findTileContacts<simd::ScalarLanes>(s.grid, s.keys, in, s.tiles[t], scratch, scalar);
    detail::findTileContacts<simd::WideLanes>(s.grid, s.keys, in, s.tiles[t], scratch, wide);
    detail::accumulateWeights(scalar, weightScalar.data());
    detail::accumulateWeights(wide, weightWide.data());
    ASSERT_EQ(scalar.size(), wide.size());
    for (std::size_t c = 0; c < scalar.size(); ++c) {
      ASSERT_EQ(scalar.a[c], wide.a[c]);
      ASSERT_EQ(scalar.b[c], wide.b[c]);
      ASSERT_EQ(std::bit_cast<std::uint32_t>(scalar.weight[c]), std::bit_cast<std::uint32_t>(wide.weight[c]));
      ASSERT_EQ(std::bit_cast<std::uint32_t>(scalar.normalX[c]), std::bit_cast<std::uint32_t>(wide.normalX[c]));
      ASSERT_EQ(std::bit_cast<std::uint32_t>(scalar.normalY[c]), std::bit_cast<std::uint32_t>(wide.normalY[c]));
    }
    ASSERT_EQ(weightScalar, weightWide);
  }
}
#endif

}  // namespace
}  // namespace surge
