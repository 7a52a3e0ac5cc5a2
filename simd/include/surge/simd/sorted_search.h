#pragma once
/// @file sorted_search.h
/// Forward search in a sorted array: the first element above a limit. Walks that advance a
/// few elements at a time end in a mispredicted branch per walk when written as a loop;
/// comparing a whole vector and taking the first set bit makes them nearly branch-free.

#include <cstddef>
#include <cstdint>

#if SURGE_SIMD && defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace surge::simd {

/// Smallest j >= from with values[j] > limit, for values sorted in non-decreasing order.
/// Requires such an element to exist (a sentinel) and 16 readable elements from every
/// position up to it (SoA arrays are padded that far, see kPadElements).
inline std::size_t firstGreater(const std::uint32_t* values, std::size_t from, std::uint32_t limit) {
#if SURGE_SIMD && defined(__AVX512F__)
  const __m512i bound = _mm512_set1_epi32(static_cast<int>(limit));
  for (;; from += 16) {
    const __m512i v = _mm512_loadu_si512(values + from);
    const auto above = static_cast<std::uint32_t>(_mm512_cmpgt_epu32_mask(v, bound));
    if (above != 0) return from + static_cast<std::size_t>(__builtin_ctz(above));
  }
#else
  while (values[from] <= limit) ++from;
  return from;
#endif
}

/// The same for 64-bit values (8 per vector).
inline std::size_t firstGreater(const std::uint64_t* values, std::size_t from, std::uint64_t limit) {
#if SURGE_SIMD && defined(__AVX512F__)
  const __m512i bound = _mm512_set1_epi64(static_cast<long long>(limit));
  for (;; from += 8) {
    const __m512i v = _mm512_loadu_si512(values + from);
    const auto above = static_cast<std::uint32_t>(_mm512_cmpgt_epu64_mask(v, bound));
    if (above != 0) return from + static_cast<std::size_t>(__builtin_ctz(above));
  }
#else
  while (values[from] <= limit) ++from;
  return from;
#endif
}

}  // namespace surge::simd
