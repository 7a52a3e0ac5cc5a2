#include "pressure.h"

#include <algorithm>

#include "surge/particle_flags.h"
#include "surge/simd/wide.h"

namespace surge::detail {

template <class Lanes>
void computePressureField(std::size_t begin, std::size_t end, const float* weight, float* pressure, float* vx,
                          float* vy, const PressureFieldParams& p) {
  using F = typename Lanes::F;
  const F gx = Lanes::splat(p.gravityVelocityX), gy = Lanes::splat(p.gravityVelocityY);
  const F perWeight = Lanes::splat(p.pressurePerWeight), maxPressure = Lanes::splat(p.maxPressure);
  const F minWeight = Lanes::splat(p.minWeight), zero = Lanes::splat(0.0f);
  std::size_t i = begin;
  for (; i + Lanes::width <= end; i += Lanes::width) {
    Lanes::storeUnaligned(vx + i, Lanes::loadUnaligned(vx + i) + gx);
    Lanes::storeUnaligned(vy + i, Lanes::loadUnaligned(vy + i) + gy);
    const F excess = Lanes::max(Lanes::loadUnaligned(weight + i) - minWeight, zero);
    Lanes::storeUnaligned(pressure + i, Lanes::min(perWeight * excess, maxPressure));
  }
  for (; i < end; ++i) {
    vx[i] += p.gravityVelocityX;
    vy[i] += p.gravityVelocityY;
    pressure[i] = std::min(p.pressurePerWeight * std::max(weight[i] - p.minWeight, 0.0f), p.maxPressure);
  }
}

namespace {

// Impulses of one batch: v_a += (fxA, fyA), v_b -= (fxB, fyB), applied in slot order.
struct BatchImpulses {
  alignas(simd::kAlignment) float fxA[kSolveBatch], fyA[kSolveBatch];
  alignas(simd::kAlignment) float fxB[kSolveBatch], fyB[kSolveBatch];
};

inline void applyBatch(const std::uint32_t* ia, const std::uint32_t* ib, const BatchImpulses& f, float* vx, float* vy) {
  for (std::size_t k = 0; k < kSolveBatch; ++k) {
    vx[ia[k]] += f.fxA[k], vy[ia[k]] += f.fyA[k];
    vx[ib[k]] -= f.fxB[k], vy[ib[k]] -= f.fyB[k];
  }
}

// Stores one vector of pair impulses (magnitude along the normal). With wall particles in
// the scene a pair's exchange is shared by inverse mass: a wall particle (inverse mass 0)
// takes none and its partner all of it (2f), as a particle against a static body in
// LiquidFun's body contacts; equal masses take f each, LiquidFun's particle rule exactly.
// (Shares are computed with the contacts, see finishTileContacts.)
template <class Lanes, bool kWalls>
inline void storeImpulses(typename Lanes::F impulse, typename Lanes::F normalX, typename Lanes::F normalY,
                          const ContactBuffer& contacts, std::size_t c, BatchImpulses& out, std::size_t lane) {
  using F = typename Lanes::F;
  const F fx = impulse * normalX, fy = impulse * normalY;
  if constexpr (kWalls) {
    const F shareA = Lanes::loadAligned(contacts.shareA.data() + c);
    const F shareB = Lanes::loadAligned(contacts.shareB.data() + c);
    Lanes::storeAligned(out.fxA + lane, shareA * fx), Lanes::storeAligned(out.fyA + lane, shareA * fy);
    Lanes::storeAligned(out.fxB + lane, shareB * fx), Lanes::storeAligned(out.fyB + lane, shareB * fy);
  } else {
    (void)contacts, (void)c;
    Lanes::storeAligned(out.fxA + lane, fx), Lanes::storeAligned(out.fyA + lane, fy);
    Lanes::storeAligned(out.fxB + lane, fx), Lanes::storeAligned(out.fyB + lane, fy);
  }
}

template <class Lanes, bool kWalls>
void solveTyped(const ContactBuffer& contacts, const float* pressure, float* vx, float* vy,
                const ContactSolveParams& p, AlignedArray<float>& magnitudes) {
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
  BatchImpulses impulses;

  // Pressure: impulses depend only on this substep's pressures. v_a -= f, v_b += f with
  // f = dt / (density D) * w * (h_a + h_b) * n, applied as v_a += (-f). All magnitudes are
  // computed first, then applied, so no gather waits behind the stores of the batch before
  // (measured: pressure and damping together 8-14% faster on the 100k water box).
  magnitudes.resize(n);
  float* magnitude = magnitudes.data();
  const F scale = Lanes::splat(-p.velocityPerPressure);
  for (std::size_t c = 0; c < n; c += W) {
    const I a = Lanes::loadAligned(reinterpret_cast<const std::int32_t*>(ia + c));
    const I b = Lanes::loadAligned(reinterpret_cast<const std::int32_t*>(ib + c));
    Lanes::storeAligned(magnitude + c,
                        scale * Lanes::loadAligned(w + c) * (Lanes::gather(pressure, a) + Lanes::gather(pressure, b)));
  }
  for (std::size_t base = 0; base < n; base += kSolveBatch) {
    for (std::size_t lane = 0; lane < kSolveBatch; lane += W) {
      const std::size_t c = base + lane;
      storeImpulses<Lanes, kWalls>(Lanes::loadAligned(magnitude + c), Lanes::loadAligned(nx + c),
                                   Lanes::loadAligned(ny + c), contacts, c, impulses, lane);
    }
    applyBatch(ia + base, ib + base, impulses, vx, vy);
  }

  // Damping of approaching pairs (vn < 0), from the velocities as they are when the batch
  // starts: f = max(dampingStrength w, min(-vn / v_c, 0.5)) vn n, v_a += f, v_b -= f.
  const F linear = Lanes::splat(p.linearDamping), quadratic = Lanes::splat(-p.quadraticDamping);
  const F half = Lanes::splat(0.5f), zero = Lanes::splat(0.0f);
  for (std::size_t base = 0; base < n; base += kSolveBatch) {
    for (std::size_t lane = 0; lane < kSolveBatch; lane += W) {
      const std::size_t c = base + lane;
      const I a = Lanes::loadAligned(reinterpret_cast<const std::int32_t*>(ia + c));
      const I b = Lanes::loadAligned(reinterpret_cast<const std::int32_t*>(ib + c));
      const F normalX = Lanes::loadAligned(nx + c), normalY = Lanes::loadAligned(ny + c);
      const F vn = (Lanes::gather(vx, b) - Lanes::gather(vx, a)) * normalX +
                   (Lanes::gather(vy, b) - Lanes::gather(vy, a)) * normalY;
      const F damping = Lanes::max(linear * Lanes::loadAligned(w + c), Lanes::min(quadratic * vn, half));
      const F impulse = Lanes::select(vn < zero, damping * vn, zero);
      storeImpulses<Lanes, kWalls>(impulse, normalX, normalY, contacts, c, impulses, lane);
    }
    applyBatch(ia + base, ib + base, impulses, vx, vy);
  }
}

}  // namespace

template <class Lanes>
void solvePressureAndDamping(const ContactBuffer& contacts, const float* pressure, float* vx, float* vy,
                             const ContactSolveParams& p, bool wallShares, AlignedArray<float>* scratch) {
  AlignedArray<float> ownScratch;
  AlignedArray<float>& magnitudes = scratch != nullptr ? *scratch : ownScratch;
  if (wallShares) {
    solveTyped<Lanes, true>(contacts, pressure, vx, vy, p, magnitudes);
  } else {
    solveTyped<Lanes, false>(contacts, pressure, vx, vy, p, magnitudes);
  }
}

template void computePressureField<simd::ScalarLanes>(std::size_t, std::size_t, const float*, float*, float*, float*,
                                                      const PressureFieldParams&);
template void solvePressureAndDamping<simd::ScalarLanes>(const ContactBuffer&, const float*, float*, float*,
                                                         const ContactSolveParams&, bool, AlignedArray<float>*);
#if SURGE_SIMD
template void computePressureField<simd::WideLanes>(std::size_t, std::size_t, const float*, float*, float*, float*,
                                                    const PressureFieldParams&);
template void solvePressureAndDamping<simd::WideLanes>(const ContactBuffer&, const float*, float*, float*,
                                                       const ContactSolveParams&, bool, AlignedArray<float>*);
#endif

}  // namespace surge::detail
