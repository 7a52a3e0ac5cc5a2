#pragma once
/// @file interleave.h
/// Interleaving 16 segments of an array: out[i * 16 + s] = in[s * rows + i]. This is the
/// transpose of a 16 x rows matrix of 32-bit words, done 16 x 16 blocks at a time in
/// registers on AVX-512 (64 two-source permutes per block instead of 256 gathered loads).
/// A pure data move, so every path gives the same bits.

#include <cstddef>
#include <cstdint>

#if SURGE_SIMD && defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace surge::simd {

inline constexpr std::size_t kInterleaveSegments = 16;

/// The plain path: one element at a time.
template <class T>
void interleaveSegmentsScalar(const T* in, std::size_t rows, T* out) {
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t s = 0; s < kInterleaveSegments; ++s) out[i * kInterleaveSegments + s] = in[s * rows + i];
}

#if SURGE_SIMD && defined(__AVX512F__)
namespace detail {

// One stage of the in-register transpose: swaps bit `bit` of the row index with the same
// bit of the column index, for the row pair (low, high = low | bit).
template <int kBit>
inline void transposeStage(__m512i* r) {
  alignas(64) static constexpr auto kIndices = [] {
    struct {
      std::int32_t low[16], high[16];
    } t{};
    for (int c = 0; c < 16; ++c) {
      t.low[c] = (c & kBit) ? 16 + (c ^ kBit) : c;
      t.high[c] = (c & kBit) ? 16 + c : (c ^ kBit);
    }
    return t;
  }();
  const __m512i low = _mm512_load_si512(kIndices.low), high = _mm512_load_si512(kIndices.high);
  for (int row = 0; row < 16; ++row) {
    if (row & kBit) continue;
    const __m512i a = r[row], b = r[row | kBit];
    r[row] = _mm512_permutex2var_epi32(a, low, b);
    r[row | kBit] = _mm512_permutex2var_epi32(a, high, b);
  }
}

}  // namespace detail
#endif

/// One block of interleaveSegments: out[k * 16 + s] = in[s * rows + first + k] for
/// k < count (count <= 16) and s < 16. Lets a caller work on the interleaved block while it
/// is in registers or L1, instead of interleaving whole arrays first. T is a 4-byte type.
template <class T>
void interleaveBlock(const T* in, std::size_t rows, std::size_t first, std::size_t count, T* out) {
  static_assert(sizeof(T) == 4, "interleaveBlock moves 32-bit words");
#if SURGE_SIMD && defined(__AVX512F__)
  if (count == 16) {
    __m512i r[16];
    for (std::size_t s = 0; s < 16; ++s) r[s] = _mm512_loadu_si512(static_cast<const void*>(in + s * rows + first));
    detail::transposeStage<1>(r);
    detail::transposeStage<2>(r);
    detail::transposeStage<4>(r);
    detail::transposeStage<8>(r);
    for (std::size_t k = 0; k < 16; ++k) _mm512_storeu_si512(static_cast<void*>(out + k * 16), r[k]);
    return;
  }
#endif
  for (std::size_t k = 0; k < count; ++k)
    for (std::size_t s = 0; s < kInterleaveSegments; ++s) out[k * kInterleaveSegments + s] = in[s * rows + first + k];
}

/// out[i * 16 + s] = in[s * rows + i] for i < rows and s < 16. T is a 4-byte type; `out`
/// must not overlap `in`.
template <class T>
void interleaveSegments(const T* in, std::size_t rows, T* out) {
  for (std::size_t first = 0; first < rows; first += 16)
    interleaveBlock(in, rows, first, rows - first < 16 ? rows - first : 16, out + first * kInterleaveSegments);
}

}  // namespace surge::simd
