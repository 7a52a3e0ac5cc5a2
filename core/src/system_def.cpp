#include <algorithm>
#include <cmath>
#include <string>

#include "surge/error.h"
#include "surge/particle_system_def.h"

namespace surge {
namespace {

void require(bool ok, const char* field, const char* rule) {
  if (!ok) throw Error(ErrorCode::kInvalidArgument, std::string("ParticleSystemDef.") + field + ": " + rule);
}

void requireStrength(float value, const char* field) {
  require(std::isfinite(value) && value >= 0.0f, field, "must be finite and >= 0");
}

}  // namespace

void validate(const ParticleSystemDef& def) {
  require(std::isfinite(def.radius) && def.radius > 0.0f, "radius", "must be finite and > 0");
  // Cell keys divide positions by the diameter; keep 1/D finite.
  require(def.radius >= 1e-18f && def.radius <= 1e18f, "radius", "must be within [1e-18, 1e18] m");
  require(std::isfinite(def.density) && def.density > 0.0f, "density", "must be finite and > 0");
  static_assert(kMaxParticleCount == 2147483584u, "the maxCount message below names the limit");
  require(def.maxCount <= kMaxParticleCount, "maxCount", "must be <= 2147483584 (2^31 - 64)");
  require(isFinite(def.gravity), "gravity", "must be finite");
  require(std::isfinite(def.gravityScale), "gravityScale", "must be finite");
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
  require(def.staticPressureIterations >= 0, "staticPressureIterations", "must be >= 0");
  require(def.threadCount >= 1 && def.threadCount <= 256, "threadCount", "must be in [1, 256]");
}

std::int32_t recommendedParticleIterations(Vec2 gravity, float radius, float timeStep) {
  const double g = std::hypot(static_cast<double>(gravity.x), static_cast<double>(gravity.y));
  const double iterations = std::ceil(std::sqrt(g / (0.01 * radius)) * timeStep);
  if (!(iterations >= 1.0)) return 1;  // Also NaN.
  return static_cast<std::int32_t>(std::min(iterations, 8.0));
}

}  // namespace surge
