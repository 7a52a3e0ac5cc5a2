// Every strength of ParticleSystemDef reaches its own stage with the documented scale, seen
// through the public API: a few particles, no gravity, one step of one substep, arranged so
// that only the stage under test changes their velocities (contact weights below 1, so no
// pressure; particles at rest or moving apart, so no damping), against that stage's formula
// (material_forces.h, pressure.h, pairs_triads.h). Every strength is set to a value of its
// own, none a default, in two sets: a stage that read another strength, or a constant,
// misses at least one of them. The kernels alone: material_forces_test, kernels_test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "surge/particle_system.h"

namespace surge {
namespace {

constexpr float kRadius = 0.05f;
constexpr double kDiameter = 2.0 * kRadius;
constexpr float kTimeStep = 1.0f / 60.0f;
constexpr double kCriticalVelocity = kDiameter / kTimeStep;  // v_c = D / dt, one substep.

// Two sets of strengths, all different from each other and from every default.
ParticleSystemDef strengths(int set) {
  ParticleSystemDef d;
  d.radius = kRadius;
  d.gravity = {0.0f, 0.0f};
  const bool a = set == 0;
  d.pressureStrength = a ? 0.07f : 0.11f;
  d.dampingStrength = a ? 0.6f : 0.9f;
  d.elasticStrength = a ? 0.35f : 0.15f;
  d.springStrength = a ? 0.45f : 0.3f;
  d.viscousStrength = a ? 0.15f : 0.35f;
  d.surfaceTensionPressureStrength = a ? 0.12f : 0.06f;
  d.surfaceTensionNormalStrength = a ? 0.4f : 0.7f;
  d.repulsiveStrength = a ? 0.8f : 0.4f;
  d.powderStrength = a ? 0.65f : 0.55f;
  d.ejectionStrength = a ? 0.9f : 0.45f;
  return d;
}

ParticleHandle add(ParticleSystem& system, std::uint32_t flags, Vec2 position, Vec2 velocity = {},
                   GroupHandle group = {}) {
  ParticleDef p;
  p.flags = flags;
  p.position = position;
  p.velocity = velocity;
  p.group = group;
  return system.createParticle(p);
}

// Relative tolerance for float arithmetic over a handful of operations.
void expectNear(double actual, double expected, const char* what) {
  EXPECT_NEAR(actual, expected, 1e-4 * std::abs(expected) + 1e-6) << what;
}

const char* setName(int set) { return set == 0 ? "strength set A" : "strength set B"; }

// Side by side, sliding past each other at +-u: no normal motion, so only viscosity acts.
// v_a += s w (v_b - v_a).
TEST(MaterialStrength, ViscousStrength) {
  for (int set : {0, 1}) {
    SCOPED_TRACE(setName(set));
    const ParticleSystemDef def = strengths(set);
    ParticleSystem system(def);
    const double d = 0.05, u = 0.5, w = 1.0 - d / kDiameter;
    const ParticleHandle a = add(system, kViscousParticle, {0.0f, 0.0f}, {0.0f, float(u)});
    const ParticleHandle b = add(system, kViscousParticle, {float(d), 0.0f}, {0.0f, float(-u)});
    system.step(kTimeStep, 1);
    const double expected = u * (1.0 - 2.0 * def.viscousStrength * w);
    expectNear(system.velocity(a).y, expected, "a");
    expectNear(system.velocity(b).y, -expected, "b");
    expectNear(system.velocity(a).x, 0.0, "no normal impulse");
  }
}

// At rest, closer than the stride: f = powderStrength v_c (w - 0.25) n, v_a -= f, v_b += f.
TEST(MaterialStrength, PowderStrength) {
  for (int set : {0, 1}) {
    SCOPED_TRACE(setName(set));
    const ParticleSystemDef def = strengths(set);
    ParticleSystem system(def);
    const double d = 0.05, w = 1.0 - d / kDiameter;
    const ParticleHandle a = add(system, kPowderParticle, {0.0f, 0.0f});
    const ParticleHandle b = add(system, kPowderParticle, {float(d), 0.0f});
    system.step(kTimeStep, 1);
    const double f = def.powderStrength * kCriticalVelocity * (w - 0.25);
    expectNear(system.velocity(a).x, -f, "a");
    expectNear(system.velocity(b).x, f, "b");
  }
}

// At rest, in different groups: f = repulsiveStrength v_c w n. In one group: nothing.
TEST(MaterialStrength, RepulsiveStrength) {
  for (int set : {0, 1}) {
    SCOPED_TRACE(setName(set));
    const ParticleSystemDef def = strengths(set);
    for (bool sameGroup : {false, true}) {
      ParticleSystem system(def);
      const double d = 0.06, w = 1.0 - d / kDiameter;
      ParticleGroupDef groupDef;
      groupDef.flags = kRepulsiveParticle;
      const GroupHandle first = system.createGroup(groupDef);
      const GroupHandle second = sameGroup ? first : system.createGroup(groupDef);
      const ParticleHandle a = add(system, kRepulsiveParticle, {0.0f, 0.0f}, {}, first);
      const ParticleHandle b = add(system, kRepulsiveParticle, {float(d), 0.0f}, {}, second);
      system.step(kTimeStep, 1);
      const double f = sameGroup ? 0.0 : def.repulsiveStrength * kCriticalVelocity * w;
      expectNear(system.velocity(a).x, -f, sameGroup ? "a, one group" : "a");
      expectNear(system.velocity(b).x, f, sameGroup ? "b, one group" : "b");
    }
  }
}

// Two tensile particles at rest: each has weight w and tension sum (1 - w) w away from the
// other, so fn = v_c w (P (2 w - 2) + N 2 (1 - w) w) along n: the pressure term pulls them
// together, the normal term pushes them apart. Both sets push (N w > P), so no damping.
TEST(MaterialStrength, SurfaceTensionPressureAndNormalStrengths) {
  for (int set : {0, 1}) {
    SCOPED_TRACE(setName(set));
    const ParticleSystemDef def = strengths(set);
    ParticleSystem system(def);
    const double d = 0.05, w = 1.0 - d / kDiameter;
    const ParticleHandle a = add(system, kTensileParticle, {0.0f, 0.0f});
    const ParticleHandle b = add(system, kTensileParticle, {float(d), 0.0f});
    system.step(kTimeStep, 1);
    const double p = def.surfaceTensionPressureStrength, n = def.surfaceTensionNormalStrength;
    const double fn = kCriticalVelocity * w * (p * (2.0 * w - 2.0) + n * 2.0 * (1.0 - w) * w);
    ASSERT_GT(fn, 0.0) << "the set must push the pair apart, or damping would act too";
    expectNear(system.velocity(a).x, -fn, "a");
    expectNear(system.velocity(b).x, fn, "b");
  }
}

// Head on at +-u: vn = -2 u; f = max(dampingStrength w, min(-vn / v_c, 0.5)) vn n, v_a += f.
// Both sets are above the quadratic term, so the result shows dampingStrength.
TEST(MaterialStrength, DampingStrength) {
  for (int set : {0, 1}) {
    SCOPED_TRACE(setName(set));
    const ParticleSystemDef def = strengths(set);
    ParticleSystem system(def);
    const double d = 0.06, u = 0.5, w = 1.0 - d / kDiameter, vn = -2.0 * u;
    const ParticleHandle a = add(system, 0, {0.0f, 0.0f}, {float(u), 0.0f});
    const ParticleHandle b = add(system, 0, {float(d), 0.0f}, {float(-u), 0.0f});
    system.step(kTimeStep, 1);
    const double damping = def.dampingStrength * w;
    ASSERT_GT(damping, -vn / kCriticalVelocity);
    expectNear(system.velocity(a).x, u + damping * vn, "a");
    expectNear(system.velocity(b).x, -u - damping * vn, "b");
  }
}

// Three in a row, overlapping: weights 2 w1 in the middle, w1 + w2 at the ends, so
// h = pressureStrength p_c (weight - 1), and the end particle a gets
// dt / (density D) (w1 (h_a + h_c) + w2 (h_a + h_b)) away from the others.
TEST(MaterialStrength, PressureStrength) {
  for (int set : {0, 1}) {
    SCOPED_TRACE(setName(set));
    const ParticleSystemDef def = strengths(set);
    ParticleSystem system(def);
    const double d = 0.03, w1 = 1.0 - d / kDiameter, w2 = 1.0 - 2.0 * d / kDiameter;
    const ParticleHandle a = add(system, 0, {float(-d), 0.0f});
    const ParticleHandle c = add(system, 0, {0.0f, 0.0f});
    const ParticleHandle b = add(system, 0, {float(d), 0.0f});
    system.step(kTimeStep, 1);
    const double criticalPressure = def.density * kCriticalVelocity * kCriticalVelocity;
    const double perWeight = def.pressureStrength * criticalPressure;
    const double hEnd = perWeight * (w1 + w2 - 1.0), hMiddle = perWeight * (2.0 * w1 - 1.0);
    ASSERT_LT(hMiddle, 0.25 * criticalPressure) << "below the pressure cap";
    const double f = kTimeStep / (def.density * kDiameter) * (w1 * (hEnd + hMiddle) + w2 * 2.0 * hEnd);
    expectNear(system.velocity(a).x, -f, "a");
    expectNear(system.velocity(b).x, f, "b");
    expectNear(system.velocity(c).x, 0.0, "the middle one is pushed from both sides");
  }
}

// A spring pair made at rest length r0, stretched to r1 before the step:
// v_a += springStrength / dt * strength * (r1 - r0) towards b.
TEST(MaterialStrength, SpringStrength) {
  for (int set : {0, 1}) {
    SCOPED_TRACE(setName(set));
    const ParticleSystemDef def = strengths(set);
    ParticleSystem system(def);
    const double r0 = 0.06, r1 = 0.09;
    const Vec2 positions[] = {{0.0f, 0.0f}, {float(r0), 0.0f}};
    ParticleGroupDef group;
    group.flags = kSpringParticle;
    group.positions = positions;
    group.strength = 0.8f;
    system.createGroup(group);
    ASSERT_EQ(system.pairs().a.size(), 1u);
    const ParticleHandle a = system.handleAt(0), b = system.handleAt(1);
    system.setPosition(b, {float(r1), 0.0f});
    system.step(kTimeStep, 1);
    const double f = def.springStrength / kTimeStep * group.strength * (r1 - r0);
    expectNear(system.velocity(a).x, f, "a");
    expectNear(system.velocity(b).x, -f, "b");
  }
}

// An elastic triangle whose apex is lifted before the step (symmetric, so the best fit
// rotation is none): each vertex moves back towards its rest offset from the centroid,
// v += elasticStrength / dt * strength * (rest - current).
TEST(MaterialStrength, ElasticStrength) {
  for (int set : {0, 1}) {
    SCOPED_TRACE(setName(set));
    const ParticleSystemDef def = strengths(set);
    ParticleSystem system(def);
    const Vec2 rest[] = {{-0.04f, 0.0f}, {0.04f, 0.0f}, {0.0f, 0.07f}};
    ParticleGroupDef group;
    group.flags = kElasticParticle;
    group.positions = rest;
    group.strength = 0.7f;
    system.createGroup(group);
    ASSERT_EQ(system.triads().a.size(), 1u);
    const ParticleHandle left = system.handleAt(0), right = system.handleAt(1), apex = system.handleAt(2);
    const double lift = 0.02;
    system.setPosition(apex, {0.0f, float(rest[2].y + lift)});
    system.step(kTimeStep, 1);
    // The centroid rises by lift / 3: the apex is lift * 2/3 above its rest offset, the
    // base vertices lift / 3 below theirs.
    const double k = def.elasticStrength / kTimeStep * group.strength;
    expectNear(system.velocity(apex).y, -k * lift * 2.0 / 3.0, "apex");
    expectNear(system.velocity(left).y, k * lift / 3.0, "base");
    expectNear(system.velocity(right).y, k * lift / 3.0, "base");
    expectNear(system.velocity(left).x, 0.0, "no rotation");
  }
}

// Two overlapping solid blocks: ejection pushes them apart by depth. Its impulses do not
// depend on the velocities, so the momentum one block takes from the other in the first
// substep is in proportion to ejectionStrength, up to the damping of the pairs it sets
// moving (a few percent). Pressure is off: between the overlapping blocks it would be far
// larger, and through the damping it would make the exchange no longer proportional.
TEST(MaterialStrength, EjectionStrength) {
  auto momentumGained = [](float ejection) {
    ParticleSystemDef def = strengths(0);
    def.ejectionStrength = ejection;
    def.pressureStrength = 0.0f;
    ParticleSystem system(def);
    const Shape box = Shape::box(0.3f, 0.3f);
    ParticleGroupDef group;
    group.shape = &box;
    group.groupFlags = kSolidParticleGroup;
    system.createGroup(group);
    group.position = {0.45f, 0.03f};  // Off the lattice, so the blocks overlap.
    const GroupHandle right = system.createGroup(group);
    system.step(kTimeStep, 1);
    double momentum = 0;
    for (ParticleHandle h : system.groupParticles(right)) momentum += system.velocity(h).x;
    return momentum;
  };
  EXPECT_EQ(momentumGained(0.0f), 0.0) << "nothing else acts between the blocks";
  const double a = momentumGained(strengths(0).ejectionStrength);
  const double b = momentumGained(strengths(1).ejectionStrength);
  ASSERT_GT(a, 0.0) << "ejection should push the right block to the right";
  const double ratio = double{strengths(1).ejectionStrength} / strengths(0).ejectionStrength;
  EXPECT_NEAR(b / a, ratio, 0.1 * ratio);
}

}  // namespace
}  // namespace surge
