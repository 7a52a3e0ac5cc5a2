#pragma once
/// @file step_profile.h
/// Per-step profile: which stages ran, how often, and for how long.

#include <array>
#include <cstdint>
#include <string_view>

namespace surge {

/// Every stage of a step, in pipeline order. Names in stageName(). The numeric values follow
/// the pipeline and change when stages are added: store names, not numbers.
enum class Stage : std::uint8_t {
  kLifetimes,
  kZombies,
  kCellKeys,
  kSort,
  kReorder,
  kReorderCold,
  kTiles,
  kContacts,
  kBodyContacts,  ///< Particle-body contacts (with a BodyCoupling only).
  kWeights,
  kDepth,         ///< Solid groups' depth from their surface (when a group changed).
  kMaterialContacts,  ///< Lists of the contacts each material stage acts on.
  kViscous,       ///< Viscous particles.
  kRepulsive,     ///< Repulsive particles of different groups.
  kPowder,        ///< Powder particles.
  kTensile,       ///< Surface tension.
  kEjection,      ///< Solid groups pushed apart.
  kColorMixing,   ///< Colours of touching colour-mixing particles mix.
  kStaticPressure,  ///< Iterative static pressure.
  kPressureField,
  kBodyPressure,  ///< Pressure against bodies.
  kPressureDamping,
  kBodyDamping,  ///< Damping against bodies.
  kElastic,      ///< Elastic triads.
  kSpring,       ///< Spring pairs.
  kWall,
  kBodyCollision,  ///< Velocity limit and continuous collision with bodies.
  kRigid,          ///< Rigid groups move as one body.
  kIntegrate,
  kCount
};

inline constexpr std::size_t kStageCount = static_cast<std::size_t>(Stage::kCount);

/// A stage's name, e.g. "contacts".
std::string_view stageName(Stage stage);

/// Figures of the last step.
struct StepProfile {
  std::array<double, kStageCount> stageMilliseconds{};  ///< Wall time per stage (ms).
  std::array<std::uint32_t, kStageCount> stageRuns{};   ///< Runs per stage in the step.
  double totalMilliseconds = 0.0;                       ///< Whole step (ms).
  std::uint32_t substeps = 0;
  std::uint64_t contactCount = 0;  ///< Contacts in the last substep (see ParticleSystem::contacts).
  std::uint64_t bodyContactCount = 0;  ///< Particle-body contacts in the last substep.
  std::uint32_t tileCount = 0;     ///< Tiles in the last substep.
  /// Substeps of this step whose sort only placed the particles that changed cell (the
  /// others ran a full radix sort, or none when the keys were already in order).
  std::uint32_t incrementalSorts = 0;
  std::uint32_t particleCount = 0;

  double milliseconds(Stage s) const { return stageMilliseconds[static_cast<std::size_t>(s)]; }
  std::uint32_t runs(Stage s) const { return stageRuns[static_cast<std::size_t>(s)]; }
};

}  // namespace surge
