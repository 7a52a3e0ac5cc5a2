// The (vx, vy) pair access of the contact solve: the wide gather and in-order update
// against the one-lane path, with repeated particles inside one vector (their updates must
// land one after the other, in lane order, as in the scalar path).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "surge/simd/wide.h"

namespace {

using surge::simd::ScalarLanes;

#if SURGE_SIMD
std::vector<std::uint32_t> indicesWithRepeats(std::size_t count, std::uint32_t particles, std::mt19937& rng) {
  std::uniform_int_distribution<std::uint32_t> pick(0, particles - 1);
  std::vector<std::uint32_t> out(count);
  for (auto& i : out) i = pick(rng);
  out[3] = out[1];  // Same particle twice in one vector, as a and as a (every width has 4 lanes).
  if (count > 5) out[5] = out[4];
  return out;
}

using surge::simd::WideLanes;
constexpr std::size_t W = WideLanes::width;

TEST(VelocityPairs, GatherMatchesScalar) {
  std::mt19937 rng(11);
  std::vector<float> pairs(2 * 300);
  for (std::size_t k = 0; k < pairs.size(); ++k) pairs[k] = static_cast<float>(k) * 0.25f - 7.0f;
  const std::vector<std::uint32_t> index = indicesWithRepeats(W, 300, rng);
  WideLanes::F x, y;
  WideLanes::gatherPairs(pairs.data(), WideLanes::I::load_unaligned(reinterpret_cast<const std::int32_t*>(index.data())), x,
                         y);
  alignas(64) float xs[W], ys[W];
  x.store_aligned(xs), y.store_aligned(ys);
  for (std::size_t k = 0; k < W; ++k) {
    float sx, sy;
    ScalarLanes::gatherPairs(pairs.data(), static_cast<std::int32_t>(index[k]), sx, sy);
    EXPECT_EQ(xs[k], sx) << "lane " << k;
    EXPECT_EQ(ys[k], sy) << "lane " << k;
    EXPECT_EQ(sx, pairs[2 * index[k]]);
    EXPECT_EQ(sy, pairs[2 * index[k] + 1]);
  }
}

TEST(VelocityPairs, UpdatesLandInLaneOrderLikeScalar) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> value(-3.0f, 3.0f);
  for (int trial = 0; trial < 50; ++trial) {
    const std::uint32_t particles = trial < 25 ? 6 : 400;  // Few particles: many repeats.
    std::vector<float> start(2 * particles);
    for (float& v : start) v = value(rng);
    const std::vector<std::uint32_t> a = indicesWithRepeats(W, particles, rng);
    std::vector<std::uint32_t> b = indicesWithRepeats(W, particles, rng);
    b[7 % W] = a[2];  // A particle as a in one lane and b in another.
    alignas(64) float ax[W], ay[W], bx[W], by[W];
    for (std::size_t k = 0; k < W; ++k) ax[k] = value(rng), ay[k] = value(rng), bx[k] = value(rng), by[k] = value(rng);
    std::vector<float> wide = start, plain = start;
    WideLanes::applyPairImpulses(wide.data(), a.data(), b.data(), WideLanes::F::load_aligned(ax),
                                 WideLanes::F::load_aligned(ay), WideLanes::F::load_aligned(bx),
                                 WideLanes::F::load_aligned(by));
    for (std::size_t k = 0; k < W; ++k)
      ScalarLanes::applyPairImpulses(plain.data(), &a[k], &b[k], ax[k], ay[k], bx[k], by[k]);
    ASSERT_EQ(0, std::memcmp(wide.data(), plain.data(), wide.size() * sizeof(float))) << "trial " << trial;
    // And the scalar path is the plain arithmetic.
    std::vector<float> byHand = start;
    for (std::size_t k = 0; k < W; ++k) {
      byHand[2 * a[k]] += ax[k], byHand[2 * a[k] + 1] += ay[k];
      byHand[2 * b[k]] -= bx[k], byHand[2 * b[k] + 1] -= by[k];
    }
    ASSERT_EQ(0, std::memcmp(byHand.data(), plain.data(), plain.size() * sizeof(float)));
  }
}
#endif

TEST(VelocityPairs, ScalarGatherReadsTheParticlesPair) {
  const std::vector<float> pairs{1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f};
  float x = 0.0f, y = 0.0f;
  ScalarLanes::gatherPairs(pairs.data(), 2, x, y);
  EXPECT_EQ(x, 5.0f);
  EXPECT_EQ(y, 6.0f);
}

}  // namespace
