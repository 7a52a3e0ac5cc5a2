#pragma once
/// @file prefetch.h
/// Software prefetch of the element `ahead` places past `base`, for streams the hardware
/// prefetcher serves too late (several arrays read or written in step, last touched a
/// substep ago, so no longer in this core's cache). The address may lie past the array's
/// end, where a prefetch does nothing; it is formed as an integer, so that is no
/// out-of-range pointer arithmetic.
#include <cstddef>
#include <cstdint>

namespace surge::simd {

inline constexpr std::size_t kCacheLineBytes = 64;
/// Elements of type T in one cache line.
template <class T>
inline constexpr std::size_t kPerCacheLine = kCacheLineBytes / sizeof(T);

template <class T>
inline const void* addressAhead(const T* base, std::size_t ahead) {
  return reinterpret_cast<const void*>(reinterpret_cast<std::uintptr_t>(base) + ahead * sizeof(T));
}

/// Asks for the line holding base[ahead], to be read.
template <class T>
inline void prefetchForRead(const T* base, std::size_t ahead) {
#if defined(__GNUC__)
  __builtin_prefetch(addressAhead(base, ahead), 0);
#else
  (void)base, (void)ahead;
#endif
}

/// Asks for the line holding base[ahead], to be written (owned, so the store does not wait).
template <class T>
inline void prefetchForWrite(const T* base, std::size_t ahead) {
#if defined(__GNUC__)
  __builtin_prefetch(addressAhead(base, ahead), 1);
#else
  (void)base, (void)ahead;
#endif
}

}  // namespace surge::simd
