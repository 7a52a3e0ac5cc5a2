// closeParts (splitGroup's parts) against a union-find over every pair, on random clouds of
// mixed densities, with points that do not connect; and a pile, in one part.
#include "close_parts.h"

#include <gtest/gtest.h>

#include <numeric>
#include <random>
#include <vector>

namespace surge::detail {
namespace {

std::vector<std::uint32_t> bruteForce(const std::vector<float>& x, const std::vector<float>& y,
                                      const std::vector<std::uint32_t>& connects, float diameter) {
  const std::size_t n = x.size();
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  const auto root = [&](std::uint32_t k) {
    while (parent[k] != k) k = parent[k];
    return k;
  };
  for (std::uint32_t a = 0; a < n; ++a) {
    for (std::uint32_t b = a + 1; b < n; ++b) {
      if (!connects[a] || !connects[b]) continue;
      const float dx = x[b] - x[a], dy = y[b] - y[a];
      if (dx * dx + dy * dy < diameter * diameter) {
        const std::uint32_t ra = root(a), rb = root(b);
        if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
      }
    }
  }
  for (std::uint32_t k = 0; k < n; ++k) parent[k] = root(k);
  return parent;
}

TEST(CloseParts, MatchesEveryPairOnRandomClouds) {
  std::mt19937 rng(11);
  for (const float spread : {0.5f, 1.0f, 3.0f}) {
    std::uniform_real_distribution<float> coord(-spread, spread);
    std::uniform_int_distribution<int> coin(0, 4);
    std::vector<float> x, y;
    std::vector<std::uint32_t> connects;
    for (int k = 0; k < 1500; ++k) x.push_back(coord(rng)), y.push_back(coord(rng)), connects.push_back(coin(rng) != 0);
    const float diameter = 0.1f;
    const std::vector<std::uint32_t> parts = closeParts(x, y, connects, diameter);
    EXPECT_EQ(parts, bruteForce(x, y, connects, diameter)) << "spread " << spread;
    std::size_t roots = 0;
    for (std::uint32_t k = 0; k < parts.size(); ++k) roots += parts[k] == k;
    EXPECT_GT(roots, 1u) << "the cloud has parts to find";
    EXPECT_LT(roots, parts.size()) << "and points to join";
  }
}

TEST(CloseParts, APileIsOnePartAndNonConnectingPointsStayAlone) {
  std::vector<float> x, y;
  std::vector<std::uint32_t> connects;
  for (int k = 0; k < 300000; ++k) {
    x.push_back(1e-7f * static_cast<float>(k % 500)), y.push_back(1e-7f * static_cast<float>(k / 500));
    connects.push_back(k % 1000 != 7);
  }
  const std::vector<std::uint32_t> parts = closeParts(x, y, connects, 0.1f);
  for (std::uint32_t k = 0; k < parts.size(); ++k) ASSERT_EQ(parts[k], k % 1000 == 7 ? k : 0u) << k;
}

}  // namespace
}  // namespace surge::detail
