#pragma once
/// @file gather.h
/// Gather by index: dst[i] = src[index[i]]. After a stable sort of nearly sorted keys the
/// index array is mostly short runs of consecutive values, and on the 100k water box one
/// block in six of 16 is a whole run; such a block is one vector copy. Other blocks take
/// plain loads: on the AMD EPYC (Zen) cores this is tuned on, the hardware gather is slower
/// than them (figures in bench/README.md, "Figures behind the code").

#include <cstddef>
#include <cstdint>
#include <type_traits>

#if SURGE_SIMD && defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace surge::simd {

/// dst[i] = src[index[i]] for i in [0, n); every index must be a valid position of src,
/// src must hold fewer than 2^32 - 16 elements (the run test adds in 32 bits; Surge's
/// arrays stay below 2^31), and dst must overlap neither src nor index. Only AVX-512
/// builds with SURGE_SIMD copy runs as vectors, and only for 4-byte trivially copyable T;
/// the result is the same either way.
template <class T>
inline void gatherByIndex(const T* src, const std::uint32_t* index, T* dst, std::size_t n) {
  std::size_t i = 0;
#if SURGE_SIMD && defined(__AVX512F__)
  if constexpr (sizeof(T) == 4 && std::is_trivially_copyable_v<T>) {
    const __m512i lanes = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    for (; i + 16 <= n; i += 16) {
      const __m512i block = _mm512_loadu_si512(index + i);
      const __m512i run = _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(index[i])), lanes);
      if (_mm512_cmpneq_epi32_mask(block, run) == 0) {
        // All 16 sources are consecutive, so they are valid positions too.
        _mm512_storeu_si512(dst + i, _mm512_loadu_si512(src + index[i]));
      } else {
        for (std::size_t k = i; k < i + 16; ++k) dst[k] = src[index[k]];
      }
    }
  }
#endif
  for (; i < n; ++i) dst[i] = src[index[i]];
}

}  // namespace surge::simd
