#pragma once
// The velocity limit and move kernels of integrate.h, defined over a lane set.

#include <cmath>

#include "../integrate.h"
#include "surge/simd/wide.h"

namespace surge::detail {

template <class Lanes>
void limitVelocityAndMove(std::size_t begin, std::size_t end, float* x, float* y, float* vx, float* vy, float dt,
                          float maxSpeed) {
  using F = typename Lanes::F;
  const float maxSpeedSquared = maxSpeed * maxSpeed;
  const F limit = Lanes::splat(maxSpeedSquared), step = Lanes::splat(dt), one = Lanes::splat(1.0f);
  std::size_t i = begin;
  for (; i + Lanes::width <= end; i += Lanes::width) {
    F u = Lanes::loadUnaligned(vx + i), v = Lanes::loadUnaligned(vy + i);
    const F speedSquared = u * u + v * v;
    const auto fast = speedSquared > limit;
    const F scale = Lanes::select(fast, Lanes::sqrt(limit / Lanes::select(fast, speedSquared, one)), one);
    u = u * scale, v = v * scale;
    Lanes::storeUnaligned(vx + i, u), Lanes::storeUnaligned(vy + i, v);
    Lanes::storeUnaligned(x + i, Lanes::loadUnaligned(x + i) + step * u);
    Lanes::storeUnaligned(y + i, Lanes::loadUnaligned(y + i) + step * v);
  }
  for (; i < end; ++i) {
    const float speedSquared = vx[i] * vx[i] + vy[i] * vy[i];
    if (speedSquared > maxSpeedSquared) {
      const float scale = std::sqrt(maxSpeedSquared / speedSquared);
      vx[i] *= scale, vy[i] *= scale;
    }
    x[i] += dt * vx[i], y[i] += dt * vy[i];
  }
}

template <class Lanes>
void limitVelocity(std::size_t begin, std::size_t end, float* vx, float* vy, float maxSpeed) {
  using F = typename Lanes::F;
  const float maxSpeedSquared = maxSpeed * maxSpeed;
  const F limit = Lanes::splat(maxSpeedSquared), one = Lanes::splat(1.0f);
  std::size_t i = begin;
  for (; i + Lanes::width <= end; i += Lanes::width) {
    const F u = Lanes::loadUnaligned(vx + i), v = Lanes::loadUnaligned(vy + i);
    const F speedSquared = u * u + v * v;
    const auto fast = speedSquared > limit;
    const F scale = Lanes::select(fast, Lanes::sqrt(limit / Lanes::select(fast, speedSquared, one)), one);
    Lanes::storeUnaligned(vx + i, u * scale), Lanes::storeUnaligned(vy + i, v * scale);
  }
  for (; i < end; ++i) {
    const float speedSquared = vx[i] * vx[i] + vy[i] * vy[i];
    if (speedSquared > maxSpeedSquared) {
      const float scale = std::sqrt(maxSpeedSquared / speedSquared);
      vx[i] *= scale, vy[i] *= scale;
    }
  }
}

template <class Lanes>
void move(std::size_t begin, std::size_t end, float* x, float* y, const float* vx, const float* vy, float dt) {
  using F = typename Lanes::F;
  const F step = Lanes::splat(dt);
  std::size_t i = begin;
  for (; i + Lanes::width <= end; i += Lanes::width) {
    Lanes::storeUnaligned(x + i, Lanes::loadUnaligned(x + i) + step * Lanes::loadUnaligned(vx + i));
    Lanes::storeUnaligned(y + i, Lanes::loadUnaligned(y + i) + step * Lanes::loadUnaligned(vy + i));
  }
  for (; i < end; ++i) x[i] += dt * vx[i], y[i] += dt * vy[i];
}

}  // namespace surge::detail
