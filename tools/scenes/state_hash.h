#pragma once
// A fingerprint of a simulation's state, for checking that runs agree bit for bit (thread
// counts, SIMD on/off, repeated runs). Independent of the particles' internal order.

#include <box2d/b2_world.h>

#include <cstdint>

#include "surge/particle_system.h"

namespace surge::scenes {

/// FNV-1a over (slot, generation, x, y, vx, vy) bits, particles visited in handle-slot order.
std::uint64_t particleStateHash(const ParticleSystem& system);

/// particleStateHash, then every body of `world` in list order: position, angle, linear and
/// angular velocity bits.
std::uint64_t sceneStateHash(const ParticleSystem& system, const b2World& world);

}  // namespace surge::scenes
