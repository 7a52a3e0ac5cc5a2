#pragma once
// Everything a ParticleSystem owns. Private to the library. Who writes which array in a
// step: docs/architecture.md (its stage table comes from step/stage_table.h).

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "link_waves.h"
#include "aligned_array.h"
#include "barrier.h"
#include "cell_grid.h"
#include "contact_buffer.h"
#include "handle_table.h"
#include "kernels/kernel_table.h"
#include "material_forces.h"
#include "pairs_triads.h"
#include "query_index.h"
#include "particle_store.h"
#include "resort.h"
#include "sleep.h"
#include "rigid_groups.h"
#include "solid_groups.h"
#include "static_pressure.h"
#include "surge/body_coupling.h"
#include "surge/parallel/executor.h"
#include "surge/parallel/job_graph.h"
#include "surge/parallel/radix_sort.h"
#include "surge/particle_system.h"
#include "surge/particle_system_def.h"
#include "surge/simd/wide.h"
#include "surge/step_profile.h"

namespace surge::detail {

struct GroupRecord {
  std::uint32_t flags = 0;
  std::uint32_t groupFlags = 0;
  float strength = 1.0f;
  std::uintptr_t userData = 0;
  std::vector<std::uint32_t> memberSlots;  // Particle handle slots, in creation order.
  bool alive = false;
  bool depthStale = false;  // Solid group: its particles' depth needs recomputing.
  double frameX = 0, frameY = 0, frameAngle = 0;  // Its frame (LiquidFun's transform); moved by the rigid stage.
};

/// LiquidFun's stuck-particle count (setStuckThreshold), per handle slot.
struct StuckCounts {
  std::int32_t threshold = 0;  // Substeps; 0: off.
  std::vector<std::uint32_t> contacts, consecutive;  // This substep's body contacts; substeps with two or more.
  std::vector<std::uint64_t> countedIn, lastTouched;  // Substep numbers.
  std::vector<ParticleHandle> candidates;             // The last substep's, by slot.
};

/// Buffers of the reactive stage (reactive.h), reused.
struct ReactiveScratch {
  std::vector<std::uint32_t> reactiveIndices, gathered;
  std::vector<std::uint64_t> existingPairs, newPairs;
  std::vector<std::array<std::uint32_t, 3>> existingTriads;
  std::vector<std::uint8_t> near;
  std::vector<IndexRange> ranges;
  std::vector<float> x, y;
  std::vector<std::uint32_t> flags;
  ParticleTriads triads;
};

/// Buffers of the rigid-damping stage (rigid_damping.h), reused.
struct RigidDampingScratch {
  std::vector<std::int32_t> rigidOf;  // Per particle: its rigid group, or -1.
};

/// Values derived from the def and the substep, shared by the stages of one substep.
struct SubstepConstants {
  float dt = 0.0f;
  float diameter = 0.0f;
  float criticalVelocity = 0.0f;  // D / dt.
  float criticalPressure = 0.0f;  // density * v_c^2.
  float particleMass = 0.0f;      // density * (0.75 D)^2.
  float maxPressure = 0.0f;       // 0.25 * p_c: LiquidFun's cap on any particle's pressure.
  float velocityPerPressure = 0.0f;  // dt / (density * D): a pressure's velocity change per unit weight.
};

/// The last sort's keys, kept so the next substep sorts only the keys that changed cell
/// (resort.h). They describe the particles only while those keep the order and indices
/// that sort gave them.
struct SortCache {
  AlignedArray<std::uint32_t> previousKeys;
  ResortScratch scratch;
  bool keysMatchParticles = false;  // keys.narrow (after the sort) are the particles' keys, in order.
  bool usableThisSubstep = false;   // previousKeys hold those keys, in this substep's grid.
  void invalidate() { keysMatchParticles = false; }
};

/// Nothing reads the cold arrays (slot, colour, user data, lifetime ...) during a step, so
/// they are reordered once, after the last substep: each substep composes its sort order
/// into `order`, and while `pending` the cold arrays lag the hot ones by it.
struct ColdOrder {
  AlignedArray<std::uint32_t> order, spare;
  bool pending = false;
};

/// Wall particles' weight from other wall particles (ParticleStore::staticWeight). Walls
/// do not move, so it is found once per change and the contact search then leaves
/// wall-wall pairs out.
struct WallPairWeights {
  bool valid = false;               // staticWeight is up to date with the wall particles.
  bool skippedThisSubstep = false;  // This substep's search left wall-wall pairs out.
  void invalidate() { valid = false; }
};

/// Static pressure (ParticleStore::staticPressure), warm-started from substep to substep.
struct StaticPressureCache {
  AlignedArray<float> sums, next;  // Jacobi scratch.
  bool valid = false;              // False: particles.staticPressure is reset to 0 before use.
  void invalidate() { valid = false; }
};

/// What changed since the caches were filled, for invalidateCaches: a user's call between
/// steps, or a step whose scene lacks what a cache follows.
enum class Change : std::uint8_t {
  kParticlesAdded,    // Particles created (new indices at the end).
  kParticlesRemoved,  // Compaction: the survivors' indices moved.
  kPositionsSet,      // A particle moved by the API.
  kFlagsSet,          // A particle's flags replaced.
  kSettingsSet,       // Radius, damping, gravity ... (the def).
  kNoWallsThisStep,   // A step without wall particles: such a step does not reorder staticWeight.
  kNoStaticPressureThisStep,  // A step without the flag: such a step does not reorder staticPressure.
};

/// Per-step tables of the solid and rigid groups, by group slot.
struct GroupTables {
  std::vector<std::uint8_t> staleSolid;  // Solid groups whose depth is stale.
  bool anySolidStale = false;
  std::vector<std::int32_t> rigidIndex;  // Each rigid group's index among the rigid groups, or -1.
  std::size_t rigidCount = 0;
};

/// Per-worker scratch of the contact search and the solve. Every worker's buffer gets the
/// room of the largest tile, so whether one grows never depends on which worker happened
/// to take which tile.
struct WorkerScratch {
  std::vector<SearchHits> search;              // Contact search output before batching.
  std::vector<AlignedArray<float>> solve;      // Pressure impulses of a tile.
};

/// A force given by ParticleSystem::applyForce, acting during the next step.
struct PendingForce {
  std::uint32_t slot, generation;  // The particle's handle: stable across reorders.
  Vec2 force;
};

/// Whether the spring pairs and the elastic triads share no particle, as of linksAdded ==
/// checkedAt: then the two serial solves can run side by side with the same bits.
struct LinkOverlap {
  std::uint64_t checkedAt = ~std::uint64_t{0};
  bool disjoint = false;
  AlignedArray<std::uint8_t> marks;  // Per particle, scratch of the check.
  std::uint64_t springsSolvedAt = 0;  // substepCount of the last substep whose springs ran beside the triads.
};

struct SystemState {
  explicit SystemState(const ParticleSystemDef& d);

  ParticleSystemDef def;
  ParticleStore particles;
  ParticleStore spare;  // Gather targets for reordering.
  HandleTable particleHandles;
  HandleTable groupHandles;  // Group slot == index into groups.
  std::vector<GroupRecord> groups;
  std::uint32_t liveGroupCount = 0;
  std::uint32_t finiteLifetimeCount = 0;  // Particles with a lifetime (so the lifetimes stage can be skipped).
  // Springs and elastic triads, by current particle index (remapped on every reorder).
  ParticlePairs pairs;
  ParticleTriads triads;
  // Bumped whenever pairs or triads gain entries (removal and reordering cannot make the
  // springs and the elastic triads share a particle); the stage that checks compares it.
  std::uint64_t linksAdded = 0;
  LinkOverlap linkOverlap;
  LinkWaves elasticWaves;  // The triads' waves: the elastic stage sorts the triads by them.
  LinkWaves springWaves;   // The spring pairs' waves; order holds pair indices (the pairs keep theirs).

  // Caches kept across substeps and steps; invalidateCaches says when each goes stale.
  SortCache sortCache;
  WallPairWeights wallWeights;
  StaticPressureCache staticPressure;

  // Substep working data, reused across steps (buffers only grow).
  CellGrid grid;
  CellKeys keys;
  bool keysAlreadySorted = false;  // This substep's keys came out in order: no sort, no reorder.
  parallel::RadixSorter sorter;
  ColdOrder cold;
  std::vector<Tile> tiles;
  std::vector<ContactBuffer> tileContacts;      // One per tile, batched solve layout.
  std::vector<MaterialContacts> tileMaterials;  // One per tile.
  AlignedArray<std::uint32_t> materialWords;    // Per particle, what the material lists read (material_gates.h).
  WorkerScratch workers;
  AlignedArray<float> velocityPairs;  // (vx, vy) per particle during the contact solve.
  AlignedArray<float> pressure;
  AlignedArray<float> tensionX, tensionY;
  AlignedArray<std::uint8_t> keep;            // Compaction mask.
  AlignedArray<std::uint32_t> newIndexOfOld;  // Remapping scratch for pairs and triads.
  DepthScratch depthScratch;
  std::vector<RigidSums> rigidSums;
  std::vector<RigidMotion> rigidMotions, rigidMotionsBefore;
  BarrierScratch barrier;
  ReactiveScratch reactive;
  RigidDampingScratch rigidDamping;
  StuckCounts stuck;
  std::uint64_t substepCount = 0;  // Substep stamp: the stuck count tells consecutive substeps by it.
  ParticleSystem::ParticleContactFilter particleContactFilter;
  std::vector<Vec2> restOffsets;  // Per handle slot: the particle's place in its group's frame.

  // Set once per step, read by the stages.
  std::uint32_t features = 0;  // OR of particle flags + pseudo-flags (step/features.h).
  bool uniformFlags = false;   // Every particle has the same flags (found with `features`).
  bool groupsInHot = false;    // Group ids and depth move with the hot arrays this step.
  GroupTables groupTables;
  float timeStep = 0.0f;  // Of the step running now.
  SubstepConstants substep;
  std::uint32_t substepIndex = 0;  // Of the substep running now, 0 first.

  parallel::Executor executor;
  parallel::JobGraph substepGraph;
  const KernelTable* kernels = &defaultKernels();  // The lane set the stages run (kernels/kernel_table.h).

  // Rigid-body coupling (not owned); its bodies and this substep's contacts with them.
  BodyCoupling* coupling = nullptr;
  CoupledBodies bodies;
  BodyContacts bodyContacts;

  // Bumped whenever positions change (invalidateCaches, every step); the queries' grid is
  // rebuilt when it no longer matches.
  std::uint64_t positionsVersion = 0;
  QueryIndex queryIndex;

  // Pairs with kParticleContactListenerParticle touching after the last step (sorted), and
  // the pairs that began and ended touching in it.
  std::vector<ParticleSystem::ParticleContactEvent> touchingParticles, particleContactsBegun, particleContactsEnded;

  // Particles with kDestructionListenerParticle removed since takeDestructionEvents, in the
  // order removeParticles removed them.
  std::vector<ParticleSystem::DestructionEvent> destructionEvents;

  // applyForce calls since the last step, in call order (the externalForces stage).
  std::vector<PendingForce> pendingForces;

  SleepState sleep;  // ParticleSystemDef::enableSleep (sleep.h).
  StepProfile profile;
  double time = 0.0;
  bool stepping = false;
  bool paused = false;  // setPaused: step() does nothing.
};

/// The one place that answers "what becomes stale when X changes": invalidates every cache
/// that `change` makes stale.
void invalidateCaches(SystemState& s, Change change);

/// Removes the particles whose keep[i] is 0, keeping order; frees their handles and updates
/// group member lists. Returns the number removed.
std::uint32_t removeParticles(SystemState& s, std::span<const std::uint8_t> keep);

/// Throws kInvalidState naming `where` when called from inside a step (a callback).
void requireBetweenSteps(const SystemState& s, const char* where);

/// One full step: per-step bookkeeping, then `iterations` runs of the substep graph.
void runStep(SystemState& s, float timeStep, std::int32_t iterations);

}  // namespace surge::detail
