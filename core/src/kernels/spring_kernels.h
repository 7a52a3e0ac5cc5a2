#pragma once
// The springs' solve (pairs_triads.h, solveSprings) over a lane set, wave by wave
// (link_waves.h): the spring pairs in wave order (`order`, pair indices; the pairs keep
// their creation order, which the barrier stage reads), a vector of a wave's pairs at a time,
// gathered, computed lane by lane with the serial solve's operations and scattered. The
// pairs of a wave share no particle, so every width gives the serial solve's bits.

#include <cstddef>
#include <cstdint>
#include <span>

#include "../pairs_triads.h"
#include "surge/simd/wide.h"

namespace surge::detail {

template <class Lanes>
void solveSpringWavesOf(const ParticlePairs& pairs, std::span<const std::uint32_t> order,
                        std::span<const std::uint32_t> waveEnds, const float* x, const float* y, float* vx, float* vy,
                        float dt, float springStrength) {
  using F = typename Lanes::F;
  using I = typename Lanes::I;
  using M = typename Lanes::M;
  constexpr std::size_t W = Lanes::width;
  if (!(dt > 0.0f)) return;
  const F step = Lanes::splat(dt), zero = Lanes::splat(0.0f), one = Lanes::splat(1.0f);
  const F perTime = Lanes::splat(springStrength / dt), halfWay = Lanes::splat(0.5f / dt);
  const I lane = Lanes::laneIndex();
  const auto* pairIndex = reinterpret_cast<const std::int32_t*>(order.data());
  const auto* ia = reinterpret_cast<const std::int32_t*>(pairs.a.data());
  const auto* ib = reinterpret_cast<const std::int32_t*>(pairs.b.data());
  std::size_t begin = 0;
  for (const std::uint32_t end : waveEnds) {
    for (std::size_t i = begin; i < end; i += W) {
      // Lanes past the wave's end take no part and gather the first lane's pair: a spring of
      // this wave, so the elastic triads, which may run beside on another task, never see
      // its particles read.
      const M inWave = Lanes::lessThan(lane, Lanes::splatInt(static_cast<std::int32_t>(end - i)));
      const I k = Lanes::select(inWave, Lanes::loadUnaligned(pairIndex + i), Lanes::splatInt(pairIndex[i]));
      const I a = Lanes::gather(ia, k), b = Lanes::gather(ib, k);
      const F vax = Lanes::gather(vx, a), vay = Lanes::gather(vy, a);
      const F vbx = Lanes::gather(vx, b), vby = Lanes::gather(vy, b);
      const F pax = Lanes::gather(x, a) + step * vax, pay = Lanes::gather(y, a) + step * vay;
      const F pbx = Lanes::gather(x, b) + step * vbx, pby = Lanes::gather(y, b) + step * vby;
      const F dx = pbx - pax, dy = pby - pay;
      const F r1 = Lanes::sqrt(dx * dx + dy * dy);
      const M active = inWave & (r1 > zero);  // Coincident: no direction to push along.
      // Unit direction first, so a tiny r1 cannot overflow (restLength - r1) / r1.
      const F inverseR = one / Lanes::select(active, r1, one);
      // The pair's length error becomes (1 - 2 strength) of what it was: at most 0.5.
      const F wanted = perTime * Lanes::gather(pairs.strength.data(), k);
      const F stiffness = Lanes::select(halfWay < wanted, halfWay, wanted);  // std::min's choice.
      const F magnitude = stiffness * (Lanes::gather(pairs.restLength.data(), k) - r1);
      const F fx = magnitude * (dx * inverseR), fy = magnitude * (dy * inverseR);
      Lanes::scatter(vx, a, vax - fx, active);
      Lanes::scatter(vy, a, vay - fy, active);
      Lanes::scatter(vx, b, vbx + fx, active);
      Lanes::scatter(vy, b, vby + fy, active);
    }
    begin = end;
  }
}

}  // namespace surge::detail
