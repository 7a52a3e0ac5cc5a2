#pragma once
/// @file particle_flags.h
/// Per-particle material flags and per-group flags, with LiquidFun's bit values so scenes
/// port unchanged. A particle with no flag is water.

#include <cstdint>

namespace surge {

/// Material and behaviour flags of one particle (bit set).
enum ParticleFlag : std::uint32_t {
  kWaterParticle = 0,
  kZombieParticle = 1u << 1,  ///< Removed at the start of the next step.
  kWallParticle = 1u << 2,    ///< Never moves (zero velocity, infinite mass).
  kSpringParticle = 1u << 3,
  kElasticParticle = 1u << 4,
  kViscousParticle = 1u << 5,
  kPowderParticle = 1u << 6,
  kTensileParticle = 1u << 7,
  kColorMixingParticle = 1u << 8,
  kDestructionListenerParticle = 1u << 9,  ///< Its destruction is reported (takeDestructionEvents).
  /// Stops particles of other groups passing between two of its group's particles that are
  /// paired: createGroup pairs touching particles when the group's flags have this and
  /// spring, elastic or wall, or the group is rigid (LiquidFun's rule).
  kBarrierParticle = 1u << 10,
  kStaticPressureParticle = 1u << 11,
  /// In the next substep, pairs and triads are made with the particles it touches (as
  /// createGroup would, by their flags), then the flag is cleared. Needs spring, elastic or
  /// wall, or a rigid group, to be connected (LiquidFun's rule).
  kReactiveParticle = 1u << 12,
  kRepulsiveParticle = 1u << 13,
  kFixtureContactListenerParticle = 1u << 14,
  kParticleContactListenerParticle = 1u << 15,  ///< Its contacts are reported (particleContactsBegun).
  kFixtureContactFilterParticle = 1u << 16,
  kParticleContactFilterParticle = 1u << 17,
};

/// Every particle flag Surge knows; others are rejected as invalid input.
inline constexpr std::uint32_t kAllParticleFlags = (1u << 18) - 1u - 1u;

/// Flags of a particle group (bit set).
enum ParticleGroupFlag : std::uint32_t {
  kSolidParticleGroup = 1u << 0,
  kRigidParticleGroup = 1u << 1,
  kParticleGroupCanBeEmpty = 1u << 2,  ///< Keep the group when its last particle goes.
};

inline constexpr std::uint32_t kAllGroupFlags = (1u << 3) - 1u;

}  // namespace surge
