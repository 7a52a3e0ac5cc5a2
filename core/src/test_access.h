#pragma once
// A ParticleSystem's internal state, for tests and benchmarks that check or drive what the
// public API does not show (the sorted arrays, the grid, the groups' records). Not part of
// the library's interface: only code built with core/src on its include path can use it.

#include "surge/particle_system.h"
#include "system_state.h"

namespace surge::detail {

struct TestAccess {
  static SystemState& state(ParticleSystem& system) { return *system.state_; }
  static const SystemState& state(const ParticleSystem& system) { return *system.state_; }
};

}  // namespace surge::detail
