#pragma once
/// @file water_box_metrics.h
/// Health figures of a water-box run: non-finite particles, water speed, water that left
/// the container.

#include <cstdint>

#include "surge/particle_system.h"
#include "water_box.h"

namespace surge::cli {

struct WaterBoxMetrics {
  std::uint32_t water = 0;     ///< Particles without kWallParticle.
  std::uint32_t nanCount = 0;  ///< Particles (any kind) with a non-finite position or velocity.
  std::uint32_t escaped = 0;   ///< Water outside the container: x < -0.5, x > boxWidth + 0.5 or y < -0.5 (m).
  float maxSpeed = 0.0f;       ///< Largest finite water speed (m/s).
};

/// Measures the system as it is now; `options` is the scene it was built from.
WaterBoxMetrics measureWaterBox(const ParticleSystem& system, const scenes::WaterBoxOptions& options);

}  // namespace surge::cli
