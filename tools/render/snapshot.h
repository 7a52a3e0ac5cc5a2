#pragma once
/// @file snapshot.h
/// A copy of what a picture of a moment needs from a particle system (positions, velocities,
/// which particles are walls, the time), so a run can be drawn after it has moved on.
/// Taking one only reads the system: a run with snapshots is bit for bit the run without.

#include <cstdint>
#include <vector>

#include "surge/particle_system.h"

namespace surge::render {

/// The particles at one moment, in the system's buffer order then.
struct ParticleSnapshot {
  double time = 0.0;               ///< Simulated time (s).
  std::vector<float> x, y;         ///< Position (m).
  std::vector<float> vx, vy;       ///< Velocity (m/s).
  std::vector<std::uint8_t> wall;  ///< 1 for wall particles.

  std::size_t size() const { return x.size(); }
};

/// Copies the system's particles as they are now.
ParticleSnapshot takeSnapshot(const ParticleSystem& system);

}  // namespace surge::render
