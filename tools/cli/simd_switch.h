#pragma once
/// @file simd_switch.h
/// Chooses between a system's SIMD and scalar kernels. The switch is not public API yet
/// (it lives in the private SystemState); this is the one place that reaches for it.

#include "surge/particle_system.h"

namespace surge::cli {

/// Uses the SIMD kernels (`true`, only if Surge was built with SURGE_SIMD) or the scalar ones.
void setSimdEnabled(ParticleSystem& system, bool enabled);
/// Whether the system's next step runs the SIMD kernels.
bool simdEnabled(const ParticleSystem& system);

}  // namespace surge::cli
