#include <algorithm>
#include <cmath>
#include <string>

#include "surge/error.h"
#include "surge/limits.h"
#include "surge/particle_system_def.h"

namespace surge {
namespace {

void require(bool ok, const char* field, const char* rule) {
  if (!ok) throw Error(ErrorCode::kInvalidArgument, std::string("ParticleSystemDef.") + field + ": " + rule);
}

void requireStrength(float value, const char* field) {
  require(std::isfinite(value) && value >= 0.0f && value <= kMaxStrength, field, "must be within [0, 1e4] (kMaxStrength)");
}

}  // namespace

void validate(const ParticleSystemDef& def) {
  static_assert(kMinRadius == 1e-6f && kMaxRadius == 1e3f && kMinDensity == 1e-6f && kMaxDensity == 1e6f &&
                    kMaxStrength == 1e4f && kMaxAcceleration == 1e8f,
                "the messages below name the limits");
  require(def.radius >= kMinRadius && def.radius <= kMaxRadius, "radius",
          "must be within [1e-6, 1e3] m (kMinRadius, kMaxRadius)");
  require(def.density >= kMinDensity && def.density <= kMaxDensity, "density",
          "must be within [1e-6, 1e6] kg/m^2 (kMinDensity, kMaxDensity)");
  static_assert(kMaxParticleCount == 2147483584u, "the maxCount message below names the limit");
  require(def.maxCount <= kMaxParticleCount, "maxCount", "must be <= 2147483584 (2^31 - 64)");
  require(isFinite(def.gravity), "gravity", "must be finite");
  require(std::isfinite(def.gravityScale), "gravityScale", "must be finite");
  // In double: the product of two finite floats may overflow float.
  const double acceleration = std::hypot(double{def.gravity.x}, double{def.gravity.y}) * std::fabs(double{def.gravityScale});
  require(acceleration <= kMaxAcceleration, "gravity",
          "|gravity| x |gravityScale| must be <= 1e8 m/s^2 (kMaxAcceleration)");
  require(std::isfinite(def.lifetimeGranularity) && def.lifetimeGranularity > 0.0f, "lifetimeGranularity",
          "must be finite and > 0");
  requireStrength(def.pressureStrength, "pressureStrength");
  requireStrength(def.dampingStrength, "dampingStrength");
  requireStrength(def.elasticStrength, "elasticStrength");
  requireStrength(def.springStrength, "springStrength");
  requireStrength(def.viscousStrength, "viscousStrength");
  requireStrength(def.surfaceTensionPressureStrength, "surfaceTensionPressureStrength");
  requireStrength(def.surfaceTensionNormalStrength, "surfaceTensionNormalStrength");
  requireStrength(def.repulsiveStrength, "repulsiveStrength");
  requireStrength(def.powderStrength, "powderStrength");
  requireStrength(def.ejectionStrength, "ejectionStrength");
  requireStrength(def.staticPressureStrength, "staticPressureStrength");
  requireStrength(def.staticPressureRelaxation, "staticPressureRelaxation");
  requireStrength(def.colorMixingStrength, "colorMixingStrength");
  require(std::isfinite(def.bodyContactOffset) && def.bodyContactOffset >= 0.0f && def.bodyContactOffset < 1.0f,
          "bodyContactOffset", "must be in [0, 1)");
  require(std::isfinite(def.linearSleepTolerance) && def.linearSleepTolerance > 0.0f, "linearSleepTolerance",
          "must be finite and > 0 (m/s)");
  require(std::isfinite(def.maxSleepSpeed) && def.maxSleepSpeed > 0.0f, "maxSleepSpeed", "must be finite and > 0 (m/s)");
  require(std::isfinite(def.angularSleepTolerance) && def.angularSleepTolerance > 0.0f, "angularSleepTolerance",
          "must be finite and > 0 (rad/s)");
  require(std::isfinite(def.timeToSleep) && def.timeToSleep >= 0.0f, "timeToSleep", "must be finite and >= 0 (s)");
  require(def.staticPressureIterations >= 0 && def.staticPressureIterations <= 1024, "staticPressureIterations",
          "must be within [0, 1024]");
  require(def.threadCount >= 1 && def.threadCount <= 256, "threadCount", "must be in [1, 256]");
}

void applyPreset(ParticleSystemDef& def, ModelPreset preset) {
  const ParticleSystemDef liquidFun;
  switch (preset) {
    case ModelPreset::kLiquidFun:
      def.pressureStrength = liquidFun.pressureStrength;
      def.bodyContactOffset = liquidFun.bodyContactOffset;
      return;
    case ModelPreset::kAccurateWater:
      // Measured in bench/README.md ("Accurate water"): the stiffest pressure that stays
      // still at rest, and the offset that floats bodies at Archimedes' depth.
      def.pressureStrength = kAccurateWaterPressureStrength;
      def.bodyContactOffset = kAccurateWaterBodyContactOffset;
      return;
  }
  throw Error(ErrorCode::kInvalidArgument, "applyPreset: unknown preset " + std::to_string(static_cast<int>(preset)));
}

std::int32_t recommendedParticleIterations(Vec2 gravity, float radius, float timeStep) {
  const double g = std::hypot(static_cast<double>(gravity.x), static_cast<double>(gravity.y));
  const double iterations = std::ceil(std::sqrt(g / (0.01 * radius)) * timeStep);
  if (!(iterations >= 1.0)) return 1;  // Also NaN.
  return static_cast<std::int32_t>(std::min(iterations, 8.0));
}

}  // namespace surge
