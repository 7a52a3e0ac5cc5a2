#pragma once
// Every particle's position and velocity, in index order, as one array: what tests compare
// between runs that must give the same bits (thread counts, a filter that accepts all).

#include <vector>

#include "surge/particle_system.h"

namespace surge {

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
