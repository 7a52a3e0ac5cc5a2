#pragma once
// Scene features: the OR of every particle's flags, taken once per step, plus pseudo-flags
// for conditions that are not particle flags. A stage runs only when the scene has one of
// the features it needs (stage_table.h).

#include <cstdint>

#include "surge/particle_flags.h"

namespace surge::detail {

/// Pseudo-flag: some particle has a finite lifetime (and destroyByAge is on).
inline constexpr std::uint32_t kFeatureLifetime = 1u << 31;
/// Pseudo-flag: a BodyCoupling is attached (ParticleSystem::setBodyCoupling).
inline constexpr std::uint32_t kFeatureBodies = 1u << 30;
/// Pseudo-flag: some group is solid (depth, ejection).
inline constexpr std::uint32_t kFeatureSolidGroups = 1u << 29;
/// Pseudo-flag: some group is rigid.
inline constexpr std::uint32_t kFeatureRigidGroups = 1u << 28;
/// Pseudo-flag: applyForce was called since the last step.
inline constexpr std::uint32_t kFeatureForces = 1u << 27;
static_assert((kAllParticleFlags &
               (kFeatureLifetime | kFeatureBodies | kFeatureSolidGroups | kFeatureRigidGroups | kFeatureForces)) == 0,
              "pseudo-flags must not collide with particle flags");

/// Stages that read particles' group ids in a substep: with any of these the group ids
/// (and depths) are reordered with the hot arrays every substep.
inline constexpr std::uint32_t kFeaturesReadingGroups =
    kFeatureSolidGroups | kFeatureRigidGroups | kRepulsiveParticle | kBarrierParticle | kReactiveParticle;

/// Powder and tensile particles have no weight-based pressure: their own forces replace it.
inline constexpr std::uint32_t kNoWeightPressure = kPowderParticle | kTensileParticle;

}  // namespace surge::detail
