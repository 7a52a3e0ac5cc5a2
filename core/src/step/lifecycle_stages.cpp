// Lifecycle, once per step before the substeps: forces applied since the last step act,
// lifetimes run down, zombies are removed.

#include <cmath>

#include "stage_helpers.h"
#include "stage_table.h"

namespace surge::detail {

// The whole step's impulse at its start, F dt / m, so a force changes momentum by exactly
// F dt (LiquidFun applies F dt / iterations, in the first substep). In call order, so the
// sums do not depend on the thread count; forces on particles destroyed since are dropped.
bool stageExternalForces(SystemState& s) {
  ParticleStore& p = s.particles;
  const float stride = 0.75f * 2.0f * s.def.radius;
  const float velocityPerForce = s.timeStep / (s.def.density * stride * stride);
  for (const PendingForce& f : s.pendingForces) {
    const std::uint32_t i = s.particleHandles.find(f.slot, f.generation);
    if (i == kNoIndex || (p.flags[i] & kWallParticle)) continue;
    p.velocityX[i] += velocityPerForce * f.force.x;
    p.velocityY[i] += velocityPerForce * f.force.y;
  }
  s.pendingForces.clear();
  return true;
}

bool stageLifetimes(SystemState& s) {
  ParticleStore& p = s.particles;
  float* lifetime = p.lifetime.data();
  std::uint32_t* flags = p.flags.data();
  const float timeStep = s.timeStep;
  // Lifetimes are multiples of the granularity; less than half of one left is none (this
  // absorbs the rounding of summing float steps).
  const float expired = 0.5f * s.def.lifetimeGranularity;
  forEachParticleChunk(p.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      if (!std::isfinite(lifetime[i])) continue;
      lifetime[i] -= timeStep;
      if (lifetime[i] < expired) flags[i] |= kZombieParticle;
    }
  });
  s.features |= kZombieParticle;  // Conservative: the zombie stage checks.
  return true;
}

bool stageZombies(SystemState& s) {
  ParticleStore& p = s.particles;
  s.keep.resize(p.size());
  const std::uint32_t* flags = p.flags.data();
  std::uint8_t* keep = s.keep.data();
  forEachParticleChunk(p.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) keep[i] = (flags[i] & kZombieParticle) ? 0 : 1;
  });
  removeParticles(s, s.keep.span());
  return true;
}

}  // namespace surge::detail
