#pragma once
/// @file wide.h
/// The small wide-type vocabulary every Surge kernel is written in.
///
/// A kernel is a template over a *lane set* `L`: `L::F` is a float vector, `L::I` an int32
/// vector, `L::M` a lane mask, `L::width` the lane count. Two lane sets exist:
///  - `ScalarLanes`: one lane, plain `float`/`int32_t`/`bool`; always built.
///  - `WideLanes`: xsimd 8.1 batches of the arch the compiler targets (`-march`); built
///    when `SURGE_SIMD` is on.
/// `DefaultLanes` is what the engine runs. Because kernels use only lane-wise IEEE
/// operations (no FMA, exact sqrt and divide, `-ffp-contract=off`), the two
/// instantiations give the same bits for the same per-lane inputs.
///
/// Only this header touches xsimd, so kernels stay readable and version-proof (xsimd renames
/// several functions after 8.1).

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#if SURGE_SIMD
#include <xsimd/xsimd.hpp>
#if defined(__AVX512F__) || defined(__AVX2__)
#include <immintrin.h>
#endif
#endif

namespace surge::simd {

/// Alignment of every SoA array (bytes): one cache line, enough for AVX-512 loads.
inline constexpr std::size_t kAlignment = 64;
/// Arrays are padded to a multiple of this many elements so full-width loads past the
/// last element stay inside the allocation.
inline constexpr std::size_t kPadElements = 16;

/// One-lane twin of the wide types: the scalar path of every kernel.
struct ScalarLanes {
  using F = float;
  using I = std::int32_t;
  using M = bool;
  static constexpr std::size_t width = 1;

  static F loadAligned(const float* p) { return *p; }
  static F loadUnaligned(const float* p) { return *p; }
  static I loadAligned(const std::int32_t* p) { return *p; }
  static I loadUnaligned(const std::int32_t* p) { return *p; }
  static void storeAligned(float* p, F v) { *p = v; }
  static void storeUnaligned(float* p, F v) { *p = v; }
  static void storeAligned(std::int32_t* p, I v) { *p = v; }
  static void storeUnaligned(std::int32_t* p, I v) { *p = v; }
  static F splat(float v) { return v; }
  static I splatInt(std::int32_t v) { return v; }
  /// Lane indices 0..width-1 (here: 0).
  static I laneIndex() { return 0; }
  static F gather(const float* base, I index) { return base[index]; }
  /// base[index] = v where m; the indices of the lanes m selects must differ.
  static void scatter(float* base, I index, F v, M m) {
    if (m) base[index] = v;
  }
  static I gather(const std::int32_t* base, I index) { return base[index]; }
  static F select(M m, F a, F b) { return m ? a : b; }
  static I select(M m, I a, I b) { return m ? a : b; }
  static F sqrt(F v) { return std::sqrt(v); }
  static F min(F a, F b) { return a < b ? a : b; }
  static F max(F a, F b) { return a > b ? a : b; }
  static F floor(F v) { return std::floor(v); }
  /// Truncates toward zero, like a C cast; callers clamp the range first.
  static I toInt(F v) { return static_cast<std::int32_t>(v); }
  static M lessThan(I a, I b) { return a < b; }
  /// True where none of `bits` is set in v.
  static M noBitsSet(I v, std::int32_t bits) { return (v & bits) == 0; }
  /// Bit k set when lane k is true.
  static std::uint32_t bits(M m) { return m ? 1u : 0u; }
  /// The inverse of bits: lane k is true when bit k is set (higher bits are ignored).
  static M fromBits(std::uint32_t laneBits) { return (laneBits & 1u) != 0; }
  /// Writes lanes [0, count) of v to dst[0, count), nothing past them (count <= width).
  static void storeFirst(std::int32_t* dst, std::size_t count, I v) {
    if (count != 0) *dst = v;
  }
  /// Writes the lanes selected by m to dst[0 ..) in lane order; returns how many. May
  /// write up to `width` elements (callers keep that much slack).
  static std::size_t compressStore(float* dst, M m, F v) {
    *dst = v;  // Branch-free: always write, advance only when selected.
    return m ? 1 : 0;
  }
  static std::size_t compressStore(std::int32_t* dst, M m, I v) {
    *dst = v;
    return m ? 1 : 0;
  }
  /// Lane k takes lane perm[k] of lo when perm[k] < width, else lane perm[k] - width of hi.
  static F permuteTwo(F lo, F hi, I perm) { return perm == 0 ? lo : hi; }
  static I permuteTwo(I lo, I hi, I perm) { return perm == 0 ? lo : hi; }
  /// From an array of (x, y) pairs: x = pairs[2 index], y = pairs[2 index + 1] per lane.
  static void gatherPairs(const float* pairs, I index, F& x, F& y) {
    x = pairs[2 * static_cast<std::size_t>(index)], y = pairs[2 * static_cast<std::size_t>(index) + 1];
  }
  /// Lane by lane, in lane order: pair a[k] += (ax, ay), then pair b[k] -= (bx, by).
  static void applyPairImpulses(float* pairs, const std::uint32_t* a, const std::uint32_t* b, F ax, F ay, F bx, F by) {
    pairs[2 * std::size_t{*a}] += ax, pairs[2 * std::size_t{*a} + 1] += ay;
    pairs[2 * std::size_t{*b}] -= bx, pairs[2 * std::size_t{*b} + 1] -= by;
  }
};

#if SURGE_SIMD
/// xsimd 8.1 batches for the compiled arch (AVX-512 with -march=native on this machine kind).
struct WideLanes {
  using Arch = xsimd::default_arch;
  using F = xsimd::batch<float, Arch>;
  using I = xsimd::batch<std::int32_t, Arch>;
  using M = xsimd::batch_bool<float, Arch>;
  static constexpr std::size_t width = F::size;

  static F loadAligned(const float* p) { return F::load_aligned(p); }
  static F loadUnaligned(const float* p) { return F::load_unaligned(p); }
  static I loadAligned(const std::int32_t* p) { return I::load_aligned(p); }
  static I loadUnaligned(const std::int32_t* p) { return I::load_unaligned(p); }
  static void storeAligned(float* p, F v) { v.store_aligned(p); }
  static void storeUnaligned(float* p, F v) { v.store_unaligned(p); }
  static void storeAligned(std::int32_t* p, I v) { v.store_aligned(p); }
  static void storeUnaligned(std::int32_t* p, I v) { v.store_unaligned(p); }
  static F splat(float v) { return F(v); }
  static I splatInt(std::int32_t v) { return I(v); }
  static I laneIndex() {
    alignas(kAlignment) std::int32_t lanes[width];
    for (std::size_t k = 0; k < width; ++k) lanes[k] = static_cast<std::int32_t>(k);
    return I::load_aligned(lanes);
  }
  /// Native hardware gather: xsimd 8.1's batch::gather inserts lane by lane on AVX-512.
  static F gather(const float* base, I index) {
#if defined(__AVX512F__)
    // Masked form with a zero source: gcc 12's unmasked intrinsic reads an uninitialised one.
    return F(_mm512_mask_i32gather_ps(_mm512_setzero_ps(), 0xFFFF, index, base, 4));
#elif defined(__AVX2__)
    return F(_mm256_i32gather_ps(base, index, 4));
#else
    alignas(kAlignment) std::int32_t idx[width];
    alignas(kAlignment) float out[width];
    index.store_aligned(idx);
    for (std::size_t k = 0; k < width; ++k) out[k] = base[idx[k]];
    return F::load_aligned(out);
#endif
  }
  /// base[index] = v in the lanes m selects, whose indices must differ.
  static void scatter(float* base, I index, F v, M m) {
#if defined(__AVX512F__)
    _mm512_mask_i32scatter_ps(base, static_cast<__mmask16>(m), index, v, 4);
#else
    alignas(kAlignment) std::int32_t idx[width];
    alignas(kAlignment) float values[width];
    index.store_aligned(idx);
    v.store_aligned(values);
    const std::uint32_t selected = bits(m);
    for (std::size_t k = 0; k < width; ++k)
      if ((selected >> k) & 1u) base[idx[k]] = values[k];
#endif
  }
  static I gather(const std::int32_t* base, I index) {
#if defined(__AVX512F__)
    return I(_mm512_mask_i32gather_epi32(_mm512_setzero_si512(), 0xFFFF, index, base, 4));
#elif defined(__AVX2__)
    return I(_mm256_i32gather_epi32(base, index, 4));
#else
    alignas(kAlignment) std::int32_t idx[width];
    alignas(kAlignment) std::int32_t out[width];
    index.store_aligned(idx);
    for (std::size_t k = 0; k < width; ++k) out[k] = base[idx[k]];
    return I::load_aligned(out);
#endif
  }
  static F select(M m, F a, F b) { return xsimd::select(m, a, b); }
  static I select(M m, I a, I b) { return xsimd::select(xsimd::bool_cast(m), a, b); }
  static F sqrt(F v) { return xsimd::sqrt(v); }
  static F min(F a, F b) { return xsimd::min(a, b); }
  static F max(F a, F b) { return xsimd::max(a, b); }
  static F floor(F v) { return xsimd::floor(v); }
  static I toInt(F v) { return xsimd::batch_cast<std::int32_t>(v); }
  static M lessThan(I a, I b) { return xsimd::bool_cast(a < b); }
  static M noBitsSet(I v, std::int32_t bits) { return xsimd::bool_cast((v & I(bits)) == I(0)); }
  static std::uint32_t bits(M m) {
#if defined(__AVX512F__)
    return static_cast<std::uint32_t>(static_cast<__mmask16>(m));
#elif defined(__AVX__)
    return static_cast<std::uint32_t>(_mm256_movemask_ps(m));
#else
    std::uint32_t result = 0;
    for (std::size_t k = 0; k < width; ++k) result |= (m.get(k) ? 1u : 0u) << k;
    return result;
#endif
  }
  /// The inverse of bits: lane k is true when bit k is set (higher bits are ignored).
  static M fromBits(std::uint32_t laneBits) {
#if defined(__AVX512F__)
    return M(static_cast<__mmask16>(laneBits));
#else
    const I laneBit = I(1) << laneIndex();
    return xsimd::bool_cast((I(static_cast<std::int32_t>(laneBits)) & laneBit) != I(0));
#endif
  }
  /// Writes lanes [0, count) of v to dst[0, count), nothing past them (count <= width).
  static void storeFirst(std::int32_t* dst, std::size_t count, I v) {
#if defined(__AVX512F__)
    _mm512_mask_storeu_epi32(dst, static_cast<__mmask16>((1u << count) - 1u), v);
#else
    alignas(kAlignment) std::int32_t lanes[width];
    v.store_aligned(lanes);
    // The bound in the loop tells gcc what the contract does (count <= width).
    for (std::size_t k = 0; k < count && k < width; ++k) dst[k] = lanes[k];
#endif
  }
  /// Writes the lanes selected by m to dst[0 ..) in lane order; returns how many. Writes a
  /// full `width` elements (callers keep that much slack): compressing in a register and
  /// storing whole is far faster than a masked compress to memory on AVX-512 (Zen 4).
  static std::size_t compressStore(float* dst, M m, F v) {
#if defined(__AVX512F__)
    const __mmask16 k = static_cast<__mmask16>(m);
    _mm512_storeu_ps(dst, _mm512_maskz_compress_ps(k, v));
    return static_cast<std::size_t>(__builtin_popcount(k));
#else
    return compressStoreGeneric(dst, m, v);
#endif
  }
  static std::size_t compressStore(std::int32_t* dst, M m, I v) {
#if defined(__AVX512F__)
    const __mmask16 k = static_cast<__mmask16>(m);
    _mm512_storeu_si512(dst, _mm512_maskz_compress_epi32(k, v));
    return static_cast<std::size_t>(__builtin_popcount(k));
#else
    return compressStoreGeneric(dst, m, v);
#endif
  }
  /// Lane k takes lane perm[k] of lo when perm[k] < width, else lane perm[k] - width of hi.
  static F permuteTwo(F lo, F hi, I perm) {
#if defined(__AVX512F__)
    return F(_mm512_permutex2var_ps(lo, perm, hi));
#else
    return permuteTwoGeneric<float>(lo, hi, perm);
#endif
  }
  static I permuteTwo(I lo, I hi, I perm) {
#if defined(__AVX512F__)
    return I(_mm512_permutex2var_epi32(lo, perm, hi));
#else
    return permuteTwoGeneric<std::int32_t>(lo, hi, perm);
#endif
  }
  /// From an array of (x, y) pairs: x = pairs[2 index], y = pairs[2 index + 1] per lane.
  /// On AVX-512 one 8-byte gather per lane (half the elements of two 4-byte gathers),
  /// then a split of the pairs.
  static void gatherPairs(const float* pairs, I index, F& x, F& y) {
#if defined(__AVX512F__)
    // The x of every pair (even sources of low and high), then every y (odd sources).
    static constexpr auto kSplit = [] {
      std::array<std::int32_t, 2 * width> split{};
      for (std::size_t k = 0; k < split.size(); ++k) split[k] = static_cast<std::int32_t>(2 * (k % width) + k / width);
      return split;
    }();
    const __m512i whole = index;
    const __m512 low = _mm512_castsi512_ps(_mm512_i32gather_epi64(_mm512_castsi512_si256(whole), pairs, 8));
    const __m512 high = _mm512_castsi512_ps(_mm512_i32gather_epi64(_mm512_extracti64x4_epi64(whole, 1), pairs, 8));
    x = F(_mm512_permutex2var_ps(low, _mm512_loadu_si512(kSplit.data()), high));
    y = F(_mm512_permutex2var_ps(low, _mm512_loadu_si512(kSplit.data() + width), high));
#else
    alignas(kAlignment) std::int32_t idx[width];
    alignas(kAlignment) float xs[width], ys[width];
    index.store_aligned(idx);
    for (std::size_t k = 0; k < width; ++k) {
      xs[k] = pairs[2 * static_cast<std::size_t>(idx[k])], ys[k] = pairs[2 * static_cast<std::size_t>(idx[k]) + 1];
    }
    x = F::load_aligned(xs), y = F::load_aligned(ys);
#endif
  }
  /// Lane by lane, in lane order: pair a[k] += (ax, ay), then pair b[k] -= (bx, by). On
  /// AVX-512 and AVX2 each update is one 8-byte load, add and store, its operand taken from a
  /// register (a round trip through memory would wait for the vector store to land).
  static void applyPairImpulses(float* pairs, const std::uint32_t* a, const std::uint32_t* b, F ax, F ay, F bx, F by) {
#if defined(__AVX512F__) || defined(__AVX2__)
    const PairRegisters toA = interleavePairs(ax, ay), toB = interleavePairs(bx, by);
    // Unrolled, every pairOfLane folds to one extract (or none) and a shuffle.
#pragma GCC unroll width
    for (std::size_t k = 0; k < width; ++k) {
      float* pairA = pairs + 2 * std::size_t{a[k]};
      const __m128 storedA = _mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(pairA)));
      _mm_store_sd(reinterpret_cast<double*>(pairA), _mm_castps_pd(_mm_add_ps(storedA, pairOfLane(toA, k))));
      float* pairB = pairs + 2 * std::size_t{b[k]};
      const __m128 storedB = _mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(pairB)));
      _mm_store_sd(reinterpret_cast<double*>(pairB), _mm_castps_pd(_mm_sub_ps(storedB, pairOfLane(toB, k))));
    }
#else
    alignas(kAlignment) float values[4][width];
    ax.store_aligned(values[0]), ay.store_aligned(values[1]), bx.store_aligned(values[2]), by.store_aligned(values[3]);
    for (std::size_t k = 0; k < width; ++k) {
      pairs[2 * std::size_t{a[k]}] += values[0][k], pairs[2 * std::size_t{a[k]} + 1] += values[1][k];
      pairs[2 * std::size_t{b[k]}] -= values[2][k], pairs[2 * std::size_t{b[k]} + 1] -= values[3][k];
    }
#endif
  }

 private:
#if defined(__AVX512F__) || defined(__AVX2__)
#if defined(__AVX512F__)
  using PairRegister = __m512;
#else
  using PairRegister = __m256;
#endif
  /// (x, y) pairs one register holds, so the `width` lanes of x and y fill two registers of
  /// pairs. The AVX-512 and AVX2 paths (here and the intrinsics above) take F to be one whole
  /// register: 16 lanes on AVX-512, 8 on AVX2; any other width fails to compile here.
  static constexpr std::size_t kPairsPerRegister = sizeof(PairRegister) / (2 * sizeof(float));
  static_assert(width == 2 * kPairsPerRegister, "WideLanes: F must be one AVX-512 or AVX2 register");
  struct PairRegisters {
    PairRegister half[2];  ///< Lanes [0, width / 2) in half[0], the rest in half[1].
  };

  /// (x[k], y[k]) for every lane k, in lane order: x0 y0 x1 y1 ...
  static PairRegisters interleavePairs(F x, F y) {
#if defined(__AVX512F__)
    // Source k of permutex2var is lane k of x for k < width, lane k - width of y above.
    static constexpr auto kIndex = [] {
      std::array<std::int32_t, 2 * width> index{};
      for (std::size_t j = 0; j < index.size(); ++j) index[j] = static_cast<std::int32_t>(j / 2 + (j % 2) * width);
      return index;
    }();
    return {{_mm512_permutex2var_ps(x, _mm512_loadu_si512(kIndex.data()), y),
             _mm512_permutex2var_ps(x, _mm512_loadu_si512(kIndex.data() + width), y)}};
#else
    // The unpacks interleave within each 128-bit lane: pairs (0 1 | 4 5) and (2 3 | 6 7).
    const __m256 low = _mm256_unpacklo_ps(x, y), high = _mm256_unpackhi_ps(x, y);
    return {{_mm256_permute2f128_ps(low, high, 0x20), _mm256_permute2f128_ps(low, high, 0x31)}};
#endif
  }

  /// Pair k (x, y) in the low half of an xmm.
  static __m128 pairOfLane(const PairRegisters& pairs, std::size_t k) {
    const PairRegister half = pairs.half[k / kPairsPerRegister];
    __m128 quarter;
    // The extracts take their 128-bit lane as an immediate; in the unrolled loop this folds.
#if defined(__AVX512F__)
    // The zero-masked form with a full mask is the same extract; gcc 12's plain
    // _mm512_extractf32x4_ps trips -Wuninitialized inside its own header.
    switch ((k % kPairsPerRegister) / 2) {
      case 0:
        quarter = _mm512_maskz_extractf32x4_ps(0xF, half, 0);
        break;
      case 1:
        quarter = _mm512_maskz_extractf32x4_ps(0xF, half, 1);
        break;
      case 2:
        quarter = _mm512_maskz_extractf32x4_ps(0xF, half, 2);
        break;
      default:
        quarter = _mm512_maskz_extractf32x4_ps(0xF, half, 3);
        break;
    }
#else
    quarter = (k % kPairsPerRegister) / 2 == 0 ? _mm256_castps256_ps128(half) : _mm256_extractf128_ps(half, 1);
#endif
    return (k & 1) ? _mm_movehl_ps(quarter, quarter) : quarter;
  }
#endif
  template <class T, class V>
  static V permuteTwoGeneric(V lo, V hi, I perm) {
    alignas(kAlignment) T both[2 * width];
    alignas(kAlignment) std::int32_t index[width];
    alignas(kAlignment) T out[width];
    lo.store_aligned(both), hi.store_aligned(both + width), perm.store_aligned(index);
    for (std::size_t k = 0; k < width; ++k) out[k] = both[index[k]];
    return V::load_aligned(out);
  }
  template <class T, class V>
  static std::size_t compressStoreGeneric(T* dst, M m, V v) {
    alignas(kAlignment) T lanes[width];
    v.store_aligned(lanes);
    std::size_t n = 0;
    for (std::uint32_t bitsLeft = bits(m); bitsLeft != 0; bitsLeft &= bitsLeft - 1)
      dst[n++] = lanes[__builtin_ctz(bitsLeft)];
    return n;
  }
};
using DefaultLanes = WideLanes;
#else
using DefaultLanes = ScalarLanes;
#endif

/// True when the engine runs the xsimd instantiation.
inline constexpr bool kSimdEnabled = SURGE_SIMD != 0;

}  // namespace surge::simd
