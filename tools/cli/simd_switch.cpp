#include "simd_switch.h"

#include "system_state.h"

namespace surge::cli {

void setSimdEnabled(ParticleSystem& system, bool enabled) {
  system.state().useSimd = enabled && simd::kSimdEnabled;
}

bool simdEnabled(const ParticleSystem& system) { return system.state().useSimd; }

}  // namespace surge::cli
