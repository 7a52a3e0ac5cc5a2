#pragma once
// The one table of which stage needs which scene feature. A stage whose requirement is 0
// always runs; any other runs only when some particle (or group) has one of its bits.
// Features are the OR of every particle's flags, taken once per step, plus the pseudo-flags
// below for conditions that are not particle flags.

#include <array>
#include <cstdint>

#include "surge/particle_flags.h"
#include "surge/step_profile.h"

namespace surge::detail {

/// Pseudo-flag: some particle has a finite lifetime (and destroyByAge is on).
inline constexpr std::uint32_t kFeatureLifetime = 1u << 31;
/// Pseudo-flag: a BodyCoupling is attached (ParticleSystem::setBodyCoupling).
inline constexpr std::uint32_t kFeatureBodies = 1u << 30;
/// Pseudo-flag: some group is solid (depth, ejection).
inline constexpr std::uint32_t kFeatureSolidGroups = 1u << 29;
/// Pseudo-flag: some group is rigid.
inline constexpr std::uint32_t kFeatureRigidGroups = 1u << 28;
/// Stages that read particles' group ids in a substep: with any of these the group ids
/// (and depths) are reordered with the hot arrays every substep.
inline constexpr std::uint32_t kFeaturesReadingGroups = kFeatureSolidGroups | kFeatureRigidGroups | kRepulsiveParticle;
static_assert((kAllParticleFlags & (kFeatureLifetime | kFeatureBodies | kFeatureSolidGroups | kFeatureRigidGroups)) == 0,
              "pseudo-flags must not collide with particle flags");

struct StageRequirement {
  Stage stage;
  std::uint32_t particleFeatures;  // Any of these bits, or 0 for always.
};

inline constexpr std::array<StageRequirement, kStageCount> kStageTable = {{
    {Stage::kLifetimes, kFeatureLifetime},
    {Stage::kZombies, kZombieParticle},
    {Stage::kCellKeys, 0},
    {Stage::kSort, 0},  // Skipped too when the keys are already in order.
    {Stage::kReorder, 0},
    {Stage::kReorderCold, 0},
    {Stage::kTiles, 0},
    {Stage::kContacts, 0},
    {Stage::kBodyContacts, kFeatureBodies},
    {Stage::kWeights, 0},
    {Stage::kDepth, kFeatureSolidGroups},  // Skipped too when no solid group changed.
    {Stage::kMaterialContacts,
     kViscousParticle | kRepulsiveParticle | kPowderParticle | kTensileParticle | kFeatureSolidGroups},
    {Stage::kViscous, kViscousParticle},
    {Stage::kRepulsive, kRepulsiveParticle},
    {Stage::kPowder, kPowderParticle},
    {Stage::kTensile, kTensileParticle},
    {Stage::kEjection, kFeatureSolidGroups},
    {Stage::kColorMixing, kColorMixingParticle},
    {Stage::kStaticPressure, kStaticPressureParticle},
    {Stage::kPressureField, 0},
    {Stage::kBodyPressure, kFeatureBodies},
    {Stage::kPressureDamping, 0},
    {Stage::kBodyDamping, kFeatureBodies},
    {Stage::kElastic, kElasticParticle},  // Skipped too without triads.
    {Stage::kSpring, kSpringParticle},    // Skipped too without pairs.
    {Stage::kWall, kWallParticle},
    {Stage::kBodyCollision, kFeatureBodies},
    {Stage::kRigid, kFeatureRigidGroups},
    {Stage::kIntegrate, 0},
}};

constexpr bool stageNeeded(Stage stage, std::uint32_t features) {
  const std::uint32_t need = kStageTable[static_cast<std::size_t>(stage)].particleFeatures;
  return need == 0 || (features & need) != 0;
}

static_assert(
    [] {
      for (std::size_t i = 0; i < kStageCount; ++i)
        if (static_cast<std::size_t>(kStageTable[i].stage) != i) return false;
      return true;
    }(),
    "kStageTable must list the stages in enum order");

}  // namespace surge::detail
