// Particle emitters: a low-discrepancy walk over the area, counts from the simulated time.
#include "emitter.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace surge::scenes {
namespace {

// Kronecker-sequence steps. R2 (Roberts 2018): 1/g and 1/g^2 for the plastic number g (the
// real root of x^3 = x + 1): the best 2D spread for a blob. Across a box's width the golden
// ratio instead: its continued fraction is all ones, so points n and n + k are never close
// across the width for small k (R2's 1/g has a partial quotient 12: points 4 apart are only
// 2% of the width apart, which a stream turns into clumps).
constexpr double kPlastic = 1.32471795724474602596;
constexpr double kGolden = 1.61803398874989484820;
constexpr double kR2x = 1.0 / kPlastic;
constexpr double kR2y = 1.0 / (kPlastic * kPlastic);
constexpr double kAcross = 1.0 / kGolden;

double fraction(double x) { return x - std::floor(x); }

}  // namespace

Vec2 emissionPoint(const EmitterDef& def, std::uint64_t n) {
  const double index = static_cast<double>(n);
  const bool box = def.area == EmitterDef::Area::kBox;
  const double u = fraction(0.5 + index * (box ? kAcross : kR2x));
  const double v = fraction(0.5 + index * kR2y);
  double x = 0.0, y = 0.0;
  if (box) {
    const double lx = (2.0 * u - 1.0) * def.halfWidth, ly = (2.0 * v - 1.0) * def.halfHeight;
    const double c = std::cos(double{def.angle}), s = std::sin(double{def.angle});
    x = c * lx - s * ly;
    y = s * lx + c * ly;
  } else {
    const double r = def.radius * std::sqrt(u), a = 2.0 * std::numbers::pi * v;
    x = r * std::cos(a);
    y = r * std::sin(a);
  }
  return {static_cast<float>(double{def.position.x} + def.center.x + x),
          static_cast<float>(double{def.position.y} + def.center.y + y)};
}

std::uint64_t particlesDue(const EmitterDef& def, double time) {
  const double active = std::clamp(time, def.start, std::max(def.start, def.stop)) - def.start;
  const double due = std::floor(def.rate * active + 1e-6);
  return due > 0.0 ? static_cast<std::uint64_t>(due) : 0;
}

double dueTime(const EmitterDef& def, std::uint64_t n) { return def.start + (static_cast<double>(n) + 1.0) / def.rate; }

Vec2 creationPosition(const EmitterDef& def, std::uint64_t n, double now) {
  const Vec2 point = emissionPoint(def, n);
  const double ahead = std::max(0.0, dueTime(def, n) - now);
  return {static_cast<float>(point.x - def.velocity.x * ahead), static_cast<float>(point.y - def.velocity.y * ahead)};
}

std::uint32_t Emitter::emit(ParticleSystem& system, double now, double until) {
  const std::uint64_t due = particlesDue(def_, until);
  const std::uint64_t accounted = emitted_ + dropped_;
  if (due <= accounted) return 0;
  const std::uint64_t wanted = due - accounted;
  const std::uint64_t limit = system.def().maxCount == 0 ? kMaxParticleCount : system.def().maxCount;
  const std::uint64_t count = system.particleCount();
  const std::uint64_t room = count < limit ? limit - count : 0;
  const std::uint64_t n = std::min(wanted, room);
  dropped_ += wanted - n;
  if (n == 0) return 0;

  positions_.resize(n);
  velocities_.assign(n, def_.velocity);
  for (std::uint64_t k = 0; k < n; ++k) positions_[k] = creationPosition(def_, accounted + k, now);
  ParticleBatchDef batch;
  batch.flags = def_.flags;
  batch.positions = positions_;
  batch.velocities = velocities_;
  batch.color = def_.color;
  batch.lifetime = def_.lifetime;
  system.createParticles(batch);
  emitted_ += n;
  return static_cast<std::uint32_t>(n);
}

}  // namespace surge::scenes
