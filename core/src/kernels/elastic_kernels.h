#pragma once
// The elastic triads' solve (pairs_triads.h, solveElastic) over a lane set, wave by wave
// (link_waves.h): a vector of a wave's triads at a time, gathered, computed lane by lane
// with the serial solve's operations in its order, and scattered back. The triads of a wave
// share no particle, so the lanes' writes never meet, and the one-lane instance is the
// serial solve itself: every width gives its bits.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

#include "../pairs_triads.h"
#include "surge/particle_flags.h"
#include "surge/simd/wide.h"

namespace surge::detail {

template <class Lanes>
void solveElasticWavesOf(const ParticleTriads& triads, std::span<const std::uint32_t> waveEnds, const float* x,
                         const float* y, float* vx, float* vy, float dt, float elasticStrength) {
  using F = typename Lanes::F;
  using I = typename Lanes::I;
  using M = typename Lanes::M;
  constexpr std::size_t W = Lanes::width;
  if (!(dt > 0.0f)) return;
  const float strengthPerTime = elasticStrength / dt;
  const F step = Lanes::splat(dt), third = Lanes::splat(1.0f / 3.0f), zero = Lanes::splat(0.0f);
  const F one = Lanes::splat(1.0f), infinity = Lanes::splat(std::numeric_limits<float>::infinity());
  const F perTime = Lanes::splat(strengthPerTime), wholeWay = Lanes::splat(1.0f / dt);
  const I lane = Lanes::laneIndex(), elasticBit = Lanes::splatInt(static_cast<std::int32_t>(kElasticParticle));
  const auto* ia = reinterpret_cast<const std::int32_t*>(triads.a.data());
  const auto* ib = reinterpret_cast<const std::int32_t*>(triads.b.data());
  const auto* ic = reinterpret_cast<const std::int32_t*>(triads.c.data());
  const auto* flags = reinterpret_cast<const std::int32_t*>(triads.flags.data());
  std::size_t begin = 0;
  for (const std::uint32_t end : waveEnds) {
    for (std::size_t i = begin; i < end; i += W) {
      // Lanes past the wave's end (or the arrays', whose padding holds anything) take no part
      // and gather the first lane's particles: this wave's, so the springs, which may run
      // beside on another task, never see them read.
      const M inWave = Lanes::lessThan(lane, Lanes::splatInt(static_cast<std::int32_t>(end - i)));
      const M active = inWave & !Lanes::noBitsSet(Lanes::loadUnaligned(flags + i) & elasticBit, -1);
      const I a = Lanes::select(inWave, Lanes::loadUnaligned(ia + i), Lanes::splatInt(ia[i]));
      const I b = Lanes::select(inWave, Lanes::loadUnaligned(ib + i), Lanes::splatInt(ib[i]));
      const I c = Lanes::select(inWave, Lanes::loadUnaligned(ic + i), Lanes::splatInt(ic[i]));
      const F vax = Lanes::gather(vx, a), vay = Lanes::gather(vy, a);
      const F vbx = Lanes::gather(vx, b), vby = Lanes::gather(vy, b);
      const F vcx = Lanes::gather(vx, c), vcy = Lanes::gather(vy, c);
      F pax = Lanes::gather(x, a) + step * vax, pay = Lanes::gather(y, a) + step * vay;
      F pbx = Lanes::gather(x, b) + step * vbx, pby = Lanes::gather(y, b) + step * vby;
      F pcx = Lanes::gather(x, c) + step * vcx, pcy = Lanes::gather(y, c) + step * vcy;
      const F mx = (pax + pbx + pcx) * third, my = (pay + pby + pcy) * third;
      pax = pax - mx, pay = pay - my, pbx = pbx - mx, pby = pby - my, pcx = pcx - mx, pcy = pcy - my;
      const F oax = Lanes::loadUnaligned(triads.restAX.data() + i), oay = Lanes::loadUnaligned(triads.restAY.data() + i);
      const F obx = Lanes::loadUnaligned(triads.restBX.data() + i), oby = Lanes::loadUnaligned(triads.restBY.data() + i);
      const F ocx = Lanes::loadUnaligned(triads.restCX.data() + i), ocy = Lanes::loadUnaligned(triads.restCY.data() + i);
      const F sine = (oax * pay - oay * pax) + (obx * pby - oby * pbx) + (ocx * pcy - ocy * pcx);
      const F cosine = (oax * pax + oay * pay) + (obx * pbx + oby * pby) + (ocx * pcx + ocy * pcy);
      const F norm = Lanes::sqrt(sine * sine + cosine * cosine);
      // A collapsed (or overflowing) triangle restores the unrotated rest shape.
      const M rotates = (norm > zero) & (norm < infinity);
      const F s = Lanes::select(rotates, sine / norm, zero), co = Lanes::select(rotates, cosine / norm, one);
      // Each corner goes (strength) of the way to its target: at most 1, the whole way.
      const F wanted = perTime * Lanes::loadUnaligned(triads.strength.data() + i);
      const F k = Lanes::select(wholeWay < wanted, wholeWay, wanted);  // std::min's choice.
      Lanes::scatter(vx, a, vax + k * ((co * oax - s * oay) - pax), active);
      Lanes::scatter(vy, a, vay + k * ((s * oax + co * oay) - pay), active);
      Lanes::scatter(vx, b, vbx + k * ((co * obx - s * oby) - pbx), active);
      Lanes::scatter(vy, b, vby + k * ((s * obx + co * oby) - pby), active);
      Lanes::scatter(vx, c, vcx + k * ((co * ocx - s * ocy) - pcx), active);
      Lanes::scatter(vy, c, vcy + k * ((s * ocx + co * ocy) - pcy), active);
    }
    begin = end;
  }
}

}  // namespace surge::detail
