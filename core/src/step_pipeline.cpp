// The step: per-step bookkeeping, then the substep job graph (built once, re-run).
//
//   cellKeys -> sort -> reorderHot, tiles -> contacts -> weights -> pressureField
//                  \                            -> pressureDamping -> wall -> integrate
//                   -> composeColdOrder (concurrent with the rest; the cold arrays - slots,
//                      groups, colours ... - are reordered once, after the last substep)
//
// Every loop uses fixed chunks or tiles that depend on the data only, and every sum runs
// in a fixed order, so the state after a step is the same bits for any thread count.

#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "body_solve.h"
#include "color_mixing.h"
#include "contacts.h"
#include "integrate.h"
#include "material_forces.h"
#include "pressure.h"
#include "stage_table.h"
#include "static_pressure.h"
#include "surge/parallel/parallel_for.h"
#include "surge/parallel/tsan_sync.h"
#include "surge/simd/gather.h"
#include "system_state.h"

namespace surge::detail {
namespace {

constexpr std::size_t kParticleChunk = 16384;
constexpr std::size_t kReservedContactsPerParticle = 8;

// Runs f with the lane set the state selects.
template <class F>
void withLanes(bool useSimd, F&& f) {
#if SURGE_SIMD
  if (useSimd) {
    f(simd::WideLanes{});
    return;
  }
#else
  (void)useSimd;
#endif
  f(simd::ScalarLanes{});
}

// Times one stage into the profile, if it is needed.
template <class F>
void runStage(SystemState& s, Stage stage, F&& body) {
  if (!stageNeeded(stage, s.features)) return;
  const auto start = std::chrono::steady_clock::now();
  const bool ran = body();
  const auto stop = std::chrono::steady_clock::now();
  if (!ran) return;
  const auto index = static_cast<std::size_t>(stage);
  s.profile.stageMilliseconds[index] += std::chrono::duration<double, std::milli>(stop - start).count();
  s.profile.stageRuns[index] += 1;
}

// Even tiles in parallel, then odd tiles: tiles of one parity share no particle.
template <class F>
void forEachTileByParity(std::size_t tileCount, F&& f) {
  for (std::size_t parity = 0; parity < 2; ++parity) {
    const std::size_t tasks = (tileCount + 1 - parity) / 2;
    parallel::forEachTask(tasks, [&](std::size_t task) { f(2 * task + parity); });
  }
}

bool sameGrid(const CellGrid& a, const CellGrid& b) {
  return a.inverseCellSize == b.inverseCellSize && a.minRow == b.minRow && a.minColumn == b.minColumn &&
         a.rowStride == b.rowStride && a.keyBits == b.keyBits && a.narrowKeys == b.narrowKeys;
}

bool stageCellKeys(SystemState& s) {
  ParticleStore& p = s.particles;
  const CellGrid lastGrid = s.grid;
  s.grid = computeCellGrid(p.positionX.span(), p.positionY.span(), s.substep.diameter);
  // Keys compare only within one grid (the particles' bounding box sets it).
  s.previousKeysUsable = s.lastSortKeysValid && s.grid.narrowKeys && sameGrid(lastGrid, s.grid) &&
                         s.keys.narrow.size() == p.size() + 1;
  if (s.previousKeysUsable) s.keys.narrow.swap(s.previousKeys);
  withLanes(s.useSimd, [&](auto lanes) {
    s.keysWereSorted = computeCellKeys<decltype(lanes)>(s.grid, p.positionX.span(), p.positionY.span(), s.keys);
  });
  return true;
}

// Sorting all keys when more than 1/4 of them changed cell (not tuned: on the 100k water
// box about 5% change per substep, on the 10k dam break about 25%, on the 100k dam break
// about half once it flows).
inline constexpr std::size_t kResortMaxMovedFraction = 4;

bool stageSort(SystemState& s) {
  // Either way the keys end up sorted with the particles in that order.
  s.lastSortKeysValid = s.grid.narrowKeys;
  if (s.keysWereSorted) return false;
  const std::size_t n = s.particles.size();
  if (s.previousKeysUsable) {
    bool resorted = false;
    withLanes(s.useSimd, [&](auto lanes) {
      resorted = resortChangedKeys<decltype(lanes)>(s.keys.narrow, s.previousKeys.span(),
                                                     std::span(s.keys.order.data(), n), s.grid.keyBits,
                                                     kResortMaxMovedFraction, s.sorter, s.resortScratch);
    });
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
  if (s.keysWereSorted) return false;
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
    // Serial: the writes scatter over the whole array, so threads would share cache lines.
    for (std::size_t i = 0; i < n; ++i) newIndex[order[i]] = static_cast<std::uint32_t>(i);
    remapPairs(s.pairs, s.newIndexOfOld.span());
    remapTriads(s.triads, s.newIndexOfOld.span());
  }
  return true;
}

// Nothing reads the cold arrays during a step, so they are reordered once per step: each
// substep only composes its sort order into `coldOrder` (one array instead of five).
bool stageComposeColdOrder(SystemState& s) {
  if (s.keysWereSorted) return false;
  // Not s.particles.size(): reorderHot swaps those arrays concurrently.
  const std::size_t n = s.keys.order.size();
  const std::uint32_t* order = s.keys.order.data();
  if (!s.coldPending) {
    s.coldOrder.resize(n);
    std::uint32_t* composed = s.coldOrder.data();
    parallel::forEachChunk(n, kParticleChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
      for (std::size_t i = begin; i < end; ++i) composed[i] = order[i];
    });
    s.coldPending = true;
    return true;
  }
  s.coldOrderSpare.resize(n);
  const std::uint32_t* previous = s.coldOrder.data();
  std::uint32_t* composed = s.coldOrderSpare.data();
  parallel::forEachChunk(n, kParticleChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
    simd::gatherByIndex(previous, order + begin, composed + begin, end - begin);
  });
  s.coldOrder.swap(s.coldOrderSpare);
  return true;
}

// After the last substep: cold arrays and the handle table follow the hot ones.
bool stageReorderCold(SystemState& s) {
  if (!s.coldPending) return false;
  ParticleStore& p = s.particles;
  gatherCold(p, s.spare, std::span(s.coldOrder.data(), p.size()), !s.groupsInHot);
  s.coldPending = false;
  std::uint32_t* slotToIndex = s.particleHandles.indexData();
  const std::uint32_t* slot = p.slot.data();
  // Slots are unique, so chunks write disjoint entries.
  parallel::forEachChunk(p.size(), kParticleChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t i = begin; i < end; ++i) slotToIndex[slot[i]] = static_cast<std::uint32_t>(i);
  });
  return true;
}

// Beside reorderHot: it needs only the sorted keys (and not s.particles.size(), since
// reorderHot swaps those arrays meanwhile).
bool stageTiles(SystemState& s) {
  buildTiles(s.grid, s.keys, s.keys.order.size(), kTileTargetParticles, s.tiles);
  if (s.tileContacts.size() < s.tiles.size()) s.tileContacts.resize(s.tiles.size());
  s.profile.tileCount = static_cast<std::uint32_t>(s.tiles.size());
  return true;
}

bool stageContacts(SystemState& s) {
  ParticleStore& p = s.particles;
  const std::uint32_t* wallFlags = (s.features & kWallParticle) ? p.flags.data() : nullptr;
  ContactInputs inputs{p.positionX.data(), p.positionY.data(), s.substep.diameter, wallFlags};
  // Colour mixing and tension act on wall-wall contacts too, so those keep them.
  inputs.skipWallPairs = wallFlags != nullptr && s.staticWeightsValid &&
                         !(s.features & (kColorMixingParticle | kTensileParticle));
  s.wallPairsSkipped = inputs.skipWallPairs;
  // The search output is scratch: one buffer per worker thread is enough, and which
  // thread searches a tile does not change the tile's result.
  const auto workers = static_cast<std::size_t>(s.executor.threadCount());
  if (s.threadScratch.size() < workers) s.threadScratch.resize(workers);
  // Every worker's scratch gets room for kReservedContactsPerParticle per particle of the
  // largest tile, and all keep the same capacity, so whether one grows does not depend on
  // which worker happened to search which tile.
  std::size_t largestTileRoom = 0;
  for (const Tile& tile : s.tiles)
    largestTileRoom = std::max<std::size_t>(largestTileRoom, kReservedContactsPerParticle * (tile.end - tile.begin));
  std::size_t scratchCapacity = s.threadScratch.front().a.capacity();
  for (const SearchHits& scratch : s.threadScratch)
    scratchCapacity = std::max(scratchCapacity, scratch.a.capacity());
  if (largestTileRoom > scratchCapacity)  // Grow with headroom, as AlignedArray::reserve does.
    scratchCapacity = std::max(largestTileRoom + largestTileRoom / 4, scratchCapacity + scratchCapacity / 2);
  for (SearchHits& scratch : s.threadScratch) scratch.reserveExact(scratchCapacity);
  withLanes(s.useSimd, [&](auto lanes) {
    parallel::forEachTask(s.tiles.size(), [&](std::size_t t) {
      const int worker = tbb::this_task_arena::current_thread_index();
      SearchHits& scratch = s.threadScratch[static_cast<std::size_t>(worker)];
      const parallel::TsanSlotScratch slotScratch(&scratch);
      // Room up front (a no-op once the buffer is that big), so buffers rarely grow
      // contact by contact as the flow changes.
      // Every tile gets the room of the largest (rows move between tiles as the flow
      // changes, so sizing each by its own particles would keep reallocating).
      s.tileContacts[t].reserve(largestTileRoom);
      if (wallFlags != nullptr) s.tileContacts[t].reserveWallBits(largestTileRoom);
      findTileContacts<decltype(lanes)>(s.grid, s.keys, inputs, s.tiles[t], scratch, s.tileContacts[t]);
    });
  });
  std::uint64_t total = 0;
  for (std::size_t t = 0; t < s.tiles.size(); ++t) total += s.tileContacts[t].realCount;
  s.profile.contactCount = total;
  return true;
}

// The view of the particles a BodyCoupling gets in this substep.
SubstepParticles substepParticles(SystemState& s) {
  ParticleStore& p = s.particles;
  const std::size_t n = p.size();
  SubstepParticles view = SubstepParticlesAccess::make(s);
  view.positionX = std::span<const float>(p.positionX.data(), n);
  view.positionY = std::span<const float>(p.positionY.data(), n);
  view.velocityX = std::span<float>(p.velocityX.data(), n);
  view.velocityY = std::span<float>(p.velocityY.data(), n);
  view.flags = std::span<const std::uint32_t>(p.flags.data(), n);
  view.dt = s.substep.dt;
  view.diameter = s.substep.diameter;
  view.particleMass = s.substep.particleMass;
  view.substep = s.substepIndex;
  return view;
}

// Runs beside the particle contact search: both only read the sorted positions.
bool stageBodyContacts(SystemState& s) {
  s.coupling->findContacts(substepParticles(s), s.bodies, s.bodyContacts);
  s.profile.bodyContactCount = s.bodyContacts.size();
  return true;
}

BodySolveParams bodySolveParams(const SystemState& s) {
  const SubstepConstants& c = s.substep;
  BodySolveParams params;
  params.velocityPerPressure = c.dt / (s.def.density * c.diameter);
  params.pressurePerWeight = s.def.pressureStrength * c.criticalPressure;
  params.linearDamping = s.def.dampingStrength;
  params.quadraticDamping = 1.0f / c.criticalVelocity;
  params.particleInverseMass = 1.0f / c.particleMass;
  return params;
}

ParticleArrays particleArrays(SystemState& s) {
  ParticleStore& p = s.particles;
  return {p.positionX.data(), p.positionY.data(), p.velocityX.data(), p.velocityY.data(), p.flags.data()};
}

bool stageBodyPressure(SystemState& s) {
  solveBodyPressure(s.bodyContacts, s.pressure.data(), particleArrays(s), s.bodies, bodySolveParams(s));
  return true;
}

bool stageBodyDamping(SystemState& s) {
  solveBodyDamping(s.bodyContacts, particleArrays(s), s.bodies, bodySolveParams(s));
  return true;
}

// LiquidFun's order: velocity limit, then the continuous check (motion is then at most D
// per substep, which is what bounds the coupling's search boxes).
bool stageBodyCollision(SystemState& s) {
  ParticleStore& p = s.particles;
  withLanes(s.useSimd, [&](auto lanes) {
    parallel::forEachChunk(p.size(), kParticleChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
      limitVelocity<decltype(lanes)>(begin, end, p.velocityX.data(), p.velocityY.data(), s.substep.criticalVelocity);
    });
  });
  SubstepParticles view = substepParticles(s);
  s.coupling->collide(view, s.bodies);
  return true;
}

bool stageWeights(SystemState& s) {
  ParticleStore& p = s.particles;
  float* weight = p.weight.data();
  const bool walls = (s.features & kWallParticle) != 0;
  // When the search skipped wall-wall pairs, their stored weights are the starting point
  // (not otherwise: colour mixing and tension keep those pairs, which would count twice).
  const float* start = s.wallPairsSkipped ? p.staticWeight.data() : nullptr;
  parallel::forEachChunk(p.size(), kParticleChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t i = begin; i < end; ++i) weight[i] = start != nullptr ? start[i] : 0.0f;
  });
  forEachTileByParity(s.tiles.size(), [&](std::size_t t) { accumulateWeights(s.tileContacts[t], weight); });
  if (s.features & kFeatureBodies) addBodyContactWeights(s.bodyContacts, weight);
  if (walls && !s.staticWeightsValid) {
    // This substep still found wall-wall pairs: keep their weights for the next ones.
    float* fixed = p.staticWeight.data();
    parallel::forEachChunk(p.size(), kParticleChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
      for (std::size_t i = begin; i < end; ++i) fixed[i] = 0.0f;
    });
    forEachTileByParity(s.tiles.size(),
                        [&](std::size_t t) { accumulateWallPairWeights(s.tileContacts[t], p.flags.data(), fixed); });
    s.staticWeightsValid = true;
  }
  return true;
}

MaterialParams materialParams(const SystemState& s) {
  const SubstepConstants& c = s.substep;
  const ParticleSystemDef& d = s.def;
  MaterialParams m;
  m.viscousStrength = d.viscousStrength;
  m.powderImpulse = d.powderStrength * c.criticalVelocity;
  m.repulsiveImpulse = d.repulsiveStrength * c.criticalVelocity;
  m.tensionPressure = d.surfaceTensionPressureStrength * c.criticalVelocity;
  m.tensionNormal = d.surfaceTensionNormalStrength * c.criticalVelocity;
  m.maxVelocityChange = 0.5f * c.criticalVelocity;
  m.ejectionPerDepth = d.ejectionStrength / c.dt;
  return m;
}

bool wallShares(const SystemState& s) { return (s.features & kWallParticle) != 0; }

// Solid groups that changed get their depth, from this substep's contacts.
bool stageDepth(SystemState& s) {
  if (!s.anySolidStale) return false;
  ParticleStore& p = s.particles;
  computeSolidDepth(std::span<const ContactBuffer>(s.tileContacts.data(), s.tiles.size()), p.group.span(),
                    s.staleSolidGroups, s.substep.diameter, p.depth.span(), s.depthScratch);
  for (std::size_t g = 0; g < s.staleSolidGroups.size(); ++g) {
    if (s.staleSolidGroups[g]) s.groups[g].depthStale = false, s.staleSolidGroups[g] = 0;
  }
  s.anySolidStale = false;
  return true;
}

// One pass over the contacts lists, per tile, the contacts of each material stage, so a
// material that is a small part of the scene does not walk every contact.
bool stageMaterialContacts(SystemState& s) {
  ParticleStore& p = s.particles;
  if (s.tileMaterials.size() < s.tiles.size()) s.tileMaterials.resize(s.tiles.size());
  const bool solids = (s.features & kFeatureSolidGroups) != 0;
  parallel::forEachTask(s.tiles.size(), [&](std::size_t t) {
    listMaterialContacts(s.tileContacts[t], p.flags.data(), p.group.data(), solids ? p.depth.data() : nullptr,
                         s.features, s.tileMaterials[t]);
  });
  return true;
}

bool stageViscous(SystemState& s) {
  ParticleStore& p = s.particles;
  const MaterialParams m = materialParams(s);
  forEachTileByParity(s.tiles.size(), [&](std::size_t t) {
    solveViscous(s.tileContacts[t], p.flags.data(), p.velocityX.data(), p.velocityY.data(), m, wallShares(s),
                 ContactSelection::of(s.tileMaterials[t].viscous));
  });
  return true;
}

bool stageRepulsive(SystemState& s) {
  ParticleStore& p = s.particles;
  const MaterialParams m = materialParams(s);
  forEachTileByParity(s.tiles.size(), [&](std::size_t t) {
    solveRepulsive(s.tileContacts[t], p.flags.data(), p.group.data(), p.velocityX.data(), p.velocityY.data(), m,
                   wallShares(s), ContactSelection::of(s.tileMaterials[t].repulsive));
  });
  return true;
}

bool stagePowder(SystemState& s) {
  ParticleStore& p = s.particles;
  const MaterialParams m = materialParams(s);
  forEachTileByParity(s.tiles.size(), [&](std::size_t t) {
    solvePowder(s.tileContacts[t], p.flags.data(), p.velocityX.data(), p.velocityY.data(), m, wallShares(s),
                ContactSelection::of(s.tileMaterials[t].powder));
  });
  return true;
}

bool stageTensile(SystemState& s) {
  ParticleStore& p = s.particles;
  const std::size_t n = p.size();
  s.tensionX.resize(n), s.tensionY.resize(n);
  float* tx = s.tensionX.data();
  float* ty = s.tensionY.data();
  parallel::forEachChunk(n, kParticleChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t i = begin; i < end; ++i) tx[i] = 0.0f, ty[i] = 0.0f;
  });
  forEachTileByParity(s.tiles.size(),
                      [&](std::size_t t) {
                        accumulateTension(s.tileContacts[t], p.flags.data(), tx, ty,
                                          ContactSelection::of(s.tileMaterials[t].tensile));
                      });
  const MaterialParams m = materialParams(s);
  forEachTileByParity(s.tiles.size(), [&](std::size_t t) {
    solveTension(s.tileContacts[t], p.flags.data(), p.weight.data(), tx, ty, p.velocityX.data(), p.velocityY.data(), m,
                 wallShares(s), ContactSelection::of(s.tileMaterials[t].tensile));
  });
  return true;
}

bool stageEjection(SystemState& s) {
  ParticleStore& p = s.particles;
  const MaterialParams m = materialParams(s);
  forEachTileByParity(s.tiles.size(), [&](std::size_t t) {
    solveEjection(s.tileContacts[t], p.group.data(), p.depth.data(), p.velocityX.data(), p.velocityY.data(), m,
                  wallShares(s), ContactSelection::of(s.tileMaterials[t].ejection));
  });
  return true;
}

// Colours are cold: a current particle's colour is at coldOrder[i] once this step has
// sorted (composeColdOrder of this substep has run), else at i.
bool stageColorMixing(SystemState& s) {
  ParticleStore& p = s.particles;
  const std::uint32_t* coldIndex = s.coldPending ? s.coldOrder.data() : nullptr;
  const std::int32_t k = colorMixingFactor(s.def.colorMixingStrength);
  forEachTileByParity(s.tiles.size(), [&](std::size_t t) {
    mixColors(s.tileContacts[t], p.flags.data(), coldIndex, p.color.data(), k);
  });
  return true;
}

// Pairs and triads are solved serially in creation order (LiquidFun's Gauss-Seidel); they
// are few next to the contacts.
bool stageElastic(SystemState& s) {
  if (s.triads.size() == 0) return false;
  ParticleStore& p = s.particles;
  solveElastic(s.triads, p.positionX.data(), p.positionY.data(), p.velocityX.data(), p.velocityY.data(), s.substep.dt,
               s.def.elasticStrength);
  return true;
}

bool stageSpring(SystemState& s) {
  if (s.pairs.size() == 0) return false;
  ParticleStore& p = s.particles;
  solveSprings(s.pairs, p.positionX.data(), p.positionY.data(), p.velocityX.data(), p.velocityY.data(), s.substep.dt,
               s.def.springStrength);
  return true;
}

// LiquidFun's iterations of the static pressure, Jacobi, from last substep's values.
bool stageStaticPressure(SystemState& s) {
  ParticleStore& p = s.particles;
  const std::size_t n = p.size();
  float* pressure = p.staticPressure.data();
  if (!s.staticPressureValid) {
    for (std::size_t i = 0; i < n; ++i) pressure[i] = 0.0f;
    s.staticPressureValid = true;
  }
  const SubstepConstants& c = s.substep;
  StaticPressureParams params;
  params.pressurePerWeight = s.def.staticPressureStrength * c.criticalPressure;
  params.maxPressure = 0.25f * c.criticalPressure;
  params.relaxation = s.def.staticPressureRelaxation;
  s.staticPressureSums.resize(n), s.staticPressureNext.resize(n);
  float* sums = s.staticPressureSums.data();
  for (std::int32_t iteration = 0; iteration < s.def.staticPressureIterations; ++iteration) {
    parallel::forEachChunk(n, kParticleChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
      for (std::size_t i = begin; i < end; ++i) sums[i] = 0.0f;
    });
    forEachTileByParity(s.tiles.size(), [&](std::size_t t) {
      accumulateStaticPressure(s.tileContacts[t], p.flags.data(), pressure, sums);
    });
    parallel::forEachChunk(n, kParticleChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
      relaxStaticPressure(begin, end, p.flags.data(), p.weight.data(), sums, s.staticPressureNext.data(), params);
    });
    p.staticPressure.swap(s.staticPressureNext);
    pressure = p.staticPressure.data();
  }
  return true;
}

bool stagePressureField(SystemState& s) {
  ParticleStore& p = s.particles;
  const SubstepConstants& c = s.substep;
  s.pressure.resize(p.size());
  PressureFieldParams params;
  params.gravityVelocityX = c.dt * s.def.gravityScale * s.def.gravity.x;
  params.gravityVelocityY = c.dt * s.def.gravityScale * s.def.gravity.y;
  params.pressurePerWeight = s.def.pressureStrength * c.criticalPressure;
  params.maxPressure = 0.25f * c.criticalPressure;
  withLanes(s.useSimd, [&](auto lanes) {
    parallel::forEachChunk(p.size(), kParticleChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
      computePressureField<decltype(lanes)>(begin, end, p.weight.data(), s.pressure.data(), p.velocityX.data(),
                                            p.velocityY.data(), params);
    });
  });
  // LiquidFun: powder and tensile particles have no weight-based pressure (their own
  // forces replace it), and static pressure adds to it.
  constexpr std::uint32_t kNoPressure = kPowderParticle | kTensileParticle;
  const bool noPressure = (s.features & kNoPressure) != 0;
  const bool staticPressure = (s.features & kStaticPressureParticle) != 0;
  if (noPressure || staticPressure) {
    const std::uint32_t* flags = p.flags.data();
    const float* extra = p.staticPressure.data();
    float* pressure = s.pressure.data();
    parallel::forEachChunk(p.size(), kParticleChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
      for (std::size_t i = begin; i < end; ++i) {
        if (noPressure && (flags[i] & kNoPressure)) pressure[i] = 0.0f;
        if (staticPressure && (flags[i] & kStaticPressureParticle)) pressure[i] += extra[i];
      }
    });
  }
  return true;
}

bool stagePressureDamping(SystemState& s) {
  ParticleStore& p = s.particles;
  const SubstepConstants& c = s.substep;
  ContactSolveParams params;
  params.velocityPerPressure = c.dt / (s.def.density * c.diameter);
  params.linearDamping = s.def.dampingStrength;
  params.quadraticDamping = 1.0f / c.criticalVelocity;
  const bool wallShares = (s.features & kWallParticle) != 0;  // Shares set by the contact stage.
  const auto workers = static_cast<std::size_t>(s.executor.threadCount());
  if (s.solveScratch.size() < workers) s.solveScratch.resize(workers);
  // Every worker gets room for the largest tile, so whether one grows does not depend on
  // which worker happened to take which tile.
  std::size_t largestTile = 0;
  for (std::size_t t = 0; t < s.tiles.size(); ++t) largestTile = std::max(largestTile, s.tileContacts[t].size());
  for (AlignedArray<float>& scratch : s.solveScratch) scratch.reserve(largestTile);
  // The solve reads and writes a particle's two velocity components together: as pairs
  // that is one 8-byte access instead of two 4-byte ones (measured: the damping sweep
  // alone 1.9 -> 1.2 ms on the 100k water box, one thread). Packing costs two dense passes.
  s.velocityPairs.resize(2 * p.size());
  float* pairs = s.velocityPairs.data();
  parallel::forEachChunk(p.size(), kParticleChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
    packVelocityPairs(begin, end, p.velocityX.data(), p.velocityY.data(), pairs);
  });
  withLanes(s.useSimd, [&](auto lanes) {
    forEachTileByParity(s.tiles.size(), [&](std::size_t t) {
      const auto worker = static_cast<std::size_t>(tbb::this_task_arena::current_thread_index());
      const parallel::TsanSlotScratch slotScratch(&s.solveScratch[worker]);
      solvePressureAndDampingPairs<decltype(lanes)>(s.tileContacts[t], s.pressure.data(), pairs, params, wallShares,
                                                    s.solveScratch[worker]);
    });
  });
  parallel::forEachChunk(p.size(), kParticleChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
    unpackVelocityPairs(begin, end, pairs, p.velocityX.data(), p.velocityY.data());
  });
  return true;
}

bool stageWall(SystemState& s) {
  ParticleStore& p = s.particles;
  parallel::forEachChunk(p.size(), kParticleChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
    stopWallParticles(begin, end, p.flags.data(), p.velocityX.data(), p.velocityY.data());
  });
  return true;
}

// LiquidFun's order: velocity limit, continuous collision, then rigid motion.
bool stageRigid(SystemState& s) {
  ParticleStore& p = s.particles;
  if (!(s.features & kFeatureBodies)) {  // Otherwise the body collision stage limited them.
    withLanes(s.useSimd, [&](auto lanes) {
      parallel::forEachChunk(p.size(), kParticleChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
        limitVelocity<decltype(lanes)>(begin, end, p.velocityX.data(), p.velocityY.data(), s.substep.criticalVelocity);
      });
    });
  }
  solveRigidGroups(p.group.span(), s.rigidIndex, s.rigidCount, p.flags.data(), p.positionX.data(), p.positionY.data(),
                   p.velocityX.data(), p.velocityY.data(), s.substep.dt, s.rigidSums, s.rigidMotions);
  return true;
}

bool stageIntegrate(SystemState& s) {
  ParticleStore& p = s.particles;
  const SubstepConstants& c = s.substep;
  // Limited already by the body collision or the rigid stage.
  const bool limited = (s.features & (kFeatureBodies | kFeatureRigidGroups)) != 0;
  withLanes(s.useSimd, [&](auto lanes) {
    parallel::forEachChunk(p.size(), kParticleChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
      if (limited) {
        move<decltype(lanes)>(begin, end, p.positionX.data(), p.positionY.data(), p.velocityX.data(),
                              p.velocityY.data(), c.dt);
      } else {
        limitVelocityAndMove<decltype(lanes)>(begin, end, p.positionX.data(), p.positionY.data(), p.velocityX.data(),
                                              p.velocityY.data(), c.dt, c.criticalVelocity);
      }
    });
  });
  return true;
}

void buildSubstepGraph(SystemState& s) {
  parallel::JobGraph& g = s.substepGraph;
  auto job = [&](const char* name, Stage stage, bool (*body)(SystemState&)) {
    return g.add(name, [&s, stage, body] { runStage(s, stage, [&] { return body(s); }); });
  };
  const auto keys = job("cellKeys", Stage::kCellKeys, stageCellKeys);
  const auto sort = job("sort", Stage::kSort, stageSort);
  const auto reorderHot = job("reorderHot", Stage::kReorder, stageReorderHot);
  const auto reorderCold = job("composeColdOrder", Stage::kReorderCold, stageComposeColdOrder);
  const auto tiles = job("tiles", Stage::kTiles, stageTiles);
  const auto contacts = job("contacts", Stage::kContacts, stageContacts);
  const auto bodyContacts = job("bodyContacts", Stage::kBodyContacts, stageBodyContacts);
  const auto weights = job("weights", Stage::kWeights, stageWeights);
  const auto depth = job("depth", Stage::kDepth, stageDepth);
  const auto materialContacts = job("materialContacts", Stage::kMaterialContacts, stageMaterialContacts);
  const auto viscous = job("viscous", Stage::kViscous, stageViscous);
  const auto repulsive = job("repulsive", Stage::kRepulsive, stageRepulsive);
  const auto powder = job("powder", Stage::kPowder, stagePowder);
  const auto tensile = job("tensile", Stage::kTensile, stageTensile);
  const auto ejection = job("ejection", Stage::kEjection, stageEjection);
  const auto colorMixing = job("colorMixing", Stage::kColorMixing, stageColorMixing);
  const auto staticPressure = job("staticPressure", Stage::kStaticPressure, stageStaticPressure);
  const auto field = job("pressureField", Stage::kPressureField, stagePressureField);
  const auto bodyPressure = job("bodyPressure", Stage::kBodyPressure, stageBodyPressure);
  const auto solve = job("pressureDamping", Stage::kPressureDamping, stagePressureDamping);
  const auto bodyDamping = job("bodyDamping", Stage::kBodyDamping, stageBodyDamping);
  const auto elastic = job("elastic", Stage::kElastic, stageElastic);
  const auto spring = job("spring", Stage::kSpring, stageSpring);
  const auto wall = job("wall", Stage::kWall, stageWall);
  const auto bodyCollision = job("bodyCollision", Stage::kBodyCollision, stageBodyCollision);
  const auto rigid = job("rigid", Stage::kRigid, stageRigid);
  const auto integrate = job("integrate", Stage::kIntegrate, stageIntegrate);
  g.depend(sort, keys);
  g.depend(reorderHot, sort);
  g.depend(reorderCold, sort);
  g.depend(tiles, sort);
  g.depend(contacts, tiles);
  g.depend(contacts, reorderHot);
  g.depend(bodyContacts, reorderHot);
  g.depend(weights, contacts);
  g.depend(weights, bodyContacts);
  // Material stages in LiquidFun's order; each updates velocities in place.
  g.depend(depth, weights);
  g.depend(materialContacts, depth);
  g.depend(viscous, materialContacts);
  g.depend(repulsive, viscous);
  g.depend(powder, repulsive);
  g.depend(tensile, powder);
  g.depend(ejection, tensile);
  g.depend(staticPressure, ejection);
  g.depend(field, staticPressure);
  // Colours only: beside the velocity stages, once the cold order of this substep is known.
  g.depend(colorMixing, contacts);
  g.depend(colorMixing, reorderCold);
  g.depend(bodyPressure, field);
  g.depend(solve, bodyPressure);
  g.depend(bodyDamping, solve);
  g.depend(elastic, bodyDamping);
  g.depend(spring, elastic);
  g.depend(wall, spring);
  g.depend(bodyCollision, wall);
  g.depend(rigid, bodyCollision);
  g.depend(integrate, rigid);
}

// OR and AND of flags; no member initialisers, so many chunk results stay on reduceChunks' stack.
struct FlagSums {
  std::uint32_t any, all;
};

// Per-step: OR of all flags, plus pseudo-flags; and whether all particles' flags are equal.
std::uint32_t collectFeatures(SystemState& s) {
  const std::uint32_t* flags = s.particles.flags.data();
  const FlagSums sums = parallel::reduceChunks(
      s.particles.size(), kParticleChunk, FlagSums{0u, ~0u},
      [&](std::size_t begin, std::size_t end) {
        FlagSums f{0u, ~0u};
        for (std::size_t i = begin; i < end; ++i) f.any |= flags[i], f.all &= flags[i];
        return f;
      },
      [](FlagSums a, FlagSums b) { return FlagSums{a.any | b.any, a.all & b.all}; });
  s.uniformFlags = s.particles.size() == 0 || sums.any == sums.all;
  std::uint32_t features = sums.any;
  if (s.finiteLifetimeCount > 0 && s.def.destroyByAge) features |= kFeatureLifetime;
  if (s.coupling != nullptr) features |= kFeatureBodies;
  for (const GroupRecord& group : s.groups) {
    if (!group.alive) continue;
    if (group.groupFlags & kSolidParticleGroup) features |= kFeatureSolidGroups;
    if (group.groupFlags & kRigidParticleGroup) features |= kFeatureRigidGroups;
  }
  return features;
}

// Per-step tables of the solid and rigid groups, by group slot.
void collectGroupTables(SystemState& s) {
  const std::size_t groups = s.groups.size();
  s.staleSolidGroups.assign(groups, 0);
  s.rigidIndex.assign(groups, -1);
  s.anySolidStale = false;
  s.rigidCount = 0;
  for (std::size_t g = 0; g < groups; ++g) {
    const GroupRecord& group = s.groups[g];
    if (!group.alive) continue;
    if ((group.groupFlags & kSolidParticleGroup) && group.depthStale) s.staleSolidGroups[g] = 1, s.anySolidStale = true;
    if (group.groupFlags & kRigidParticleGroup) s.rigidIndex[g] = static_cast<std::int32_t>(s.rigidCount++);
  }
}

bool stageLifetimes(SystemState& s, float timeStep) {
  ParticleStore& p = s.particles;
  float* lifetime = p.lifetime.data();
  std::uint32_t* flags = p.flags.data();
  // Lifetimes are multiples of the granularity; less than half of one left is none (this
  // absorbs the rounding of summing float steps).
  const float expired = 0.5f * s.def.lifetimeGranularity;
  parallel::forEachChunk(p.size(), kParticleChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t i = begin; i < end; ++i) {
      if (!std::isfinite(lifetime[i])) continue;
      lifetime[i] -= timeStep;
      if (lifetime[i] < expired) flags[i] |= kZombieParticle;
    }
  });
  s.features |= kZombieParticle;  // Conservative: the zombie stage checks.
  return true;
}

bool stageZombies(SystemState& s) {
  ParticleStore& p = s.particles;
  s.keep.resize(p.size());
  const std::uint32_t* flags = p.flags.data();
  std::uint8_t* keep = s.keep.data();
  parallel::forEachChunk(p.size(), kParticleChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t i = begin; i < end; ++i) keep[i] = (flags[i] & kZombieParticle) ? 0 : 1;
  });
  removeParticles(s, s.keep.span());
  return true;
}

}  // namespace

void runStep(SystemState& s, float timeStep, std::int32_t iterations) {
  const auto start = std::chrono::steady_clock::now();
  s.profile = StepProfile{};
  s.profile.substeps = static_cast<std::uint32_t>(iterations);
  if (s.substepGraph.size() == 0) buildSubstepGraph(s);
  s.executor.run([&] {
    // First, so a coupling that refuses its bodies (it throws) leaves the particles as they were.
    if (s.coupling != nullptr) s.coupling->beginStep(timeStep, s.bodies);
    s.features = collectFeatures(s);
    runStage(s, Stage::kLifetimes, [&] { return stageLifetimes(s, timeStep); });
    runStage(s, Stage::kZombies, [&] { return stageZombies(s); });
    // Removing zombies can drop flags from the scene; otherwise the features stand.
    if (s.profile.runs(Stage::kZombies) > 0) s.features = collectFeatures(s);
    s.groupsInHot = (s.features & kFeaturesReadingGroups) != 0;
    if (!(s.features & kStaticPressureParticle)) s.staticPressureValid = false;  // Not kept in order.
    if (!(s.features & kWallParticle)) s.staticWeightsValid = false;             // Not kept in order either.
    if (s.features & (kFeatureSolidGroups | kFeatureRigidGroups)) collectGroupTables(s);
    s.substep.dt = timeStep / static_cast<float>(iterations);
    s.substep.diameter = 2.0f * s.def.radius;
    s.substep.criticalVelocity = s.substep.diameter / s.substep.dt;
    s.substep.criticalPressure = s.def.density * s.substep.criticalVelocity * s.substep.criticalVelocity;
    const float stride = 0.75f * s.substep.diameter;  // LiquidFun's particle stride.
    s.substep.particleMass = s.def.density * stride * stride;
    try {
      for (std::int32_t k = 0; k < iterations; ++k) {
        s.substepIndex = static_cast<std::uint32_t>(k);
        s.substepGraph.run(s.executor);
      }
      if (s.coupling != nullptr) s.coupling->endStep(s.bodies);
    } catch (...) {
      // A coupling that throws mid-step: the cold arrays and handles still catch up with
      // the hot ones, so the system stays consistent (if part-way through the step).
      stageReorderCold(s);
      throw;
    }
    runStage(s, Stage::kReorderCold, [&] { return stageReorderCold(s); });
  });
  s.time += timeStep;
  s.profile.particleCount = static_cast<std::uint32_t>(s.particles.size());
  s.profile.totalMilliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace surge::detail
