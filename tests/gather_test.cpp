// gatherByIndex (whole runs copied as vectors) against the plain dst[i] = src[index[i]].
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "surge/simd/gather.h"

namespace {

using surge::simd::gatherByIndex;

enum class Order { kIdentity, kShifted, kNearlyIdentity, kRandom };

// Orders like the step's: the identity; runs that start off a multiple of 16 (every index
// shifted by 5, the first five moved to the end); the identity with elements moved a short
// way (for n >= 40: runs of many lengths); or a random permutation. The vector path runs
// only in AVX-512 builds with SURGE_SIMD; elsewhere this checks the plain loop.
std::vector<std::uint32_t> makeOrder(std::size_t n, Order kind, std::uint32_t seed) {
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::mt19937 rng(seed);
  if (kind == Order::kIdentity) return order;
  if (kind == Order::kShifted) {
    std::rotate(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(5, n)), order.end());
    return order;
  }
  if (kind == Order::kRandom) {
    std::shuffle(order.begin(), order.end(), rng);
    return order;
  }
  for (std::size_t moves = n / 40; moves > 0 && n > 20; --moves) {
    const std::size_t from = rng() % (n - 20);
    std::rotate(order.begin() + from, order.begin() + from + 1, order.begin() + from + 1 + rng() % 19);
  }
  return order;
}

template <class T>
void expectMatchesPlainGather(std::size_t n, Order kind) {
  std::vector<T> src(n);  // exactly n, so AddressSanitizer sees a read past the end
  for (std::size_t i = 0; i < src.size(); ++i) src[i] = static_cast<T>(3 * i + 1);
  const std::vector<std::uint32_t> order = makeOrder(n, kind, static_cast<std::uint32_t>(n));
  std::vector<T> fast(n + 16, T{0}), plain(n + 16, T{0});  // room to see a write past n
  gatherByIndex(src.data(), order.data(), fast.data(), n);
  for (std::size_t i = 0; i < n; ++i) plain[i] = src[order[i]];
  EXPECT_EQ(fast, plain) << n << " elements, order kind " << static_cast<int>(kind);
}

TEST(GatherByIndex, MatchesPlainGatherForEveryShape) {
  for (std::size_t n : {0u, 1u, 15u, 16u, 17u, 31u, 32u, 33u, 100u, 1000u, 4099u}) {
    for (Order kind : {Order::kIdentity, Order::kShifted, Order::kNearlyIdentity, Order::kRandom}) {
      expectMatchesPlainGather<float>(n, kind);
      expectMatchesPlainGather<std::uint32_t>(n, kind);
      expectMatchesPlainGather<std::uint64_t>(n, kind);
    }
  }
}

// A block whose first 15 indices run on and whose last breaks the run must not be copied.
TEST(GatherByIndex, BlockWithOneBreakInItsRunIsNotCopiedWhole) {
  std::vector<float> src(64);
  std::iota(src.begin(), src.end(), 0.0f);
  for (std::size_t broken = 0; broken < 16; ++broken) {
    std::vector<std::uint32_t> order(32);
    std::iota(order.begin(), order.end(), 8u);
    order[broken] = 60;  // breaks the run at one lane of the first block
    std::vector<float> out(32, -1.0f);
    gatherByIndex(src.data(), order.data(), out.data(), order.size());
    for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(out[i], src[order[i]]) << "lane " << i;
  }
}

}  // namespace
