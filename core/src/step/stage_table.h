#pragma once
// The one description of the step: every stage, in pipeline order, with its function, the
// scene features it needs, the stages it runs after, the data it reads and writes, and how
// it is parallel. From it come the profile's entries and names, the gating, the job graph's
// edges and the stage table of docs/architecture.md (tests/stage_table_test.cpp checks the
// doc and that the edges order every two stages that touch the same data).
//
// Adding a stage: declare its function below, add its row to kStages, write it in the pass
// file of its kind (sort_stages.cpp, contact_stages.cpp, water_stages.cpp,
// material_stages.cpp, body_stages.cpp, lifecycle_stages.cpp, event_stages.cpp).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "features.h"

namespace surge::detail {

struct SystemState;

/// When a stage runs: once before the substeps, in every substep (as a node of the job
/// graph), or once after the substeps.
enum class Phase : std::uint8_t { kStepStart, kSubstep, kStepEnd };

/// The data stages share. Who reads and who writes each is what orders the graph.
namespace data {
enum Kind : std::uint32_t {
  kPositions = 1u << 0,
  kVelocities = 1u << 1,
  kFlags = 1u << 2,
  kWeights = 1u << 3,
  kKeys = 1u << 4,           // Grid, cell keys, the sort order, and whether they came out sorted.
  kSortCache = 1u << 5,      // The last sort's keys.
  kColdOrder = 1u << 6,      // This step's sort orders, composed.
  kColdArrays = 1u << 7,     // Slot, user data, lifetime (and group data while it is cold).
  kColors = 1u << 8,
  kHandles = 1u << 9,        // Slot -> index table.
  kTiles = 1u << 10,
  kContacts = 1u << 11,      // Per-tile contact buffers.
  kBodyContacts = 1u << 12,
  kBodies = 1u << 13,        // The coupled bodies' velocities.
  kPressure = 1u << 14,
  kStaticPressure = 1u << 15,
  kWallWeights = 1u << 16,   // Wall-pair weights and whether they are valid.
  kGroupData = 1u << 17,     // Group ids and solid depth.
  kMaterialLists = 1u << 18, // Per-tile contact lists of each material stage.
  kPairsTriads = 1u << 19,
  kCount = 20
};
}  // namespace data

inline constexpr std::array<std::string_view, data::kCount> kDataNames = {
    "positions",     "velocities",   "flags",          "weights",       "keys",      "sort cache",  "cold order",
    "cold arrays",   "colours",      "handles",        "tiles",         "contacts",  "body contacts", "bodies",
    "pressure",      "static pressure", "wall weights", "group data",   "material lists", "pairs and triads"};

using StageFunction = bool (*)(SystemState&);

/// One stage. `run` returns false when it found nothing to do (then it is not counted).
struct StageSpec {
  std::string_view name;
  StageFunction run;
  Phase phase;
  std::uint32_t features;  // Runs only when the scene has one of these; 0: always.
  // Up to two stages of the same phase it waits for. Step-start and step-end stages run
  // in table order, so for them this only documents the order.
  std::array<std::string_view, 2> after;
  std::uint32_t reads;
  std::uint32_t writes;
  std::string_view parallelOver;
  std::uint32_t alsoNeeds = 0;  // And runs only when the scene has all of these.
};

// Lifecycle (lifecycle_stages.cpp).
bool stageExternalForces(SystemState& s);
bool stageLifetimes(SystemState& s);
bool stageZombies(SystemState& s);
// Sort and reorder (sort_stages.cpp).
bool stageCellKeys(SystemState& s);
bool stageSort(SystemState& s);
bool stageReorderHot(SystemState& s);
bool stageComposeColdOrder(SystemState& s);
bool stageTiles(SystemState& s);
bool stageReorderCold(SystemState& s);
// Contacts (contact_stages.cpp).
bool stageContacts(SystemState& s);
bool stageWeights(SystemState& s);
bool stageContactFilter(SystemState& s);
// Materials (material_stages.cpp).
bool stageDepth(SystemState& s);
bool stageReactive(SystemState& s);
bool stageMaterialContacts(SystemState& s);
bool stageViscous(SystemState& s);
bool stageRepulsive(SystemState& s);
bool stagePowder(SystemState& s);
bool stageTensile(SystemState& s);
bool stageEjection(SystemState& s);
bool stageColorMixing(SystemState& s);
bool stageElastic(SystemState& s);
bool stageSpring(SystemState& s);
bool stageRigid(SystemState& s);
bool stageBarrier(SystemState& s);
bool stageRigidDamping(SystemState& s);
// Water (water_stages.cpp).
bool stageStaticPressure(SystemState& s);
bool stagePressureField(SystemState& s);
bool stagePressureDamping(SystemState& s);
bool stageWall(SystemState& s);
bool stageLimitVelocity(SystemState& s);
bool stageIntegrate(SystemState& s);
// Events (event_stages.cpp).
bool stageParticleContactEvents(SystemState& s);
// Bodies (body_stages.cpp).
bool stageBodyContacts(SystemState& s);
bool stageBodyPressure(SystemState& s);
bool stageBodyDamping(SystemState& s);
bool stageBodyCollision(SystemState& s);
bool stageBodyViscous(SystemState& s);
bool stageBodyPowder(SystemState& s);
bool stageBodyExtraDamping(SystemState& s);
bool stageStuckParticles(SystemState& s);

inline constexpr std::uint32_t kMaterialListFeatures = kViscousParticle | kRepulsiveParticle | kPowderParticle |
                                                       kTensileParticle | kFeatureSolidGroups | kFeatureRigidGroups;
// The velocity limit is a stage of its own when something runs between it and the move;
// otherwise integrate limits and moves in one pass.
inline constexpr std::uint32_t kSeparateLimitFeatures = kFeatureBodies | kFeatureRigidGroups | kBarrierParticle;
inline constexpr std::uint32_t kEverythingPerParticle = data::kPositions | data::kVelocities | data::kFlags | data::kWeights | data::kColdArrays |
                                                     data::kColors | data::kHandles | data::kStaticPressure | data::kWallWeights | data::kGroupData |
                                                     data::kPairsTriads | data::kSortCache;

// Material stages run in LiquidFun's order, each changing velocities in place.
// clang-format off
inline constexpr StageSpec kStages[] = {
    {"externalForces", stageExternalForces, Phase::kStepStart, kFeatureForces, {},
     /* reads */ data::kHandles | data::kFlags,
     /* writes */ data::kVelocities,
     "serial, in call order"},
    {"lifetimes", stageLifetimes, Phase::kStepStart, kFeatureLifetime, {"externalForces"},
     /* reads */ data::kColdArrays,
     /* writes */ data::kColdArrays | data::kFlags,
     "fixed chunks"},
    {"zombies", stageZombies, Phase::kStepStart, kZombieParticle, {"lifetimes"},
     /* reads */ data::kFlags,
     /* writes */ kEverythingPerParticle,
     "serial (stable compaction)"},
    {"cellKeys", stageCellKeys, Phase::kSubstep, 0, {},
     /* reads */ data::kPositions | data::kSortCache,
     /* writes */ data::kKeys | data::kSortCache,
     "fixed chunks"},
    {"sort", stageSort, Phase::kSubstep, 0, {"cellKeys"},
     /* reads */ data::kKeys | data::kSortCache,
     /* writes */ data::kKeys | data::kSortCache,
     "chunks of keys, then buckets (skipped when the keys are in order)"},
    {"reorderHot", stageReorderHot, Phase::kSubstep, 0, {"sort"},
     /* reads */ data::kKeys,
     /* writes */ data::kPositions | data::kVelocities | data::kFlags | data::kWeights | data::kWallWeights |
         data::kStaticPressure | data::kGroupData | data::kPairsTriads,
     "fixed chunks"},
    {"composeColdOrder", stageComposeColdOrder, Phase::kSubstep, 0, {"sort"},
     /* reads */ data::kKeys,
     /* writes */ data::kColdOrder,
     "fixed chunks"},
    {"tiles", stageTiles, Phase::kSubstep, 0, {"sort"},
     /* reads */ data::kKeys,
     /* writes */ data::kTiles | data::kContacts,
     "serial, O(tiles)"},
    {"contacts", stageContacts, Phase::kSubstep, 0, {"tiles", "reorderHot"},
     /* reads */ data::kKeys | data::kPositions | data::kFlags | data::kTiles | data::kWallWeights,
     /* writes */ data::kContacts | data::kWallWeights,
     "all tiles at once"},
    {"bodyContacts", stageBodyContacts, Phase::kSubstep, kFeatureBodies, {"reorderHot"},
     /* reads */ data::kKeys | data::kPositions | data::kFlags | data::kBodies,
     /* writes */ data::kBodyContacts,
     "one task per fixture child"},
    {"contactFilter", stageContactFilter, Phase::kSubstep, kParticleContactFilterParticle,
     {"contacts", "composeColdOrder"},
     /* reads */ data::kFlags | data::kTiles | data::kColdOrder | data::kColdArrays | data::kHandles,
     /* writes */ data::kContacts,
     "serial, in contact order (the user's filter)"},
    {"stuckParticles", stageStuckParticles, Phase::kSubstep, kFeatureBodies, {"bodyContacts", "composeColdOrder"},
     /* reads */ data::kBodyContacts | data::kColdOrder | data::kColdArrays | data::kHandles,
     /* writes */ 0,
     "serial, in body-contact order (with a stuck threshold; beside the chain)"},
    {"weights", stageWeights, Phase::kSubstep, 0, {"contactFilter", "bodyContacts"},
     /* reads */ data::kTiles | data::kContacts | data::kBodyContacts | data::kFlags | data::kWallWeights,
     /* writes */ data::kWeights | data::kWallWeights,
     "even tiles, then odd tiles"},
    {"depth", stageDepth, Phase::kSubstep, kFeatureSolidGroups, {"weights"},
     /* reads */ data::kTiles | data::kContacts | data::kGroupData,
     /* writes */ data::kGroupData,
     "serial (only when a solid group changed)"},
    {"reactive", stageReactive, Phase::kSubstep, kReactiveParticle, {"depth"},
     /* reads */ data::kTiles | data::kContacts | data::kPositions | data::kKeys | data::kGroupData,
     /* writes */ data::kFlags | data::kPairsTriads,
     "serial (in the substep after particles were made reactive)"},
    {"materialContacts", stageMaterialContacts, Phase::kSubstep, kMaterialListFeatures, {"reactive"},
     /* reads */ data::kTiles | data::kContacts | data::kFlags | data::kGroupData,
     /* writes */ data::kMaterialLists,
     "all tiles at once"},
    {"bodyViscous", stageBodyViscous, Phase::kSubstep, kViscousParticle, {"materialContacts"},
     /* reads */ data::kBodyContacts | data::kPositions | data::kFlags,
     /* writes */ data::kVelocities | data::kBodies,
     "serial, in contact order", kFeatureBodies},
    {"viscous", stageViscous, Phase::kSubstep, kViscousParticle, {"bodyViscous"},
     /* reads */ data::kTiles | data::kContacts | data::kMaterialLists | data::kFlags,
     /* writes */ data::kVelocities,
     "even tiles, then odd tiles"},
    {"repulsive", stageRepulsive, Phase::kSubstep, kRepulsiveParticle, {"viscous"},
     /* reads */ data::kTiles | data::kContacts | data::kMaterialLists | data::kFlags | data::kGroupData,
     /* writes */ data::kVelocities,
     "even tiles, then odd tiles"},
    {"bodyPowder", stageBodyPowder, Phase::kSubstep, kPowderParticle, {"repulsive"},
     /* reads */ data::kBodyContacts | data::kPositions | data::kFlags,
     /* writes */ data::kVelocities | data::kBodies,
     "serial, in contact order", kFeatureBodies},
    {"powder", stagePowder, Phase::kSubstep, kPowderParticle, {"bodyPowder"},
     /* reads */ data::kTiles | data::kContacts | data::kMaterialLists | data::kFlags,
     /* writes */ data::kVelocities,
     "even tiles, then odd tiles"},
    {"tensile", stageTensile, Phase::kSubstep, kTensileParticle, {"powder"},
     /* reads */ data::kTiles | data::kContacts | data::kMaterialLists | data::kFlags | data::kWeights,
     /* writes */ data::kVelocities,
     "even tiles, then odd tiles (two passes)"},
    {"ejection", stageEjection, Phase::kSubstep, kFeatureSolidGroups, {"tensile"},
     /* reads */ data::kTiles | data::kContacts | data::kMaterialLists | data::kGroupData,
     /* writes */ data::kVelocities,
     "even tiles, then odd tiles"},
    {"colorMixing", stageColorMixing, Phase::kSubstep, kColorMixingParticle, {"reactive", "composeColdOrder"},
     /* reads */ data::kTiles | data::kContacts | data::kFlags | data::kColdOrder,
     /* writes */ data::kColors,
     "even tiles, then odd tiles (beside the velocity chain)"},
    {"staticPressure", stageStaticPressure, Phase::kSubstep, kStaticPressureParticle, {"ejection"},
     /* reads */ data::kTiles | data::kContacts | data::kFlags | data::kWeights,
     /* writes */ data::kStaticPressure,
     "Jacobi sweeps: tiles by parity, fixed chunks"},
    {"pressureField", stagePressureField, Phase::kSubstep, 0, {"staticPressure"},
     /* reads */ data::kWeights | data::kFlags | data::kStaticPressure,
     /* writes */ data::kPressure | data::kVelocities,
     "fixed chunks"},
    {"bodyPressure", stageBodyPressure, Phase::kSubstep, kFeatureBodies, {"pressureField"},
     /* reads */ data::kBodyContacts | data::kPressure | data::kPositions | data::kFlags,
     /* writes */ data::kVelocities | data::kBodies,
     "serial, in contact order"},
    {"pressureDamping", stagePressureDamping, Phase::kSubstep, 0, {"bodyPressure"},
     /* reads */ data::kTiles | data::kContacts | data::kPressure,
     /* writes */ data::kVelocities,
     "even tiles, then odd tiles"},
    {"bodyDamping", stageBodyDamping, Phase::kSubstep, kFeatureBodies, {"pressureDamping"},
     /* reads */ data::kBodyContacts | data::kPositions | data::kFlags,
     /* writes */ data::kVelocities | data::kBodies,
     "serial, in contact order"},
    {"bodyExtraDamping", stageBodyExtraDamping, Phase::kSubstep, kStaticPressureParticle, {"bodyDamping"},
     /* reads */ data::kBodyContacts | data::kPositions | data::kFlags,
     /* writes */ data::kVelocities | data::kBodies,
     "serial, in contact order", kFeatureBodies},
    {"elastic", stageElastic, Phase::kSubstep, kElasticParticle, {"bodyExtraDamping"},
     /* reads */ data::kPairsTriads | data::kPositions,
     /* writes */ data::kVelocities | data::kPairsTriads,
     "by waves, a vector of a wave's triads at a time (the bits of creation order); the springs beside it when no particle is in both"},
    {"spring", stageSpring, Phase::kSubstep, kSpringParticle, {"elastic"},
     /* reads */ data::kPairsTriads | data::kPositions,
     /* writes */ data::kVelocities,
     "by waves, a vector at a time (the bits of creation order), or done beside elastic"},
    {"wall", stageWall, Phase::kSubstep, kWallParticle, {"spring"},
     /* reads */ data::kFlags,
     /* writes */ data::kVelocities,
     "fixed chunks"},
    {"limitVelocity", stageLimitVelocity, Phase::kSubstep, kSeparateLimitFeatures, {"wall"},
     /* reads */ data::kVelocities,
     /* writes */ data::kVelocities,
     "fixed chunks"},
    {"rigidDamping", stageRigidDamping, Phase::kSubstep, kFeatureRigidGroups, {"limitVelocity"},
     /* reads */ data::kTiles | data::kContacts | data::kMaterialLists | data::kBodyContacts | data::kPositions |
         data::kFlags | data::kGroupData,
     /* writes */ data::kVelocities | data::kBodies,
     "serial over the contacts, body contacts first; fixed chunks to give groups their change"},
    {"barrier", stageBarrier, Phase::kSubstep, kBarrierParticle, {"rigidDamping"},
     /* reads */ data::kPairsTriads | data::kKeys | data::kPositions | data::kFlags | data::kGroupData,
     /* writes */ data::kVelocities,
     "serial, pairs in creation order"},
    {"bodyCollision", stageBodyCollision, Phase::kSubstep, kFeatureBodies, {"barrier"},
     /* reads */ data::kKeys | data::kPositions | data::kFlags | data::kBodies,
     /* writes */ data::kVelocities | data::kBodies,
     "rays: one task per fixture child"},
    {"rigid", stageRigid, Phase::kSubstep, kFeatureRigidGroups, {"bodyCollision"},
     /* reads */ data::kGroupData | data::kFlags | data::kPositions,
     /* writes */ data::kVelocities | data::kGroupData,
     "fixed chunks; per-group sums folded in chunk order"},
    {"integrate", stageIntegrate, Phase::kSubstep, 0, {"rigid", "stuckParticles"},
     /* reads */ data::kVelocities,
     /* writes */ data::kPositions | data::kVelocities,
     "fixed chunks"},
    {"reorderCold", stageReorderCold, Phase::kStepEnd, 0, {},
     /* reads */ data::kColdOrder,
     /* writes */ data::kColdOrder | data::kColdArrays | data::kColors | data::kGroupData | data::kHandles,
     "fixed chunks"},
    {"particleContactEvents", stageParticleContactEvents, Phase::kStepEnd, kParticleContactListenerParticle,
     {"reorderCold"},
     /* reads */ data::kTiles | data::kContacts | data::kFlags | data::kColdArrays | data::kHandles,
     /* writes */ 0,
     "serial: the listened contacts, sorted by handle"},
};
// clang-format on

inline constexpr std::size_t kStageCount = std::size(kStages);

/// Index of the stage named `name` in kStages, or kStageCount.
constexpr std::size_t stageIndex(std::string_view name) {
  for (std::size_t i = 0; i < kStageCount; ++i)
    if (kStages[i].name == name) return i;
  return kStageCount;
}

/// True when the scene's features include one the stage needs (or it needs none).
constexpr bool stageNeeded(std::size_t stage, std::uint32_t features) {
  const std::uint32_t need = kStages[stage].features, all = kStages[stage].alsoNeeds;
  return (need == 0 || (features & need) != 0) && (features & all) == all;
}

// Every stage waits only for stages of its own phase listed before it: the graph has no
// cycle and the table's order is a valid serial order.
static_assert(
    [] {
      for (std::size_t i = 0; i < kStageCount; ++i) {
        for (std::size_t k = 0; k < kStages[i].after.size(); ++k) {
          if (kStages[i].after[k].empty()) continue;
          const std::size_t j = stageIndex(kStages[i].after[k]);
          if (j >= i || kStages[j].phase != kStages[i].phase) return false;
        }
        if (stageIndex(kStages[i].name) != i) return false;  // Names are unique.
      }
      return true;
    }(),
    "kStages: a stage runs after an earlier stage of its phase, and names are unique");

}  // namespace surge::detail
