#pragma once
// The pressure and damping kernels of pressure.h, defined over a lane set: included by the
// translation units that instantiate them (kernels/kernel_table_of.h, the kernel tests).

#include <algorithm>

#include "../pressure.h"
#include "surge/particle_flags.h"
#include "surge/simd/prefetch.h"
#include "surge/simd/wide.h"

namespace surge::detail {

template <class Lanes>
void computePressureField(std::size_t begin, std::size_t end, const float* weight, float* pressure, float* vx,
                          float* vy, const PressureFieldParams& p) {
  using F = typename Lanes::F;
  const F gx = Lanes::splat(p.gravityVelocityX), gy = Lanes::splat(p.gravityVelocityY);
  const F perWeight = Lanes::splat(p.pressurePerWeight), maxPressure = Lanes::splat(p.maxPressure);
  const F minWeight = Lanes::splat(p.minWeight), zero = Lanes::splat(0.0f);
  const auto* flags = reinterpret_cast<const std::int32_t*>(p.flags);
  const auto noPressure = static_cast<std::int32_t>(p.noPressureFlags);
  const auto withStatic = static_cast<std::int32_t>(p.staticPressureFlag);
  std::size_t i = begin;
  for (; i + Lanes::width <= end; i += Lanes::width) {
    Lanes::storeUnaligned(vx + i, Lanes::loadUnaligned(vx + i) + gx);
    Lanes::storeUnaligned(vy + i, Lanes::loadUnaligned(vy + i) + gy);
    const F excess = Lanes::max(Lanes::loadUnaligned(weight + i) - minWeight, zero);
    F h = Lanes::min(perWeight * excess, maxPressure);
    if (flags != nullptr) {
      const auto f = Lanes::loadUnaligned(flags + i);
      if (noPressure != 0) h = Lanes::select(Lanes::noBitsSet(f, noPressure), h, zero);
      if (withStatic != 0) {
        h = Lanes::select(Lanes::noBitsSet(f, withStatic), h, h + Lanes::loadUnaligned(p.staticPressure + i));
      }
    }
    Lanes::storeUnaligned(pressure + i, h);
  }
  for (; i < end; ++i) {
    vx[i] += p.gravityVelocityX;
    vy[i] += p.gravityVelocityY;
    float h = std::min(p.pressurePerWeight * std::max(weight[i] - p.minWeight, 0.0f), p.maxPressure);
    if (flags != nullptr && (flags[i] & noPressure)) h = 0.0f;
    if (flags != nullptr && (flags[i] & withStatic)) h += p.staticPressure[i];
    pressure[i] = h;
  }
}

namespace pressure_kernels {

// Impulses of one batch: v_a += (fxA, fyA), v_b -= (fxB, fyB), applied in slot order.
struct BatchImpulses {
  alignas(simd::kAlignment) float fxA[kSolveBatch], fyA[kSolveBatch];
  alignas(simd::kAlignment) float fxB[kSolveBatch], fyB[kSolveBatch];
};

// Scales a batch's impulses by the shares of its wall bits (contact_buffer.h), as the
// wide path does in registers (see addImpulses).
inline void shareBatch(std::uint32_t wallBits, BatchImpulses& f) {
  for (std::size_t k = 0; k < kSolveBatch; ++k) {
    const WallShares share = wallSharesOf(wallBits >> k);
    f.fxA[k] *= share.a, f.fyA[k] *= share.a, f.fxB[k] *= share.b, f.fyB[k] *= share.b;
  }
}

inline void applyBatch(const std::uint32_t* ia, const std::uint32_t* ib, const BatchImpulses& f, float* velocity) {
  for (std::size_t k = 0; k < kSolveBatch; ++k) {
    const std::size_t a = ia[k], b = ib[k];
    velocity[2 * a] += f.fxA[k], velocity[2 * a + 1] += f.fyA[k];
    velocity[2 * b] -= f.fxB[k], velocity[2 * b + 1] -= f.fyB[k];
  }
}

// Computes one vector of pair impulses (magnitude along the normal) and applies them when
// the vector is a whole batch; narrower lanes keep them in `batch` until the whole batch
// is computed (a batch's impulses all come from the velocities as the batch starts; the
// caller then calls applyBatch). With wall particles in the scene a pair's exchange is
// shared by inverse mass: a wall particle (inverse mass 0) takes none and its partner all
// of it (2f), as a particle against a static body in LiquidFun's body contacts; equal
// masses take f each, LiquidFun's particle rule exactly. (The wall bits are set with the
// contacts, see finishTileContacts.)
template <class Lanes, bool kWalls>
inline void addImpulses(typename Lanes::F impulse, typename Lanes::F normalX, typename Lanes::F normalY,
                        const ContactBuffer& contacts, std::uint32_t batchWallBits, std::size_t c, std::size_t lane,
                        BatchImpulses& batch, float* velocity) {
  using F = typename Lanes::F;
  const F fx = impulse * normalX, fy = impulse * normalY;
  F fxA = fx, fyA = fy, fxB = fx, fyB = fy;
  // Most batches hold no wall particle: their shares are all 1, which changes no bit.
  // Narrower lanes leave the shares to shareBatch, which keeps this lane loop branch-free.
  if (Lanes::width == kSolveBatch && kWalls && batchWallBits != 0) {
    // Shares from the batch's wall bits (contact_buffer.h). Padding has zero weight and
    // normal, so its impulse is zero whatever share it gets.
    const std::uint32_t bits = batchWallBits >> lane;
    const auto wallA = Lanes::fromBits(bits), wallB = Lanes::fromBits(bits >> kSolveBatch);
    const F one = Lanes::splat(1.0f), two = Lanes::splat(2.0f), zero = Lanes::splat(0.0f);
    const F shareA = Lanes::select(wallA, zero, Lanes::select(wallB, two, one));
    const F shareB = Lanes::select(wallB, zero, Lanes::select(wallA, two, one));
    fxA = shareA * fx, fyA = shareA * fy, fxB = shareB * fx, fyB = shareB * fy;
  }
  if constexpr (Lanes::width == kSolveBatch) {
    (void)lane, (void)batch;
    Lanes::applyPairImpulses(velocity, contacts.a.data() + c, contacts.b.data() + c, fxA, fyA, fxB, fyB);
  } else {
    (void)velocity;
    Lanes::storeAligned(batch.fxA + lane, fxA), Lanes::storeAligned(batch.fyA + lane, fyA);
    Lanes::storeAligned(batch.fxB + lane, fxB), Lanes::storeAligned(batch.fyB + lane, fyB);
  }
}

// How far ahead the solve's first pass prefetches the contact arrays, in cache lines
// (bench/README.md gives the distances tried).
inline constexpr std::size_t kReadPrefetch = 16 * simd::kPerCacheLine<float>;

template <class Lanes, bool kWalls>
void solveTyped(const ContactBuffer& contacts, const float* pressure, float* velocity, const ContactSolveParams& p,
                AlignedArray<float>& magnitudes) {
  using F = typename Lanes::F;
  using I = typename Lanes::I;
  constexpr std::size_t W = Lanes::width;
  static_assert(kSolveBatch % W == 0, "a solve batch must hold whole vectors");
  const std::size_t n = contacts.size();  // A multiple of kSolveBatch.
  const std::uint32_t* ia = contacts.a.data();
  const std::uint32_t* ib = contacts.b.data();
  const float* w = contacts.weight.data();
  const float* nx = contacts.normalX.data();
  const float* ny = contacts.normalY.data();
  BatchImpulses batch;

  // Pressure: impulses depend only on this substep's pressures. v_a -= f, v_b += f with
  // f = dt / (density D) * w * (h_a + h_b) * n, applied as v_a += (-f). All magnitudes are
  // computed first, then applied, so no gather waits behind the stores of the batch before.
  magnitudes.resize(n);
  float* magnitude = magnitudes.data();
  const F scale = Lanes::splat(-p.velocityPerPressure);
  for (std::size_t c = 0; c < n; c += W) {
    if (c % simd::kPerCacheLine<float> == 0) {
      // The first pass over this tile's contacts brings in all the arrays the two sweeps
      // below read, so those find them in cache.
      const std::size_t ahead = c + kReadPrefetch;
      simd::prefetchForRead(ia, ahead), simd::prefetchForRead(ib, ahead), simd::prefetchForRead(w, ahead);
      simd::prefetchForRead(nx, ahead), simd::prefetchForRead(ny, ahead);
    }
    const I a = Lanes::loadAligned(reinterpret_cast<const std::int32_t*>(ia + c));
    const I b = Lanes::loadAligned(reinterpret_cast<const std::int32_t*>(ib + c));
    Lanes::storeAligned(magnitude + c,
                        scale * Lanes::loadAligned(w + c) * (Lanes::gather(pressure, a) + Lanes::gather(pressure, b)));
  }
  for (std::size_t base = 0; base < n; base += kSolveBatch) {
    const std::uint32_t wallBits = kWalls ? contacts.wallBits[base / kSolveBatch] : 0;
    for (std::size_t lane = 0; lane < kSolveBatch; lane += W) {
      const std::size_t c = base + lane;
      addImpulses<Lanes, kWalls>(Lanes::loadAligned(magnitude + c), Lanes::loadAligned(nx + c),
                                 Lanes::loadAligned(ny + c), contacts, wallBits, c, lane, batch, velocity);
    }
    if constexpr (W < kSolveBatch) {
      if (kWalls && wallBits != 0) shareBatch(wallBits, batch);
      applyBatch(ia + base, ib + base, batch, velocity);
    }
  }

  // Damping of approaching pairs (vn < 0), from the velocities as they are when the batch
  // starts: f = max(dampingStrength w, min(-vn / v_c, 0.5)) vn n, v_a += f, v_b -= f.
  const F linear = Lanes::splat(p.linearDamping), quadratic = Lanes::splat(-p.quadraticDamping);
  const F half = Lanes::splat(0.5f), zero = Lanes::splat(0.0f);
  for (std::size_t base = 0; base < n; base += kSolveBatch) {
    const std::uint32_t wallBits = kWalls ? contacts.wallBits[base / kSolveBatch] : 0;
    for (std::size_t lane = 0; lane < kSolveBatch; lane += W) {
      const std::size_t c = base + lane;
      const I a = Lanes::loadAligned(reinterpret_cast<const std::int32_t*>(ia + c));
      const I b = Lanes::loadAligned(reinterpret_cast<const std::int32_t*>(ib + c));
      F vxA, vyA, vxB, vyB;
      Lanes::gatherPairs(velocity, a, vxA, vyA);
      Lanes::gatherPairs(velocity, b, vxB, vyB);
      const F normalX = Lanes::loadAligned(nx + c), normalY = Lanes::loadAligned(ny + c);
      const F vn = (vxB - vxA) * normalX + (vyB - vyA) * normalY;
      const F damping = Lanes::max(linear * Lanes::loadAligned(w + c), Lanes::min(quadratic * vn, half));
      const F impulse = Lanes::select(vn < zero, damping * vn, zero);
      addImpulses<Lanes, kWalls>(impulse, normalX, normalY, contacts, wallBits, c, lane, batch, velocity);
    }
    if constexpr (W < kSolveBatch) {
      if (kWalls && wallBits != 0) shareBatch(wallBits, batch);
      applyBatch(ia + base, ib + base, batch, velocity);
    }
  }
}

}  // namespace pressure_kernels

template <class Lanes>
void solvePressureAndDampingPairs(const ContactBuffer& contacts, const float* pressure, float* velocityPairs,
                                  const ContactSolveParams& p, bool wallShares, AlignedArray<float>& scratch) {
  if (wallShares) {
    pressure_kernels::solveTyped<Lanes, true>(contacts, pressure, velocityPairs, p, scratch);
  } else {
    pressure_kernels::solveTyped<Lanes, false>(contacts, pressure, velocityPairs, p, scratch);
  }
}

template <class Lanes>
void solvePressureAndDamping(const ContactBuffer& contacts, const float* pressure, float* vx, float* vy,
                             const ContactSolveParams& p, bool wallShares) {
  std::size_t count = 0;
  for (std::size_t c = 0; c < contacts.size(); ++c)
    count = std::max<std::size_t>(count, std::size_t{std::max(contacts.a[c], contacts.b[c])} + 1);
  AlignedArray<float> pairs, scratch;
  pairs.resize(2 * count);
  packVelocityPairs(0, count, vx, vy, pairs.data());
  solvePressureAndDampingPairs<Lanes>(contacts, pressure, pairs.data(), p, wallShares, scratch);
  unpackVelocityPairs(0, count, pairs.data(), vx, vy);
}

}  // namespace surge::detail
