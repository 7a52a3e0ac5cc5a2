// Sort and reorder: cell keys, the (incremental or radix) sort, the gathers of the hot
// arrays every substep and of the cold arrays once per step, and the tiles.

#include "cell_grid.h"
#include "contacts.h"
#include "resort.h"
#include "stage_helpers.h"
#include "stage_table.h"
#include "surge/simd/gather.h"

namespace surge::detail {
namespace {

bool sameGrid(const CellGrid& a, const CellGrid& b) {
  return a.inverseCellSize == b.inverseCellSize && a.minRow == b.minRow && a.minColumn == b.minColumn &&
         a.rowStride == b.rowStride && a.keyBits == b.keyBits && a.narrowKeys == b.narrowKeys;
}

// A full radix sort when more than 1/4 of the keys changed cell. Not tuned: bench/README.md
// gives the share that changes per substep in the comparison scenes.
inline constexpr std::size_t kResortMaxMovedFraction = 4;

}  // namespace

bool stageCellKeys(SystemState& s) {
  ParticleStore& p = s.particles;
  const CellGrid lastGrid = s.grid;
  s.grid = computeCellGrid(p.positionX.span(), p.positionY.span(), s.substep.diameter);
  if (s.grid.beyondExtent) {
    s.profile.particlesStoppedAtGridEdge += stopParticlesAtGridEdge(
        s.substep.diameter, p.positionX.span(), p.positionY.span(), p.velocityX.span(), p.velocityY.span());
    s.grid = computeCellGrid(p.positionX.span(), p.positionY.span(), s.substep.diameter);
  }
  // Keys compare only within one grid (the particles' bounding box sets it).
  SortCache& cache = s.sortCache;
  cache.usableThisSubstep = cache.keysMatchParticles && s.grid.narrowKeys && sameGrid(lastGrid, s.grid) &&
                            s.keys.narrow.size() == p.size() + 1;
  if (cache.usableThisSubstep) s.keys.narrow.swap(cache.previousKeys);
  s.keysAlreadySorted = computeCellKeys(*s.kernels, s.grid, p.positionX.span(), p.positionY.span(), s.keys);
  return true;
}

bool stageSort(SystemState& s) {
  // Either way the keys end up sorted with the particles in that order.
  s.sortCache.keysMatchParticles = s.grid.narrowKeys;
  if (s.keysAlreadySorted) return false;
  const std::size_t n = s.particles.size();
  if (s.sortCache.usableThisSubstep) {
    const bool resorted =
        resortChangedKeys(*s.kernels, s.keys.narrow, s.sortCache.previousKeys.span(), std::span(s.keys.order.data(), n),
                          s.grid.keyBits, kResortMaxMovedFraction, s.sorter, s.sortCache.scratch);
    if (resorted) {
      ++s.profile.incrementalSorts;
      return true;
    }
  }
  if (s.grid.narrowKeys) {
    s.sorter.sort(std::span(s.keys.narrow.data(), n), std::span(s.keys.order.data(), n), s.grid.keyBits);
  } else {
    s.sorter.sort(std::span(s.keys.wide.data(), n), std::span(s.keys.order.data(), n), s.grid.keyBits);
  }
  return true;
}

bool stageReorderHot(SystemState& s) {
  if (s.keysAlreadySorted) return false;
  const std::size_t n = s.particles.size();
  MovedHotArrays moved;
  moved.flags = !s.uniformFlags;
  moved.groups = s.groupsInHot;
  moved.staticPressure = (s.features & kStaticPressureParticle) != 0;
  moved.staticWeight = (s.features & kWallParticle) != 0;
  gatherHot(s.particles, s.spare, std::span(s.keys.order.data(), n), moved);
  if (s.pairs.size() != 0 || s.triads.size() != 0) {
    // Pairs and triads hold particle indices: follow the particles.
    s.newIndexOfOld.resize(n);
    const std::uint32_t* order = s.keys.order.data();
    std::uint32_t* newIndex = s.newIndexOfOld.data();
    // A permutation: chunks write disjoint entries (near their own, the order being local).
    forEachParticleChunk(n, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) newIndex[order[i]] = static_cast<std::uint32_t>(i);
    });
    permutePairsAndTriads(s.pairs, s.triads, s.newIndexOfOld.span());
  }
  return true;
}

// Nothing reads the cold arrays during a step, so each substep only composes its sort
// order into one array, and the cold arrays move once, after the last substep.
bool stageComposeColdOrder(SystemState& s) {
  if (s.keysAlreadySorted) return false;
  // Not s.particles.size(): reorderHot swaps those arrays concurrently.
  const std::size_t n = s.keys.order.size();
  const std::uint32_t* order = s.keys.order.data();
  ColdOrder& cold = s.cold;
  if (!cold.pending) {
    cold.order.resize(n);
    std::uint32_t* composed = cold.order.data();
    forEachParticleChunk(n, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) composed[i] = order[i];
    });
    cold.pending = true;
    return true;
  }
  cold.spare.resize(n);
  const std::uint32_t* previous = cold.order.data();
  std::uint32_t* composed = cold.spare.data();
  forEachParticleChunk(n, [&](std::size_t begin, std::size_t end) {
    simd::gatherByIndex(previous, order + begin, composed + begin, end - begin);
  });
  cold.order.swap(cold.spare);
  return true;
}

// Beside reorderHot: it needs only the sorted keys (and not s.particles.size(), since
// reorderHot swaps those arrays meanwhile).
bool stageTiles(SystemState& s) {
  buildTiles(s.grid, s.keys, s.keys.order.size(), kTileTargetParticles, s.tiles);
  if (s.tileContacts.size() < s.tiles.size()) s.tileContacts.resize(s.tiles.size());
  // Buffers past the tiles keep their room for later steps but no contacts: what they held
  // names particles of an earlier order, perhaps gone.
  for (std::size_t t = s.tiles.size(); t < s.tileContacts.size(); ++t) s.tileContacts[t].clear();
  s.profile.tileCount = static_cast<std::uint32_t>(s.tiles.size());
  return true;
}

// After the last substep: cold arrays and the handle table follow the hot ones.
bool stageReorderCold(SystemState& s) {
  if (!s.cold.pending) return false;
  ParticleStore& p = s.particles;
  gatherCold(p, s.spare, std::span(s.cold.order.data(), p.size()), !s.groupsInHot);
  s.cold.pending = false;
  std::uint32_t* slotToIndex = s.particleHandles.indexData();
  const std::uint32_t* slot = p.slot.data();
  // Slots are unique, so chunks write disjoint entries.
  forEachParticleChunk(p.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) slotToIndex[slot[i]] = static_cast<std::uint32_t>(i);
  });
  return true;
}

}  // namespace surge::detail
