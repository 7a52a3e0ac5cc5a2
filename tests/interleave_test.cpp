// The register transpose of interleaveSegments against the element-by-element path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include "surge/simd/interleave.h"

namespace {

using surge::simd::interleaveSegments;
using surge::simd::interleaveSegmentsScalar;

TEST(Interleave, MatchesScalarForEveryRowCount) {
  for (std::size_t rows : {0u, 1u, 5u, 15u, 16u, 17u, 31u, 32u, 33u, 100u, 257u}) {
    std::vector<std::uint32_t> in(16 * rows);
    std::iota(in.begin(), in.end(), 7u);
    std::vector<std::uint32_t> fast(16 * rows, 0), plain(16 * rows, 1);
    interleaveSegments(in.data(), rows, fast.data());
    interleaveSegmentsScalar(in.data(), rows, plain.data());
    EXPECT_EQ(fast, plain) << rows << " rows";
  }
}

TEST(Interleave, RowHoldsElementOfEverySegment) {
  const std::size_t rows = 37;
  std::vector<float> in(16 * rows);
  for (std::size_t k = 0; k < in.size(); ++k) in[k] = static_cast<float>(k) + 0.5f;
  std::vector<float> out(16 * rows);
  interleaveSegments(in.data(), rows, out.data());
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t s = 0; s < 16; ++s) ASSERT_EQ(out[i * 16 + s], static_cast<float>(s * rows + i) + 0.5f);
}

TEST(Interleave, BlocksMatchTheWholeInterleave) {
  for (std::size_t rows : {1u, 15u, 16u, 17u, 40u}) {
    std::vector<std::uint32_t> in(16 * rows);
    std::iota(in.begin(), in.end(), 3u);
    std::vector<std::uint32_t> whole(16 * rows), blocks(16 * rows, 0);
    interleaveSegments(in.data(), rows, whole.data());
    for (std::size_t first = 0; first < rows; first += 16)
      surge::simd::interleaveBlock(in.data(), rows, first, std::min<std::size_t>(16, rows - first),
                                   blocks.data() + first * 16);
    EXPECT_EQ(blocks, whole) << rows << " rows";
  }
}

}  // namespace
