#pragma once
// Everything a ParticleSystem owns. Private to the library (tests and the Box2D bridge
// include it on purpose). Who writes which array in a step: docs/architecture.md.

#include <cstdint>
#include <memory>
#include <vector>

#include "aligned_array.h"
#include "cell_grid.h"
#include "contact_buffer.h"
#include "handle_table.h"
#include "material_forces.h"
#include "pairs_triads.h"
#include "particle_store.h"
#include "resort.h"
#include "rigid_groups.h"
#include "solid_groups.h"
#include "static_pressure.h"
#include "surge/body_coupling.h"
#include "surge/parallel/executor.h"
#include "surge/parallel/job_graph.h"
#include "surge/parallel/radix_sort.h"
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
};

/// Values derived from the def and the substep, shared by the stages of one substep.
struct SubstepConstants {
  float dt = 0.0f;
  float diameter = 0.0f;
  float criticalVelocity = 0.0f;  // D / dt.
  float criticalPressure = 0.0f;  // density * v_c^2.
  float particleMass = 0.0f;      // density * (0.75 D)^2.
};

struct SystemState {
  explicit SystemState(const ParticleSystemDef& d) : def(d), executor(d.threadCount) {}

  ParticleSystemDef def;
  ParticleStore particles;
  ParticleStore spare;  // Gather targets for reordering.
  HandleTable particleHandles;
  HandleTable groupHandles;  // Group slot == index into groups.
  std::vector<GroupRecord> groups;
  std::uint32_t liveGroupCount = 0;
  std::uint32_t finiteLifetimeCount = 0;  // Particles with a lifetime (so kLifetimes can be skipped).

  // Substep working data, reused across steps.
  CellGrid grid;
  CellKeys keys;
  bool keysWereSorted = false;
  // The last sort's keys, kept for the next substep's sort: where a particle's key is
  // unchanged it needs no sorting (resort.h). Valid while the particles keep the order and
  // indices that sort gave them; creating particles changes the count (checked), removing
  // them resets it.
  AlignedArray<std::uint32_t> previousKeys;
  bool lastSortKeysValid = false;  // keys.narrow (after the sort) are the particles' keys.
  bool previousKeysUsable = false;  // This substep: previousKeys hold them, in this grid.
  ResortScratch resortScratch;
  AlignedArray<std::uint32_t> coldOrder, coldOrderSpare;  // Sort orders of this step, composed.
  bool coldPending = false;                               // Cold arrays lag the hot ones by coldOrder.
  // staticWeight is up to date with the wall particles (reset by every API change).
  bool staticWeightsValid = false;
  bool wallPairsSkipped = false;    // This substep's search left wall-wall pairs out.
  parallel::RadixSorter sorter;
  std::vector<Tile> tiles;
  std::vector<ContactBuffer> tileContacts;   // One per tile, batched solve layout; grows only.
  std::vector<AlignedArray<float>> solveScratch;  // Per worker: pressure impulses of a tile.
  AlignedArray<float> velocityPairs;              // (vx, vy) per particle during the contact solve.
  std::vector<SearchHits> threadScratch;  // Contact search output before batching, one per worker.
  AlignedArray<float> pressure;
  AlignedArray<std::uint8_t> keep;  // Compaction mask.

  // Springs and elastic triads, by current particle index (remapped on every reorder).
  ParticlePairs pairs;
  ParticleTriads triads;
  AlignedArray<std::uint32_t> newIndexOfOld;  // Remapping scratch.
  // This step the group data moves with the hot arrays (kFeaturesReadingGroups).
  bool groupsInHot = false;
  // Per-step group tables, by group slot: solid groups whose depth is stale, and each
  // rigid group's index among the rigid groups (or -1).
  std::vector<std::uint8_t> staleSolidGroups;
  bool anySolidStale = false;
  std::vector<std::int32_t> rigidIndex;
  std::size_t rigidCount = 0;
  DepthScratch depthScratch;
  std::vector<MaterialContacts> tileMaterials;  // One per tile; grows only.
  AlignedArray<float> tensionX, tensionY;
  AlignedArray<float> staticPressureSums, staticPressureNext;
  // particles.staticPressure is in particle order (it was gathered every substep since the
  // flag appeared); false resets it to 0 before use.
  bool staticPressureValid = false;
  std::vector<RigidSums> rigidSums;
  std::vector<RigidMotion> rigidMotions;

  parallel::Executor executor;
  parallel::JobGraph substepGraph;
  bool useSimd = simd::kSimdEnabled;  // Runtime switch to the scalar instantiation (tests).
  SubstepConstants substep;
  std::uint32_t features = 0;  // OR of particle flags + pseudo-flags, once per step.
  bool uniformFlags = false;   // Every particle has the same flags (found with `features`).
  std::uint32_t substepIndex = 0;  // Of the substep running now, 0 first.

  // Rigid-body coupling (not owned); its bodies and this substep's contacts with them.
  BodyCoupling* coupling = nullptr;
  CoupledBodies bodies;
  BodyContacts bodyContacts;

  StepProfile profile;
  double time = 0.0;
  bool stepping = false;
};

/// Removes the particles whose keep[i] is 0, keeping order; frees their handles and updates
/// group member lists. Returns the number removed.
std::uint32_t removeParticles(SystemState& s, std::span<const std::uint8_t> keep);

/// One full step: per-step bookkeeping, then `iterations` runs of the substep graph.
void runStep(SystemState& s, float timeStep, std::int32_t iterations);

}  // namespace surge::detail
