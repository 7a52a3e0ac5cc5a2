#pragma once
/// @file particle_system_def.h
/// Parameters of a particle system, with LiquidFun's names and defaults
/// (see docs/architecture.md for where Surge departs).

#include <cstdint>

#include "surge/export.h"
#include "surge/math.h"

namespace surge {

/// The most particles a system holds (2^31 - 64): particle indices keep their top bit and
/// one vector width free, which the contact search uses.
inline constexpr std::uint32_t kMaxParticleCount = 0x7FFFFFC0u;

/// Everything a ParticleSystem is created from. Validated on creation: an invalid value is
/// a surge::Error (kInvalidArgument) naming the field.
struct ParticleSystemDef {
  float radius = 1.0f;                       ///< Particle radius (unit: metre); > 0 and finite.
  float density = 1.0f;                      ///< Mass per area (unit: kg/m^2); > 0.
  Vec2 gravity{0.0f, -10.0f};                ///< World gravity (unit: m/s^2), finite.
  float gravityScale = 1.0f;                 ///< Multiplies gravity for the particles.
  std::uint32_t maxCount = 0;                ///< Particle capacity, <= kMaxParticleCount; 0 means that.
  bool destroyByAge = true;                  ///< Particles with a lifetime are destroyed when it runs out.
  float lifetimeGranularity = 1.0f / 60.0f;  ///< Lifetime resolution (unit: second); > 0.

  // Strengths (dimensionless unless noted); finite and >= 0.
  float pressureStrength = 0.05f;
  // Where a strength would make an exchange overshoot without bound, the step caps its
  // effect (LiquidFun does not; its defaults are below every cap): damping acts as at most 1,
  // viscous as at most 0.5, springStrength x a pair's strength as at most 0.5 and
  // elasticStrength x a triad's strength as at most 1.
  float dampingStrength = 1.0f;
  float elasticStrength = 0.25f;
  float springStrength = 0.25f;
  float viscousStrength = 0.25f;
  float surfaceTensionPressureStrength = 0.2f;
  float surfaceTensionNormalStrength = 0.2f;
  float repulsiveStrength = 1.0f;
  float powderStrength = 0.5f;
  float ejectionStrength = 0.5f;
  float staticPressureStrength = 0.2f;
  float staticPressureRelaxation = 0.2f;
  std::int32_t staticPressureIterations = 8;  ///< >= 0.
  float colorMixingStrength = 0.5f;
  /// Moves the particles' view of every body surface out by this fraction of a diameter:
  /// a particle-body contact weighs max(0, 1 - d / D - bodyContactOffset) for a particle
  /// centre d from the surface (LiquidFun: 0, so the water stands about a diameter off a
  /// body and bodies float high). In [0, 1). The accurate-water preset sets it.
  float bodyContactOffset = 0.0f;

  /// Sleep (docs/architecture.md, "Sleep"): with enableSleep, a system whose particles have
  /// stayed still (below) for timeToSleep falls asleep: its velocities become zero and a step
  /// then costs almost nothing until something wakes it (any change through the API, a
  /// force, a moving body). Off by default, as in LiquidFun, which never sleeps.
  bool enableSleep = false;
  /// Still means: the particles' root-mean-square speed is below linearSleepTolerance and
  /// the fastest particle's speed below maxSleepSpeed (unit: m/s; finite, > 0), step after
  /// step. The first is Box2D's b2_linearSleepTolerance; the second keeps a falling or
  /// splashing particle from being frozen while the bulk is at rest (LiquidFun's water never
  /// quite settles: a settled tank keeps a root-mean-square speed of 0.006-0.012 m/s, its
  /// fastest particles 0.15-0.27 m/s; a free fall passes 0.5 m/s in 0.05 s).
  float linearSleepTolerance = 0.01f;
  float maxSleepSpeed = 0.5f;
  /// A body turning faster than this wakes a sleeping system (unit: rad/s; finite, > 0;
  /// Box2D's b2_angularSleepTolerance, 2 degrees per second); one moving faster than
  /// linearSleepTolerance does too.
  float angularSleepTolerance = 2.0f / 180.0f * 3.14159265f;
  /// How long the particles must stay still to fall asleep (unit: second; finite, >= 0;
  /// Box2D's b2_timeToSleep).
  float timeToSleep = 0.5f;

  /// Worker threads of the system's own task arena; >= 1. Results do not depend on it.
  std::int32_t threadCount = 1;
};

/// The accurate-water preset's values (applyPreset).
inline constexpr float kAccurateWaterPressureStrength = 0.5f;
inline constexpr float kAccurateWaterBodyContactOffset = 0.5f;

/// Sets of ParticleSystemDef values (docs/architecture.md, "Accurate water").
enum class ModelPreset : std::uint8_t {
  kLiquidFun,      ///< LiquidFun's defaults: pressureStrength 0.05, bodyContactOffset 0.
  kAccurateWater,  ///< Water that keeps its volume at rest and floats bodies at Archimedes' depth.
};

/// Writes the preset's values into `def` (only pressureStrength and bodyContactOffset; the
/// rest stays as it is, so set other fields after, or before, as you like).
SURGE_API void applyPreset(ParticleSystemDef& def, ModelPreset preset);

/// Throws surge::Error(kInvalidArgument) naming the first invalid field.
SURGE_API void validate(const ParticleSystemDef& def);

/// LiquidFun's recommended particle iterations for a step:
/// clamp(ceil(sqrt(|g| / (0.01 r)) * dt), 1, 8).
SURGE_API std::int32_t recommendedParticleIterations(Vec2 gravity, float radius, float timeStep);

}  // namespace surge
