#pragma once
// Structure-of-arrays storage of every particle. Hot arrays (read by every substep) are
// apart from cold ones (read by the API and the bookkeeping). The arrays are reordered
// by grid cell every substep; a particle's identity is its handle slot (`slot`).

#include <cstdint>
#include <span>

#include "aligned_array.h"
#include "surge/particle_defs.h"

namespace surge::detail {

/// Sentinel for "no group".
inline constexpr std::int32_t kNoGroup = -1;

struct ParticleStore {
  // Hot: every substep.
  AlignedArray<float> positionX, positionY;
  AlignedArray<float> velocityX, velocityY;
  AlignedArray<std::uint32_t> flags;
  AlignedArray<float> weight;  // Sum of contact weights, recomputed each substep.
  // Wall particles: the part of their weight that comes from other wall particles. Walls
  // never move in a step, so it is found once per change of the scene and the contact
  // search then skips wall-wall pairs (they move nothing: both have inverse mass 0).
  AlignedArray<float> staticWeight;

  // Group data: cold, unless the scene has stages that read it in a substep (solid or
  // rigid groups, repulsive particles); then it moves with the hot arrays.
  AlignedArray<std::int32_t> group;  // Group slot or kNoGroup.
  AlignedArray<float> depth;         // Distance from the surface of its solid group (metre), else 0.
  // Static pressure (kStaticPressureParticle), warm-started from substep to substep: moves
  // with the hot arrays in scenes that have the flag, and is reset when the flag comes back.
  AlignedArray<float> staticPressure;

  // Cold: bookkeeping and API.
  AlignedArray<std::uint32_t> slot;  // Handle slot (stable identity).
  AlignedArray<Color> color;
  AlignedArray<std::uintptr_t> userData;
  AlignedArray<float> lifetime;  // Seconds left; +inf for forever.

  std::size_t size() const { return positionX.size(); }
  /// Grows every array by n (contents of the new tail unspecified); returns the first new index.
  std::size_t grow(std::size_t n);
  /// Stable compaction: keeps the particles whose keep[i] is non-zero, in order.
  /// Returns the new count.
  std::size_t compact(std::span<const std::uint8_t> keep);
};

/// Which arrays beside positions and velocities a reorder moves.
struct MovedHotArrays {
  bool flags = true;            ///< False when all particles' flags are equal: the array is its own permutation.
  bool groups = false;          ///< Group and depth (solid or rigid groups, repulsive particles).
  bool staticPressure = false;  ///< Static pressure (kStaticPressureParticle).
  bool staticWeight = false;    ///< Wall particles' weight from other walls (kWallParticle).
};

/// newArray[i] = array[order[i]] for positions, velocities and the arrays `moved` names.
void gatherHot(ParticleStore& store, ParticleStore& spare, std::span<const std::uint32_t> order, MovedHotArrays moved);
/// Same for the cold arrays (slot, colour, user data, lifetime), and the group data if `withGroups`.
void gatherCold(ParticleStore& store, ParticleStore& spare, std::span<const std::uint32_t> order, bool withGroups);

}  // namespace surge::detail
