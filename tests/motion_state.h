#pragma once
// Helpers of the tests that step small scenes and compare runs bit for bit (thread counts, a
// filter that accepts all): a zero-gravity system, and its whole motion state.

#include <vector>

#include "surge/particle_system.h"

namespace surge {

/// r = 0.05 (LiquidFun's comparison radius), no gravity, `threads` workers.
inline ParticleSystemDef zeroGravityDef(std::int32_t threads = 1) {
  ParticleSystemDef def;
  def.radius = 0.05f;
  def.gravity = {0.0f, 0.0f};
  def.threadCount = threads;
  return def;
}

/// Every particle's position and velocity, in index order, as one array.
inline std::vector<float> motionState(const ParticleSystem& s) {
  std::vector<float> state;
  state.reserve(4 * s.particleCount());
  for (std::uint32_t i = 0; i < s.particleCount(); ++i) {
    state.push_back(s.positionX()[i]), state.push_back(s.positionY()[i]);
    state.push_back(s.velocityX()[i]), state.push_back(s.velocityY()[i]);
  }
  return state;
}

}  // namespace surge
