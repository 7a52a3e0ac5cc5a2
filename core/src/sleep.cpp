#include "sleep.h"

#include <algorithm>
#include <cmath>

#include "step/stage_helpers.h"
#include "system_state.h"

namespace surge::detail {
namespace {

// A body faster than the tolerances (a static body never is; a Box2D body asleep is not).
bool anyBodyMoving(const SystemState& s) {
  const CoupledBodies& b = s.bodies;
  const double linear2 = double{s.def.linearSleepTolerance} * s.def.linearSleepTolerance;
  for (std::size_t k = 0; k < b.size(); ++k) {
    const double v2 = double{b.velocityX[k]} * b.velocityX[k] + double{b.velocityY[k]} * b.velocityY[k];
    if (v2 > linear2 || std::fabs(b.angularVelocity[k]) > s.def.angularSleepTolerance) return true;
  }
  return false;
}

// A dynamic body the particles hold up: asleep, they would let it fall into them.
bool anyDynamicBodyTouched(const SystemState& s) {
  for (const std::uint32_t body : s.bodyContacts.body)
    if (body < s.bodies.size() && (s.bodies.inverseMass[body] > 0.0f || s.bodies.inverseInertia[body] > 0.0f))
      return true;
  return false;
}

// What keeps a system awake whatever its particles' speeds.
bool mustStayAwake(const SystemState& s) {
  if (!s.pendingForces.empty()) return true;
  if (s.finiteLifetimeCount > 0 && s.def.destroyByAge) return true;  // Lifetimes run out on time.
  if (s.coupling != nullptr && (anyBodyMoving(s) || anyDynamicBodyTouched(s))) return true;
  return false;
}

struct SpeedSums {
  double squares;   // Sum of v^2.
  float maxSquare;  // Largest v^2.
};

void recordCounts(SystemState& s) {
  const auto n = static_cast<std::uint32_t>(s.particles.size());
  s.profile.awakeParticles = s.sleep.asleep ? 0 : n;
  s.profile.sleepingParticles = s.sleep.asleep ? n : 0;
}

}  // namespace

bool stayAsleep(SystemState& s) {
  const CoupledBodies& b = s.bodies;
  const bool bodiesWhereTheyWere = s.coupling == nullptr || (b.centerX == s.sleep.bodyX && b.centerY == s.sleep.bodyY);
  if (!bodiesWhereTheyWere || mustStayAwake(s)) {
    s.sleep.wakeUp();
    return false;
  }
  s.profile.substeps = 0;  // None ran.
  s.particleContactsBegun.clear();  // Nothing moved: no contact began or ended.
  s.particleContactsEnded.clear();
  if (s.coupling != nullptr) s.coupling->endStep(s.bodies);
  recordCounts(s);
  return true;
}

void updateSleep(SystemState& s, float timeStep) {
  const ParticleStore& p = s.particles;
  const std::size_t n = p.size();
  const float* vx = p.velocityX.data();
  const float* vy = p.velocityY.data();
  const SpeedSums sums = parallel::reduceChunks(
      n, kParticleChunk, SpeedSums{0.0, 0.0f},
      [&](std::size_t begin, std::size_t end) {
        SpeedSums chunk{0.0, 0.0f};
        for (std::size_t i = begin; i < end; ++i) {
          const float v2 = vx[i] * vx[i] + vy[i] * vy[i];
          chunk.squares += v2;
          chunk.maxSquare = std::max(chunk.maxSquare, v2);
        }
        return chunk;
      },
      [](SpeedSums a, SpeedSums b) { return SpeedSums{a.squares + b.squares, std::max(a.maxSquare, b.maxSquare)}; });
  const double meanSquare = n > 0 ? sums.squares / static_cast<double>(n) : 0.0;
  const double tolerance = s.def.linearSleepTolerance, maxSpeed = s.def.maxSleepSpeed;
  const bool still = meanSquare < tolerance * tolerance && double{sums.maxSquare} < maxSpeed * maxSpeed;
  if (!still || mustStayAwake(s)) {
    s.sleep.stillTime = 0.0;
  } else {
    s.sleep.stillTime += timeStep;
    if (s.sleep.stillTime >= s.def.timeToSleep) {
      s.sleep.asleep = true;
      s.sleep.bodyX = s.bodies.centerX, s.sleep.bodyY = s.bodies.centerY;
      // Still, not creeping: a sleeping particle does not move, and it wakes at rest.
      float* wx = s.particles.velocityX.data();
      float* wy = s.particles.velocityY.data();
      forEachParticleChunk(n, [&](std::size_t begin, std::size_t end) {
        std::fill(wx + begin, wx + end, 0.0f);
        std::fill(wy + begin, wy + end, 0.0f);
      });
    }
  }
  recordCounts(s);
}

}  // namespace surge::detail
