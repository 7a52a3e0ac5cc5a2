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

// Orders like the step's: the identity with some elements moved a short way (runs of
// consecutive indices, some exactly 16 long and 16-aligned, some one short of it), or a
// random permutation.
std::vector<std::uint32_t> makeOrder(std::size_t n, bool nearlyIdentity, std::uint32_t seed) {
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::mt19937 rng(seed);
  if (!nearlyIdentity) {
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
void expectMatchesPlainGather(std::size_t n, bool nearlyIdentity) {
  std::vector<T> src(n + 16);
  for (std::size_t i = 0; i < src.size(); ++i) src[i] = static_cast<T>(3 * i + 1);
  const std::vector<std::uint32_t> order = makeOrder(n, nearlyIdentity, static_cast<std::uint32_t>(n));
  std::vector<T> fast(n + 16, T{0}), plain(n + 16, T{0});
  gatherByIndex(src.data(), order.data(), fast.data(), n);
  for (std::size_t i = 0; i < n; ++i) plain[i] = src[order[i]];
  EXPECT_EQ(fast, plain) << n << " elements, " << (nearlyIdentity ? "nearly identity" : "random");
}

TEST(GatherByIndex, MatchesPlainGatherForEveryShape) {
  for (std::size_t n : {0u, 1u, 15u, 16u, 17u, 31u, 32u, 33u, 100u, 1000u, 4099u}) {
    for (bool nearlyIdentity : {true, false}) {
      expectMatchesPlainGather<float>(n, nearlyIdentity);
      expectMatchesPlainGather<std::uint32_t>(n, nearlyIdentity);
      expectMatchesPlainGather<std::uint64_t>(n, nearlyIdentity);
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
