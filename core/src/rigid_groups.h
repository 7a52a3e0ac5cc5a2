#pragma once
// Rigid groups: each moves as one body. After the other velocity changes of a substep,
// a rigid group's particles take the group's rigid motion: its linear velocity V (mean of
// theirs) and angular velocity Omega (their angular momentum about the centre over their
// moment of inertia), as the exact rotation by Omega dt over the substep:
//   v_i = V + (R(Omega dt) - I) (p_i - c) / dt.
// This keeps the group's linear momentum; sums are in double, per fixed chunk, folded in
// chunk order (the same bits on any thread count).

#include <cstdint>
#include <span>
#include <vector>

#include "surge/particle_flags.h"

namespace surge::detail {

struct RigidSums {
  double count = 0, x = 0, y = 0, vx = 0, vy = 0, cross = 0, squares = 0;
};

/// The rigid motion of one group, from its sums.
struct RigidMotion {
  double centerX = 0, centerY = 0, velocityX = 0, velocityY = 0, angularVelocity = 0;
  double cosMinusOne = 0, sine = 0;  // Of the rotation over the substep, Omega dt.
  double count = 0, inertia = 0;     // Particles, and their moment of inertia about the centre per unit mass.
};

/// The velocity of a group's rigid motion at point (x, y).
inline void rigidVelocityAt(const RigidMotion& m, double x, double y, float& vx, float& vy) {
  vx = static_cast<float>(m.velocityX - m.angularVelocity * (y - m.centerY));
  vy = static_cast<float>(m.velocityY + m.angularVelocity * (x - m.centerX));
}

/// rigidIndex[g] is the index among rigid groups of group slot g, or -1. `motions` gets one
/// entry per rigid group: the rigid motion of its particles' current velocities (wall particles excluded).
void computeRigidMotions(std::span<const std::int32_t> group, std::span<const std::int32_t> rigidIndex,
                         std::size_t rigidCount, const std::uint32_t* flags, const float* x, const float* y,
                         const float* vx, const float* vy, float dt, std::vector<RigidSums>& chunkSums,
                         std::vector<RigidMotion>& motions);

/// The rigid group of a particle (its index among rigid groups), or -1. Wall particles stay
/// walls (the wall stage already stopped them) and take no part.
inline std::int32_t rigidGroupOf(std::int32_t group, std::uint32_t flags, std::span<const std::int32_t> rigidIndex) {
  if (group < 0 || (flags & kWallParticle) || static_cast<std::size_t>(group) >= rigidIndex.size()) return -1;
  return rigidIndex[static_cast<std::size_t>(group)];
}

/// computeRigidMotions, then the velocities of particles of rigid groups (other than wall
/// particles) are replaced by their group's motion.
void solveRigidGroups(std::span<const std::int32_t> group, std::span<const std::int32_t> rigidIndex,
                      std::size_t rigidCount, const std::uint32_t* flags, const float* x, const float* y, float* vx, float* vy, float dt,
                      std::vector<RigidSums>& chunkSums, std::vector<RigidMotion>& motions);

}  // namespace surge::detail
