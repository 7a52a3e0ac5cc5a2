// LiquidFun's conservation test (Box2D/Unittests/Conservation), tightened: two particle blocks
// collide head-on with zero gravity; the centre of mass, linear momentum and angular
// momentum (about the origin) must be conserved and the kinetic energy must never grow from
// one step to the next. Everything is measured in double.
//
// LiquidFun uses radius 0.01 and 0.2 m boxes at +-0.01 m/s. Here: radius 0.05 (the MODEL's
// reference radius), blocks of exactly 20 x 20 particles on the 0.75 D = 0.075 m lattice,
// +-1 m/s, dt 0.01, 200 steps. The blocks are offset vertically by half a block so the impact
// is off-centre and the angular momentum about the origin is not zero.
//
// Kinetic energy: damping and the velocity limit only ever remove kinetic energy, but the
// pressure is a repulsive potential (it grows with overlap), so when compressed particles
// spring back it turns stored compression energy into kinetic energy. With 3 substeps the
// pressure is stiff (it scales with 1/dt^2) and the KE falls every step; with 1 substep the
// blocks compress deeper and the rebound raises the KE by up to ~0.35% per step. That is the
// model, not Surge: a double-precision O(n^2) reference of LiquidFun's formulas on this exact scene gives
// +0.37% per step at 1 substep (step 80) and a monotone fall at 3. So the strict step-to-step
// check runs at 3 substeps and, at 1 substep, with pressureStrength 0 (damping only, which is
// dissipative by construction: each damping impulse scales the pair's approach speed by
// 1 - 2d with d in [0, 1]); at 1 substep with pressure the KE must stay below its initial value
// (LiquidFun's check, applied after every step) with a bounded per-step rise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "surge/particle_system.h"

namespace surge {
namespace {

constexpr float kRadius = 0.05f;
constexpr float kStride = 0.75f * 2.0f * kRadius;  // Lattice pitch of a filled group.
constexpr float kTimeStep = 0.01f;
constexpr int kSteps = 200;
constexpr double kTolerance = 1e-3;

struct Invariants {
  double comX = 0, comY = 0;  // m
  double px = 0, py = 0;      // kg m/s
  double angular = 0;         // kg m^2/s, about the origin
  double kinetic = 0;         // J
  double momentumScale = 0;   // sum m |v|
  double angularScale = 0;    // sum m |r x v|
};

Invariants measure(const ParticleSystem& system) {
  const double mass = static_cast<double>(system.def().density) * kStride * kStride;  // m = density s^2
  Invariants r;
  const std::uint32_t n = system.particleCount();
  for (std::uint32_t i = 0; i < n; ++i) {
    const double x = system.positionX()[i], y = system.positionY()[i];
    const double vx = system.velocityX()[i], vy = system.velocityY()[i];
    r.comX += x, r.comY += y;
    r.px += mass * vx, r.py += mass * vy;
    r.angular += mass * (x * vy - y * vx);
    r.kinetic += 0.5 * mass * (vx * vx + vy * vy);
    r.momentumScale += mass * std::hypot(vx, vy);
    r.angularScale += mass * std::abs(x * vy - y * vx);
  }
  r.comX /= n, r.comY /= n;
  return r;
}

ParticleSystem collidingBlocks(float pressureStrength) {
  ParticleSystemDef def;
  def.radius = kRadius;
  def.pressureStrength = pressureStrength;
  def.gravity = {0.0f, 0.0f};
  ParticleSystem system(def);
  // 20 lattice points per axis: the box spans 19 strides plus a quarter stride of margin on
  // each side, centred on a lattice-aligned centre (the lattice is world-aligned).
  const float half = 9.75f * kStride;
  const Shape box = Shape::box(half, half);
  ParticleGroupDef group;
  group.shape = &box;
  group.position = {-12.5f * kStride, 9.5f * kStride};  // lattice x = -22..-3, y = 0..19
  group.linearVelocity = {1.0f, 0.0f};
  system.createGroup(group);
  group.position = {12.5f * kStride, -0.5f * kStride};  // lattice x = 3..22, y = -10..9
  group.linearVelocity = {-1.0f, 0.0f};
  system.createGroup(group);
  return system;
}

struct Case {
  std::int32_t iterations = 1;
  float pressureStrength = 0.05f;  // LiquidFun's default.
  bool monotoneKinetic = true;     // KE never grows from one step to the next.
};

void runConservation(const Case& c) {
  ParticleSystem system = collidingBlocks(c.pressureStrength);
  ASSERT_EQ(system.particleCount(), 800u);
  const Invariants start = measure(system);
  ASSERT_GT(std::abs(start.angular), 0.1 * start.angularScale);  // off-centre impact

  double comError = 0, momentumError = 0, angularError = 0;
  double worstKineticRise = -1.0;  // Largest relative step-to-step KE change (negative: always fell).
  int worstKineticStep = 0;
  double previousKinetic = start.kinetic;
  std::uint64_t maxContacts = 0;
  for (int step = 1; step <= kSteps; ++step) {
    system.step(kTimeStep, c.iterations);
    maxContacts = std::max(maxContacts, system.profile().contactCount);
    const Invariants now = measure(system);
    comError = std::max(comError, std::hypot(now.comX - start.comX, now.comY - start.comY));
    momentumError = std::max(momentumError, std::hypot(now.px - start.px, now.py - start.py) / start.momentumScale);
    angularError = std::max(angularError, std::abs(now.angular - start.angular) / start.angularScale);
    const double rise = (now.kinetic - previousKinetic) / previousKinetic;
    if (rise > worstKineticRise) worstKineticRise = rise, worstKineticStep = step;
    if (c.monotoneKinetic) {
      EXPECT_LE(now.kinetic, previousKinetic * (1.0 + 1e-6))
          << "kinetic energy grew at step " << step << ": " << previousKinetic << " -> " << now.kinetic;
    } else {
      EXPECT_LE(now.kinetic, start.kinetic * (1.0 + 1e-6)) << "kinetic energy above its initial value at step " << step;
    }
    previousKinetic = now.kinetic;
  }
  const Invariants end = measure(system);
  std::printf(
      "[conservation] iterations %d, pressureStrength %.2f: max |COM drift| %.3g m, max momentum error %.3g (relative "
      "to sum m|v| = %.4g), "
      "max angular momentum error %.3g (relative to sum m|r x v| = %.4g), worst step-to-step KE change %+.3g "
      "(step %d), KE %.6g -> %.6g J\n",
      c.iterations, static_cast<double>(c.pressureStrength), comError, momentumError, start.momentumScale, angularError,
      start.angularScale, worstKineticRise, worstKineticStep, start.kinetic, end.kinetic);
  // The blocks really collided (else conservation is trivial): the lattice alone has
  // 2 * 2 * 19 * 20 = 1520 contacts (and, at w_i = 1, no pressure); damping took energy.
  EXPECT_GT(maxContacts, 1600u);
  EXPECT_LT(end.kinetic, 0.9 * start.kinetic);
  // Regression bound for the pressure rebound (the reference gives +0.37% per step).
  EXPECT_LT(worstKineticRise, 0.01);
  EXPECT_LT(comError, kTolerance);
  EXPECT_LT(momentumError, kTolerance);
  EXPECT_LT(angularError, kTolerance);
}

TEST(Conservation, CollidingBlocksThreeIterations) { runConservation({3, 0.05f, true}); }

TEST(Conservation, CollidingBlocksOneIteration) { runConservation({1, 0.05f, false}); }

TEST(Conservation, CollidingBlocksOneIterationDampingOnly) { runConservation({1, 0.0f, true}); }

TEST(Conservation, CollidingBlocksThreeIterationsDampingOnly) { runConservation({3, 0.0f, true}); }

}  // namespace
}  // namespace surge
