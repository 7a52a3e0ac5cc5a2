#pragma once
/// @file interleave.h
/// Interleaving 16 segments of an array: out[i * 16 + s] = in[s * rows + i]. This is the
/// transpose of a 16 x rows matrix of 32-bit words, done 16 x 16 blocks at a time in
/// registers on AVX-512 (64 unpacks and lane shuffles per block instead of 256 gathered loads).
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

// In-register transpose of 16 rows of 16 words: r[c][k] becomes old r[k][c]. Two stages of
// in-lane unpacks give, per 128-bit lane, 4 x 4 transposed sub-blocks; two stages of
// 128-bit lane shuffles then move the sub-blocks into place. (In-lane unpacks and lane
// shuffles are cheaper than two-source permutes: bench/README.md, "Figures behind the code".)
inline void transpose16x16(__m512i* r) {
  __m512i t[16], u[16];
  // The zero-masked forms with a full mask are the same instructions; gcc 12's plain
  // _mm512_unpack{lo,hi}_epi{32,64} and _mm512_shuffle_i32x4 trip -Wuninitialized inside its
  // own header.
  constexpr __mmask16 kAll = 0xFFFF;
  constexpr __mmask8 kAllPairs = 0xFF;
  for (int p = 0; p < 8; ++p) {  // Rows 2p, 2p + 1, word by word.
    t[2 * p] = _mm512_maskz_unpacklo_epi32(kAll, r[2 * p], r[2 * p + 1]);
    t[2 * p + 1] = _mm512_maskz_unpackhi_epi32(kAll, r[2 * p], r[2 * p + 1]);
  }
  // u[4g + j], lane L: column 4L + j of rows 4g .. 4g + 3.
  for (int g = 0; g < 4; ++g) {
    u[4 * g + 0] = _mm512_maskz_unpacklo_epi64(kAllPairs, t[4 * g], t[4 * g + 2]);
    u[4 * g + 1] = _mm512_maskz_unpackhi_epi64(kAllPairs, t[4 * g], t[4 * g + 2]);
    u[4 * g + 2] = _mm512_maskz_unpacklo_epi64(kAllPairs, t[4 * g + 1], t[4 * g + 3]);
    u[4 * g + 3] = _mm512_maskz_unpackhi_epi64(kAllPairs, t[4 * g + 1], t[4 * g + 3]);
  }
  // For each j: lane g of output row 4L + j is lane L of u[4g + j].
  for (int j = 0; j < 4; ++j) {
    const __m512i v0 = _mm512_maskz_shuffle_i32x4(kAll, u[j], u[4 + j], 0x44);       // u0.L0 u0.L1 u1.L0 u1.L1
    const __m512i v1 = _mm512_maskz_shuffle_i32x4(kAll, u[j], u[4 + j], 0xEE);       // u0.L2 u0.L3 u1.L2 u1.L3
    const __m512i v2 = _mm512_maskz_shuffle_i32x4(kAll, u[8 + j], u[12 + j], 0x44);  // u2.L0 u2.L1 u3.L0 u3.L1
    const __m512i v3 = _mm512_maskz_shuffle_i32x4(kAll, u[8 + j], u[12 + j], 0xEE);  // u2.L2 u2.L3 u3.L2 u3.L3
    r[j] = _mm512_maskz_shuffle_i32x4(kAll, v0, v2, 0x88);
    r[4 + j] = _mm512_maskz_shuffle_i32x4(kAll, v0, v2, 0xDD);
    r[8 + j] = _mm512_maskz_shuffle_i32x4(kAll, v1, v3, 0x88);
    r[12 + j] = _mm512_maskz_shuffle_i32x4(kAll, v1, v3, 0xDD);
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
    detail::transpose16x16(r);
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
