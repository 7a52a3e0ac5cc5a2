#include "pressure.h"

#include <algorithm>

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

template <class Lanes>
void solvePressureAndDamping(const ContactBuffer& contacts, const float* pressure, float* vx, float* vy,
                             const ContactSolveParams& p) {
  using F = typename Lanes::F;
  using I = typename Lanes::I;
  constexpr std::size_t W = Lanes::width;
  const std::size_t n = contacts.size();
  const std::uint32_t* ia = contacts.a.data();
  const std::uint32_t* ib = contacts.b.data();
  const float* w = contacts.weight.data();
  const float* nx = contacts.normalX.data();
  const float* ny = contacts.normalY.data();

  // Pressure impulses depend only on this substep's pressures: compute them wide, then
  // apply them in one fixed order (the same for every build and thread count).
  alignas(simd::kAlignment) float fx[W], fy[W];
  const F scale = Lanes::splat(p.velocityPerPressure);
  std::size_t c = 0;
  for (; c + W <= n; c += W) {
    const I a = Lanes::loadAligned(reinterpret_cast<const std::int32_t*>(ia + c));
    const I b = Lanes::loadAligned(reinterpret_cast<const std::int32_t*>(ib + c));
    const F h = Lanes::gather(pressure, a) + Lanes::gather(pressure, b);
    const F f = scale * Lanes::loadAligned(w + c) * h;
    Lanes::storeAligned(fx, f * Lanes::loadAligned(nx + c));
    Lanes::storeAligned(fy, f * Lanes::loadAligned(ny + c));
    for (std::size_t k = 0; k < W; ++k) {
      vx[ia[c + k]] -= fx[k], vy[ia[c + k]] -= fy[k];
      vx[ib[c + k]] += fx[k], vy[ib[c + k]] += fy[k];
    }
  }
  for (; c < n; ++c) {
    const float f = p.velocityPerPressure * w[c] * (pressure[ia[c]] + pressure[ib[c]]);
    const float ffx = f * nx[c], ffy = f * ny[c];
    vx[ia[c]] -= ffx, vy[ia[c]] -= ffy;
    vx[ib[c]] += ffx, vy[ib[c]] += ffy;
  }

  // Damping of approaching pairs, in place (Gauss-Seidel).
  forEachContactInterleaved(n, [&](std::size_t k) {
    const std::uint32_t a = ia[k], b = ib[k];
    const float vn = (vx[b] - vx[a]) * nx[k] + (vy[b] - vy[a]) * ny[k];
    if (vn < 0.0f) {
      const float damping = std::max(p.linearDamping * w[k], std::min(-p.quadraticDamping * vn, 0.5f));
      const float fdx = damping * vn * nx[k], fdy = damping * vn * ny[k];
      vx[a] += fdx, vy[a] += fdy;
      vx[b] -= fdx, vy[b] -= fdy;
    }
  });
}

template void computePressureField<simd::ScalarLanes>(std::size_t, std::size_t, const float*, float*, float*, float*,
                                                      const PressureFieldParams&);
template void solvePressureAndDamping<simd::ScalarLanes>(const ContactBuffer&, const float*, float*, float*,
                                                         const ContactSolveParams&);
#if SURGE_SIMD
template void computePressureField<simd::WideLanes>(std::size_t, std::size_t, const float*, float*, float*, float*,
                                                    const PressureFieldParams&);
template void solvePressureAndDamping<simd::WideLanes>(const ContactBuffer&, const float*, float*, float*,
                                                       const ContactSolveParams&);
#endif

}  // namespace surge::detail
