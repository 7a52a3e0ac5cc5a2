#pragma once
/// @file emitter.h
/// Particle emitters of scene files ("emitters", docs/scene-format.md): a LiquidFun-testbed
/// "faucet" that creates particles over time in a box or a circle, through the public
/// ParticleSystem API (one createParticles batch per step).
///
/// Emission is deterministic: by simulated time T an emitter has accounted for
/// floor(rate * (min(T, stop) - start)) particles (none before `start`). Its n-th particle
/// (n = 0, 1, ... over its whole life, dropped ones included) is due at
/// start + (n + 1) / rate and belongs at emissionPoint(def, n), a fixed low-discrepancy
/// sequence over the area, at that time. No random numbers, no clocks; the thread count
/// plays no part.
///
/// Capacity: when ParticleSystemDef::maxCount leaves no room, the particles that do not fit
/// are dropped (counted in dropped(), not queued and not an error); emission goes on at the
/// rate once there is room again (e.g. particles destroyed by age).

#include <cstdint>
#include <limits>
#include <vector>

#include "surge/math.h"
#include "surge/particle_defs.h"
#include "surge/particle_system.h"

namespace surge::scenes {

/// What an emitter emits, where and when. Units: metre, second, radian.
struct EmitterDef {
  enum class Area { kBox, kCircle };
  Vec2 position;  ///< Origin of the area (unit: metre).
  Area area = Area::kBox;
  Vec2 center;                                ///< Centre of the area relative to `position` (unit: metre).
  float halfWidth = 0.0f, halfHeight = 0.0f;  ///< Box half extents (unit: metre), > 0.
  float angle = 0.0f;                         ///< Box rotation about its centre (unit: radian).
  float radius = 0.0f;                        ///< Circle radius (unit: metre), > 0.
  Vec2 velocity;                              ///< Of every emitted particle (unit: m/s).
  double rate = 0.0;                          ///< Particles per second, > 0.
  std::uint32_t flags = 0;                    ///< ParticleFlag bits of every emitted particle.
  Color color;
  float lifetime = 0.0f;  ///< Of every emitted particle (unit: second); 0 means forever.
  double start = 0.0;     ///< First emission time (unit: second), >= 0.
  double stop = std::numeric_limits<double>::infinity();  ///< Emission ends here (unit: second), > start.
};

/// The n-th emission point of `def` in world coordinates: a point (u, v) of the unit square
/// from a Kronecker sequence (u, v) = frac(1/2 + n a), mapped onto the area.
///  - Box: a = (1/phi, 1/g^2) (phi the golden ratio, g the plastic number); u runs across
///    the box's width (local x), v across its height (local y), mapped affinely. Across the
///    width it is the golden-ratio sequence, so a stream leaving a thin box (small halfHeight)
///    along local y is nearly a lattice in (width, time).
///  - Circle: the R2 sequence, a = (1/g, 1/g^2) (Roberts), mapped area-preserving,
///    r = R sqrt(u), angle = 2 pi v.
Vec2 emissionPoint(const EmitterDef& def, std::uint64_t n);

/// Particles due by time `time` (unit: second): floor(rate * (clamp(time, start, stop) - start)),
/// with a tolerance of 1e-6 particle for round-off (so 60/s over 1 s is 60, not 59).
std::uint64_t particlesDue(const EmitterDef& def, double time);

/// When the n-th particle is due: start + (n + 1) / rate (unit: second).
double dueTime(const EmitterDef& def, std::uint64_t n);

/// Where the n-th particle is created at time `now` (unit: second): emissionPoint(def, n)
/// moved upstream by velocity * (dueTime(def, n) - now), so that moving at its velocity it
/// passes its point when it is due (a batch created at a step's start is spread along the
/// stream as if emitted continuously). Never downstream: a particle already due is created
/// at its point.
Vec2 creationPosition(const EmitterDef& def, std::uint64_t n, double now);

/// An emitter and its progress.
class Emitter {
 public:
  explicit Emitter(const EmitterDef& def) : def_(def) {}

  const EmitterDef& def() const { return def_; }

  /// Creates in `system`, at time `now`, the particles due by `until` (>= now) that this
  /// emitter has not yet accounted for, at their creationPosition, in one
  /// ParticleSystem::createParticles batch: as many as fit under the system's maxCount, the
  /// earliest due first (the rest are dropped). Returns how many it created.
  /// LoadedScene::step() calls it with the step's start and end times.
  std::uint32_t emit(ParticleSystem& system, double now, double until);

  std::uint64_t emitted() const { return emitted_; }  ///< Particles created so far.
  std::uint64_t dropped() const { return dropped_; }  ///< Due, but no room under maxCount.

 private:
  EmitterDef def_;
  std::uint64_t emitted_ = 0, dropped_ = 0;
  std::vector<Vec2> positions_, velocities_;  // Scratch of the latest batch.
};

}  // namespace surge::scenes
