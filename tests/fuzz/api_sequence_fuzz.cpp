// libFuzzer target: a sequence of particle-system calls with values from the input (any
// float, NaN and infinities included; live, stale and made-up handles). Every call must
// either work or throw surge::Error and change nothing; after any call that worked, every
// particle's position and velocity must be finite.

#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <iterator>
#include <vector>

#include "surge/limits.h"
#include "surge/particle_system.h"

namespace {

using namespace surge;

// The bounds of surge/limits.h, where overflow would start if they were too loose.
constexpr float kBounds[] = {kMinRadius, kMaxRadius,  kMinDensity, kMaxDensity,      kMaxStrength,
                             kMinTimeStep, kMaxTimeStep, kMaxSpeed, kMaxAcceleration, kGridExtent};

float anyFloat(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange(0, 4)) {
    case 0: return in.ConsumeFloatingPointInRange(-10.0f, 10.0f);  // Sensible values, mostly.
    case 1: return in.ConsumeFloatingPoint<float>();                 // Anything, NaN and inf too.
    case 2: return in.ConsumeFloatingPointInRange(0.0f, 1.0f);
    case 3: {  // Near a bound, either side, either sign.
      const float bound = kBounds[in.ConsumeIntegralInRange<std::size_t>(0, std::size(kBounds) - 1)];
      return bound * in.ConsumeFloatingPointInRange(-1.01f, 1.01f);
    }
    default: return static_cast<float>(in.ConsumeIntegralInRange(-3, 3));
  }
}

Vec2 anyVec(FuzzedDataProvider& in) { return {anyFloat(in), anyFloat(in)}; }

ParticleHandle anyParticle(FuzzedDataProvider& in, const std::vector<ParticleHandle>& known) {
  if (known.empty() || in.ConsumeBool()) return {in.ConsumeIntegral<std::uint32_t>(), in.ConsumeIntegral<std::uint32_t>()};
  return known[in.ConsumeIntegralInRange<std::size_t>(0, known.size() - 1)];
}

GroupHandle anyGroup(FuzzedDataProvider& in, const std::vector<GroupHandle>& known) {
  if (known.empty() || in.ConsumeBool()) return {in.ConsumeIntegral<std::uint32_t>(), in.ConsumeIntegral<std::uint32_t>()};
  return known[in.ConsumeIntegralInRange<std::size_t>(0, known.size() - 1)];
}

Shape anyShape(FuzzedDataProvider& in) {
  if (in.ConsumeBool()) return Shape::circle(anyVec(in), anyFloat(in));
  return Shape::box(anyFloat(in), anyFloat(in), anyVec(in), anyFloat(in));
}

void checkFinite(const ParticleSystem& s) {
  const auto x = s.positionX(), y = s.positionY(), vx = s.velocityX(), vy = s.velocityY();
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]) || !std::isfinite(vx[i]) || !std::isfinite(vy[i])) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  ParticleSystemDef def;
  def.radius = in.ConsumeBool() ? in.ConsumeFloatingPointInRange(0.02f, 0.5f) : anyFloat(in);
  if (in.ConsumeBool()) def.density = anyFloat(in), def.gravity = anyVec(in), def.gravityScale = anyFloat(in);
  if (in.ConsumeBool()) def.pressureStrength = anyFloat(in), def.repulsiveStrength = anyFloat(in);
  if (in.ConsumeBool()) def.surfaceTensionPressureStrength = anyFloat(in), def.powderStrength = anyFloat(in);
  if (in.ConsumeBool()) {  // Sleep, often at once (tolerances above anything, no wait).
    def.enableSleep = true;
    def.linearSleepTolerance = anyFloat(in), def.maxSleepSpeed = anyFloat(in), def.timeToSleep = anyFloat(in);
  }
  def.maxCount = 3000;  // Bounds the work of one input.
  def.threadCount = in.ConsumeIntegralInRange(1, 3);
  try {
    validate(def);
  } catch (const Error&) {
    return 0;
  }
  ParticleSystem system(def);
  std::vector<ParticleHandle> particles;
  std::vector<GroupHandle> groups;
  for (int call = 0; call < 48 && in.remaining_bytes() > 0; ++call) {
    try {
      switch (in.ConsumeIntegralInRange(0, 24)) {
        case 0: {
          ParticleDef p;
          p.position = anyVec(in), p.velocity = anyVec(in);
          p.flags = in.ConsumeIntegral<std::uint32_t>() & (in.ConsumeBool() ? kAllParticleFlags : ~0u);
          p.lifetime = anyFloat(in);
          if (in.ConsumeBool()) p.group = anyGroup(in, groups);
          particles.push_back(system.createParticle(p));
          break;
        }
        case 1: {
          std::vector<Vec2> positions(in.ConsumeIntegralInRange(0, 64));
          for (Vec2& p : positions) p = anyVec(in);
          ParticleBatchDef batch;
          batch.positions = positions;
          batch.flags = in.ConsumeIntegral<std::uint32_t>() & kAllParticleFlags;
          system.createParticles(batch);
          break;
        }
        case 2: system.destroyParticle(anyParticle(in, particles)); break;
        case 3: {
          const Shape shape = anyShape(in);
          ParticleGroupDef g;
          g.shape = &shape;
          g.position = anyVec(in), g.angle = anyFloat(in), g.linearVelocity = anyVec(in);
          g.angularVelocity = anyFloat(in), g.strength = anyFloat(in), g.stride = in.ConsumeBool() ? 0.0f : anyFloat(in);
          g.flags = in.ConsumeIntegral<std::uint32_t>() & kAllParticleFlags;
          g.groupFlags = in.ConsumeIntegral<std::uint32_t>() & kAllGroupFlags;
          groups.push_back(system.createGroup(g));
          break;
        }
        case 4: system.destroyGroup(anyGroup(in, groups)); break;
        case 5: system.step(anyFloat(in), in.ConsumeIntegralInRange(-1, 12)); break;
        case 6: system.setRadius(anyFloat(in)); break;
        case 7: system.setDamping(anyFloat(in)); break;
        case 8: system.setGravity(anyVec(in)); break;
        case 9: system.setFlags(anyParticle(in, particles), in.ConsumeIntegral<std::uint32_t>()); break;
        case 10: system.setThreadCount(in.ConsumeIntegralInRange(-1, 4)); break;
        case 11: system.destroyParticlesInShape(anyShape(in), Transform{anyVec(in), anyFloat(in)}); break;
        case 12: system.setPosition(anyParticle(in, particles), anyVec(in)); break;
        case 13: system.setGravityScale(anyFloat(in)); break;
        case 14: system.applyForce(anyParticle(in, particles), anyVec(in)); break;
        case 15: system.applyLinearImpulse(anyParticle(in, particles), anyVec(in)); break;
        case 16: system.applyForce(anyGroup(in, groups), anyVec(in)); break;
        case 17: system.setPaused(in.ConsumeBool()); break;
        case 18: system.joinGroups(anyGroup(in, groups), anyGroup(in, groups)); break;
        case 19:
          for (const GroupHandle made : system.splitGroup(anyGroup(in, groups))) groups.push_back(made);
          break;
        case 20:
          if (in.ConsumeBool()) {
            system.setParticleContactFilter([](ParticleHandle a, ParticleHandle b) { return ((a.slot ^ b.slot) & 3) != 0; });
          } else {
            system.setParticleContactFilter({});
          }
          break;
        case 21: system.setStuckThreshold(in.ConsumeIntegralInRange(-1, 5)); break;
        case 22:
          (void)system.rayCast(anyVec(in), anyVec(in));
          (void)system.queryShape(anyShape(in), Transform{anyVec(in), anyFloat(in)});
          break;
        case 24: system.wake(); break;
        default: system.setVelocity(anyParticle(in, particles), anyVec(in)); break;
      }
    } catch (const Error&) {
    }
    checkFinite(system);
  }
  return 0;
}
