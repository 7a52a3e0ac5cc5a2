#pragma once
/// @file scene_metrics.h
/// Figures of a running scene for `surge run`: health (non-finite, escaped, speed) and the
/// observables a scene file asks for.

#include <nlohmann/json.hpp>
#include <string>

#include "scene_file.h"

namespace surge::cli {

struct SceneHealth {
  std::uint32_t nanCount = 0;  ///< Particles with a non-finite position or velocity.
  std::uint32_t escaped = 0;   ///< Particles outside the scene's bounds (0 without bounds).
  double maxSpeed = 0.0;       ///< Largest finite particle speed (m/s).
  double kineticEnergy = 0.0;  ///< Particles, sum of m v^2 / 2 (J).
  /// Deepest particle centre inside a body's circle or polygon (m; 0 when none is inside):
  /// the bridge keeps centres out of bodies, so this is what got through.
  double maxBodyPenetration = 0.0;
};

SceneHealth measureHealth(const scenes::LoadedScene& scene);

/// Every body's pose and velocity, static and kinematic ones too, in Box2D's body order:
/// {type, position [x, y], angle, linearVelocity [x, y], angularVelocity}.
nlohmann::ordered_json bodyPoses(const b2World& world);

/// Value of one observable now (names as in docs/scene-format.md). `initialSurface` is the
/// surface height at the start (for "compression"). Throws std::invalid_argument for an
/// unknown name.
nlohmann::ordered_json observe(const scenes::LoadedScene& scene, const std::string& name, double initialSurface);

/// 99th percentile of the heights of the particles that are not walls (m): the water
/// surface (validation::surfaceHeight, shared with `surge sweep`'s rest tank).
double surfaceHeight(const ParticleSystem& particles);

}  // namespace surge::cli
