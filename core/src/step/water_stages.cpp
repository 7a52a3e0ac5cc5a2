// Water: static pressure, the pressure field (with gravity), the pressure and damping solve,
// wall particles, the velocity limit and the move.

#include "barrier.h"
#include "integrate.h"
#include "pressure.h"
#include "stage_helpers.h"
#include "stage_table.h"
#include "static_pressure.h"
#include "surge/parallel/tsan_sync.h"

namespace surge::detail {

// LiquidFun's iterations of the static pressure, Jacobi, from last substep's values.
bool stageStaticPressure(SystemState& s) {
  ParticleStore& p = s.particles;
  const std::size_t n = p.size();
  StaticPressureCache& cache = s.staticPressure;
  float* pressure = p.staticPressure.data();
  if (!cache.valid) {
    for (std::size_t i = 0; i < n; ++i) pressure[i] = 0.0f;
    cache.valid = true;
  }
  const SubstepConstants& c = s.substep;
  StaticPressureParams params;
  params.pressurePerWeight = s.def.staticPressureStrength * c.criticalPressure;
  params.maxPressure = c.maxPressure;
  params.relaxation = s.def.staticPressureRelaxation;
  cache.sums.resize(n);
  cache.next.resize(n);
  float* sums = cache.sums.data();
  for (std::int32_t iteration = 0; iteration < s.def.staticPressureIterations; ++iteration) {
    forEachParticleChunk(n, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) sums[i] = 0.0f;
    });
    forEachTileByParity(s.tiles.size(), [&](std::size_t t) {
      accumulateStaticPressure(s.tileContacts[t], p.flags.data(), pressure, sums);
    });
    forEachParticleChunk(n, [&](std::size_t begin, std::size_t end) {
      relaxStaticPressure(begin, end, p.flags.data(), p.weight.data(), sums, cache.next.data(), params);
    });
    p.staticPressure.swap(cache.next);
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
  params.maxPressure = c.maxPressure;
  // LiquidFun: powder and tensile particles have no weight-based pressure, and static
  // pressure adds to it.
  params.noPressureFlags = s.features & kNoWeightPressure;
  params.staticPressureFlag = s.features & kStaticPressureParticle;
  if (params.noPressureFlags != 0 || params.staticPressureFlag != 0) {
    params.flags = p.flags.data();
    params.staticPressure = p.staticPressure.data();
  }
  forEachParticleChunk(p.size(), [&](std::size_t begin, std::size_t end) {
    s.kernels->computePressureField(begin, end, p.weight.data(), s.pressure.data(), p.velocityX.data(),
                                    p.velocityY.data(), params);
  });
  return true;
}

bool stagePressureDamping(SystemState& s) {
  ParticleStore& p = s.particles;
  const SubstepConstants& c = s.substep;
  ContactSolveParams params;
  params.velocityPerPressure = c.velocityPerPressure;
  params.linearDamping = stableDampingStrength(s.def.dampingStrength);
  params.quadraticDamping = 1.0f / c.criticalVelocity;
  const bool wallShares = (s.features & kWallParticle) != 0;  // Wall bits set by the contact stage.
  std::size_t largestTile = 0;
  for (std::size_t t = 0; t < s.tiles.size(); ++t) largestTile = std::max(largestTile, s.tileContacts[t].size());
  reserveWorkerScratch(s.workers.solve, static_cast<std::size_t>(s.executor.threadCount()), largestTile);
  // The solve reads and writes a particle's two velocity components together: as pairs
  // that is one 8-byte access instead of two 4-byte ones, for the cost of two dense passes.
  s.velocityPairs.resize(2 * p.size());
  float* pairs = s.velocityPairs.data();
  forEachParticleChunk(p.size(), [&](std::size_t begin, std::size_t end) {
    packVelocityPairs(begin, end, p.velocityX.data(), p.velocityY.data(), pairs);
  });
  forEachTileByParity(s.tiles.size(), [&](std::size_t t) {
    AlignedArray<float>& scratch = s.workers.solve[currentWorker()];
    const parallel::TsanSlotScratch slotScratch(&scratch);
    s.kernels->solvePressureAndDampingPairs(s.tileContacts[t], s.pressure.data(), pairs, params, wallShares, scratch);
  });
  forEachParticleChunk(p.size(), [&](std::size_t begin, std::size_t end) {
    unpackVelocityPairs(begin, end, pairs, p.velocityX.data(), p.velocityY.data());
  });
  return true;
}

bool stageWall(SystemState& s) {
  ParticleStore& p = s.particles;
  forEachParticleChunk(p.size(), [&](std::size_t begin, std::size_t end) {
    stopWallParticles(begin, end, p.flags.data(), p.velocityX.data(), p.velocityY.data());
  });
  return true;
}

// |v| <= D / dt before the body collision and rigid groups (LiquidFun's order): motion is
// then at most D per substep, which is what bounds the coupling's search boxes.
bool stageLimitVelocity(SystemState& s) {
  ParticleStore& p = s.particles;
  forEachParticleChunk(p.size(), [&](std::size_t begin, std::size_t end) {
    s.kernels->limitVelocity(begin, end, p.velocityX.data(), p.velocityY.data(), s.substep.criticalVelocity);
  });
  return true;
}

constexpr std::size_t kLimitStage = stageIndex("limitVelocity");
static_assert(kLimitStage < kStageCount);

bool stageIntegrate(SystemState& s) {
  ParticleStore& p = s.particles;
  const SubstepConstants& c = s.substep;
  // Without a separate limit stage, the limit and the move are one pass.
  const bool limited = stageNeeded(kLimitStage, s.features);
  forEachParticleChunk(p.size(), [&](std::size_t begin, std::size_t end) {
    if (limited) {
      s.kernels->move(begin, end, p.positionX.data(), p.positionY.data(), p.velocityX.data(), p.velocityY.data(), c.dt);
    } else {
      s.kernels->limitVelocityAndMove(begin, end, p.positionX.data(), p.positionY.data(), p.velocityX.data(),
                                      p.velocityY.data(), c.dt, c.criticalVelocity);
    }
  });
  if (!s.barrier.hits.empty()) restoreBarrierHits(s);  // Barriers change velocities for the move only.
  return true;
}

}  // namespace surge::detail
