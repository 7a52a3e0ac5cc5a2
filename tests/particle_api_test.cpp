// The particle API: stable handles across reordering, deferred and immediate destruction,
// groups, lifetimes, and every bad input reported as surge::Error with the right code and no
// change to the system.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "surge/particle_system.h"

namespace surge {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kTimeStep = 1.0f / 60.0f;

// Expects `statement` to throw surge::Error with `expected` code.
#define EXPECT_SURGE_ERROR(statement, expected)                                  \
  do {                                                                           \
    try {                                                                        \
      statement;                                                                 \
      ADD_FAILURE() << #statement << " did not throw";                           \
    } catch (const ::surge::Error& error_) {                                     \
      EXPECT_EQ(static_cast<int>(error_.code()), static_cast<int>(expected))     \
          << #statement << " threw the wrong code: " << error_.what();           \
    } catch (...) {                                                              \
      ADD_FAILURE() << #statement << " threw something other than surge::Error"; \
    }                                                                            \
  } while (0)

ParticleSystemDef defaultDef(float radius = 0.05f) {
  ParticleSystemDef def;
  def.radius = radius;
  return def;
}

// Everything observable about a system, to check that a failed call changed nothing.
struct Snapshot {
  std::uint32_t count = 0, groups = 0;
  double time = 0;
  std::vector<float> x, y, vx, vy, weight;
  std::vector<std::uint32_t> flags, slots, generations;
  std::vector<std::uintptr_t> userData;
  std::vector<std::int32_t> groupSlots;
  ParticleSystemDef def;
  bool operator==(const Snapshot& o) const {
    auto sameDef = [](const ParticleSystemDef& a, const ParticleSystemDef& b) {
      return a.radius == b.radius && a.density == b.density && a.gravity == b.gravity &&
             a.gravityScale == b.gravityScale && a.maxCount == b.maxCount && a.destroyByAge == b.destroyByAge &&
             a.lifetimeGranularity == b.lifetimeGranularity && a.pressureStrength == b.pressureStrength &&
             a.dampingStrength == b.dampingStrength && a.elasticStrength == b.elasticStrength &&
             a.springStrength == b.springStrength && a.viscousStrength == b.viscousStrength &&
             a.surfaceTensionPressureStrength == b.surfaceTensionPressureStrength &&
             a.surfaceTensionNormalStrength == b.surfaceTensionNormalStrength &&
             a.repulsiveStrength == b.repulsiveStrength && a.powderStrength == b.powderStrength &&
             a.ejectionStrength == b.ejectionStrength && a.staticPressureStrength == b.staticPressureStrength &&
             a.staticPressureRelaxation == b.staticPressureRelaxation &&
             a.staticPressureIterations == b.staticPressureIterations &&
             a.colorMixingStrength == b.colorMixingStrength && a.bodyContactOffset == b.bodyContactOffset &&
             a.threadCount == b.threadCount;
    };
    return count == o.count && groups == o.groups && time == o.time && x == o.x && y == o.y && vx == o.vx &&
           vy == o.vy && weight == o.weight && flags == o.flags && slots == o.slots && generations == o.generations &&
           userData == o.userData && groupSlots == o.groupSlots && sameDef(def, o.def);
  }
};

Snapshot snapshot(const ParticleSystem& s) {
  Snapshot r;
  r.count = s.particleCount();
  r.groups = s.groupCount();
  r.time = s.time();
  r.x.assign(s.positionX().begin(), s.positionX().end());
  r.y.assign(s.positionY().begin(), s.positionY().end());
  r.vx.assign(s.velocityX().begin(), s.velocityX().end());
  r.vy.assign(s.velocityY().begin(), s.velocityY().end());
  r.weight.assign(s.weights().begin(), s.weights().end());
  r.flags.assign(s.flags().begin(), s.flags().end());
  r.userData.assign(s.userData().begin(), s.userData().end());
  r.groupSlots.assign(s.groupSlots().begin(), s.groupSlots().end());
  for (std::uint32_t i = 0; i < r.count; ++i) {
    r.slots.push_back(s.handleAt(i).slot);
    r.generations.push_back(s.handleAt(i).generation);
  }
  r.def = s.def();
  return r;
}

// Expects the statement to throw `code` and to leave the system exactly as it was.
#define EXPECT_REJECTED(system, statement, code)                                  \
  do {                                                                            \
    const Snapshot before_ = snapshot(system);                                    \
    EXPECT_SURGE_ERROR(statement, code);                                          \
    EXPECT_TRUE(before_ == snapshot(system)) << #statement " changed the system"; \
  } while (0)

// A system with some state worth protecting: a group, loose particles, a step taken.
struct Populated {
  ParticleSystem system{defaultDef()};
  GroupHandle group;
  std::vector<ParticleHandle> loose;
  Populated() {
    const Shape box = Shape::box(0.3f, 0.3f);
    ParticleGroupDef g;
    g.shape = &box;
    g.userData = 77;
    group = system.createGroup(g);
    for (int k = 0; k < 5; ++k) {
      ParticleDef p;
      p.position = {1.0f + 0.2f * static_cast<float>(k), 0.0f};
      p.userData = static_cast<std::uintptr_t>(k);
      loose.push_back(system.createParticle(p));
    }
    system.step(kTimeStep, 1);
  }
};

// Numbers in [0, 1) from a fixed linear congruential sequence (the same on every platform,
// unlike the standard distributions).
struct UnitRandom {
  std::uint32_t seed;
  float operator()() {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<float>(seed >> 8) / static_cast<float>(1u << 24);
  }
};

// ---- Handles across reordering ---------------------------------------------------------

// `count` particles at random in [0, size)^2 m, with velocities at random in [-0.5, 0.5)^2
// m/s; `dress(k, def)` sets the rest of particle k's definition. Returns their handles.
template <class Dress>
std::vector<ParticleHandle> createRandomCloud(ParticleSystem& system, int count, float size, std::uint32_t seed,
                                              Dress dress) {
  std::vector<ParticleHandle> handles;
  UnitRandom next{seed};
  for (int k = 0; k < count; ++k) {
    ParticleDef p;
    p.position = {size * next(), size * next()};
    p.velocity = {next() - 0.5f, next() - 0.5f};
    dress(k, p);
    handles.push_back(system.createParticle(p));
  }
  return handles;
}

TEST(ParticleApi, HandlesMapToTheRightParticleAcrossReordering) {
  ParticleSystem system(defaultDef());
  // A dense cloud under gravity: contacts, motion and re-sorting every substep.
  const std::vector<ParticleHandle> handles = createRandomCloud(
      system, 600, 2.0f, 7u, [](int k, ParticleDef& p) { p.userData = 1000u + static_cast<std::uintptr_t>(k); });
  bool reordered = false;
  for (int step = 0; step < 20; ++step) {
    system.step(kTimeStep, 3);
    for (std::size_t k = 0; k < handles.size(); ++k) {
      ASSERT_TRUE(system.isValid(handles[k]));
      const std::uint32_t i = system.indexOf(handles[k]);
      ASSERT_LT(i, system.particleCount());
      ASSERT_EQ(system.userData()[i], 1000u + k) << "step " << step << ", particle " << k;
      ASSERT_EQ(system.handleAt(i), handles[k]);
      const Vec2 p = system.position(handles[k]);
      ASSERT_EQ(p.x, system.positionX()[i]);
      ASSERT_EQ(p.y, system.positionY()[i]);
      reordered |= i != k;
    }
  }
  EXPECT_TRUE(reordered) << "the arrays were never reordered: the test proves nothing";
}

// Cold arrays whose elements are all the same are not moved by the reorder (a permutation
// of equal values is the same array); one particle that differs, created last, must still
// carry its own colour, user data and lifetime wherever the sort takes it.
TEST(ParticleApi, OneDifferentColdValueFollowsItsParticleAcrossReordering) {
  ParticleSystem system(defaultDef());
  constexpr int kCount = 3000;  // Several scan blocks, so the odd one is not in the first.
  const std::vector<ParticleHandle> handles = createRandomCloud(system, kCount, 3.0f, 11u, [](int k, ParticleDef& p) {
    const bool odd = k == kCount - 1;
    p.userData = odd ? 9u : 5u;
    p.color = odd ? Color{200, 10, 10, 255} : Color{10, 10, 200, 255};
    p.lifetime = odd ? 100.0f : 0.0f;
  });
  const ParticleHandle odd = handles.back();
  bool moved = false;
  for (int step = 0; step < 20; ++step) {
    system.step(kTimeStep, 3);
    const std::uint32_t i = system.indexOf(odd);
    moved |= i != kCount - 1;
    ASSERT_EQ(system.userData()[i], 9u) << "step " << step;
    ASSERT_EQ(system.colors()[i], (Color{200, 10, 10, 255})) << "step " << step;
    ASSERT_GT(system.lifetime(odd), 90.0f) << "step " << step;
    std::size_t oddOnes = 0;
    for (std::size_t k = 0; k < system.particleCount(); ++k) oddOnes += system.userData()[k] != 5u;
    ASSERT_EQ(oddOnes, 1u);
  }
  EXPECT_TRUE(moved) << "the sort never moved the odd particle: the test proves nothing";
  for (std::size_t k = 0; k + 1 < handles.size(); ++k) {
    const std::uint32_t i = system.indexOf(handles[k]);
    ASSERT_EQ(system.userData()[i], 5u);
    ASSERT_EQ(system.colors()[i], (Color{10, 10, 200, 255}));
  }
}

// When all particles have the same flags, the reorder leaves the flags array as it is (a
// permutation of equal values is the same array). Once one particle differs, its flags must
// follow it wherever the sort takes it, from the next step on.
TEST(ParticleApi, FlagsFollowTheirParticleOnceTheyStopBeingUniform) {
  ParticleSystem system(defaultDef());
  // Uniform flags, but not zero.
  const std::vector<ParticleHandle> handles =
      createRandomCloud(system, 2000, 3.0f, 13u, [](int, ParticleDef& p) { p.flags = kViscousParticle; });
  for (int step = 0; step < 5; ++step) system.step(kTimeStep, 3);
  for (std::uint32_t flags : system.flags()) ASSERT_EQ(flags, kViscousParticle);
  const ParticleHandle odd = handles[1000];
  system.setFlags(odd, kViscousParticle | kTensileParticle);
  const std::uint32_t first = system.indexOf(odd);
  bool moved = false;
  for (int step = 0; step < 20; ++step) {
    system.step(kTimeStep, 3);
    const std::uint32_t i = system.indexOf(odd);
    moved |= i != first;
    ASSERT_EQ(system.flags()[i], kViscousParticle | kTensileParticle) << "step " << step;
    std::size_t oddOnes = 0;
    for (std::uint32_t flags : system.flags()) oddOnes += flags != kViscousParticle;
    ASSERT_EQ(oddOnes, 1u) << "step " << step;
  }
  EXPECT_TRUE(moved) << "the sort never moved the odd particle: the test proves nothing";
}

// Handles follow the physical particle: free particles (no contacts, no gravity) in separate
// columns moving up or down at different speeds change rows, so the cell sort permutes them
// every substep, yet position(handle) stays on each particle's own straight line.
TEST(ParticleApi, HandlesFollowFreeParticlesOnTheirOwnTrajectories) {
  ParticleSystemDef def = defaultDef();
  def.gravity = {0.0f, 0.0f};
  ParticleSystem system(def);
  std::vector<ParticleHandle> handles;
  std::vector<Vec2> start, velocity;
  for (int k = 0; k < 40; ++k) {
    ParticleDef p;
    p.position = {0.3f * static_cast<float>(k), 0.05f * static_cast<float>(k % 5)};
    p.velocity = {0.0f, 0.4f * static_cast<float>(k % 9 - 4)};
    start.push_back(p.position);
    velocity.push_back(p.velocity);
    handles.push_back(system.createParticle(p));
  }
  bool reordered = false;
  for (int step = 1; step <= 30; ++step) {
    system.step(kTimeStep, 2);
    const double t = step * static_cast<double>(kTimeStep);
    for (std::size_t k = 0; k < handles.size(); ++k) {
      const Vec2 p = system.position(handles[k]);
      ASSERT_NEAR(p.x, start[k].x, 1e-6) << "particle " << k;
      ASSERT_NEAR(p.y, start[k].y + t * velocity[k].y, 1e-4) << "particle " << k << " step " << step;
      ASSERT_EQ(system.velocity(handles[k]).y, velocity[k].y);
      reordered |= system.indexOf(handles[k]) != k;
    }
  }
  EXPECT_TRUE(reordered);
}

TEST(ParticleApi, NullAndForeignHandlesAreInvalid) {
  Populated p;
  EXPECT_FALSE(p.system.isValid(ParticleHandle{}));
  EXPECT_FALSE(p.system.isValid(ParticleHandle{100000, 1}));
  EXPECT_FALSE(p.system.isValid(ParticleHandle{p.loose[0].slot, p.loose[0].generation + 1}));
  EXPECT_FALSE(p.system.isValid(GroupHandle{}));
  EXPECT_FALSE(p.system.isValid(GroupHandle{55, 1}));
  EXPECT_TRUE(p.system.isValid(p.group));
  for (ParticleHandle h : {ParticleHandle{}, ParticleHandle{100000, 1}, ParticleHandle{p.loose[0].slot, 0u}}) {
    EXPECT_REJECTED(p.system, p.system.indexOf(h), ErrorCode::kInvalidHandle);
    EXPECT_REJECTED(p.system, p.system.position(h), ErrorCode::kInvalidHandle);
    EXPECT_REJECTED(p.system, p.system.velocity(h), ErrorCode::kInvalidHandle);
    EXPECT_REJECTED(p.system, p.system.setPosition(h, {0, 0}), ErrorCode::kInvalidHandle);
    EXPECT_REJECTED(p.system, p.system.setVelocity(h, {0, 0}), ErrorCode::kInvalidHandle);
    EXPECT_REJECTED(p.system, p.system.setFlags(h, 0), ErrorCode::kInvalidHandle);
    EXPECT_REJECTED(p.system, p.system.lifetime(h), ErrorCode::kInvalidHandle);
    EXPECT_REJECTED(p.system, p.system.destroyParticle(h), ErrorCode::kInvalidHandle);
  }
  EXPECT_REJECTED(p.system, p.system.handleAt(p.system.particleCount()), ErrorCode::kInvalidArgument);
}

// ---- Destruction ------------------------------------------------------------------------

TEST(ParticleApi, DeferredDestroyRemovesAtTheNextStepAndTheHandleGoesStale) {
  ParticleSystem system(defaultDef());
  std::vector<ParticleHandle> handles;
  for (int k = 0; k < 10; ++k) {
    ParticleDef p;
    p.position = {0.5f * static_cast<float>(k), 0.0f};
    p.userData = static_cast<std::uintptr_t>(k);
    handles.push_back(system.createParticle(p));
  }
  system.destroyParticle(handles[3]);
  // Deferred: still there (a zombie) until the next step.
  EXPECT_EQ(system.particleCount(), 10u);
  ASSERT_TRUE(system.isValid(handles[3]));
  EXPECT_TRUE(system.flags()[system.indexOf(handles[3])] & kZombieParticle);
  system.step(kTimeStep, 1);
  EXPECT_EQ(system.particleCount(), 9u);
  EXPECT_FALSE(system.isValid(handles[3]));
  EXPECT_SURGE_ERROR(system.indexOf(handles[3]), ErrorCode::kInvalidHandle);
  EXPECT_SURGE_ERROR(system.position(handles[3]), ErrorCode::kInvalidHandle);
  EXPECT_REJECTED(system, system.destroyParticle(handles[3]), ErrorCode::kInvalidHandle);
  for (int k = 0; k < 10; ++k) {
    if (k == 3) continue;
    ASSERT_TRUE(system.isValid(handles[k]));
    EXPECT_EQ(system.userData()[system.indexOf(handles[k])], static_cast<std::uintptr_t>(k));
  }
  for (std::uintptr_t u : system.userData()) EXPECT_NE(u, 3u);
  // The freed slot is reused with a new generation: the old handle stays stale.
  ParticleDef p;
  p.userData = 99;
  const ParticleHandle fresh = system.createParticle(p);
  EXPECT_EQ(fresh.slot, handles[3].slot);
  EXPECT_NE(fresh.generation, handles[3].generation);
  EXPECT_TRUE(system.isValid(fresh));
  EXPECT_FALSE(system.isValid(handles[3]));
  EXPECT_EQ(system.userData()[system.indexOf(fresh)], 99u);
}

TEST(ParticleApi, DestroyParticlesInShapeRemovesExactlyTheInsideAndKeepsSurvivorOrder) {
  ParticleSystemDef def = defaultDef();
  def.gravity = {0.0f, 0.0f};
  ParticleSystem system(def);
  std::vector<Vec2> positions;
  std::vector<ParticleHandle> handles(30 * 30);
  for (int j = 0; j < 30; ++j)
    for (int i = 0; i < 30; ++i) positions.push_back({0.1f * static_cast<float>(i), 0.1f * static_cast<float>(j)});
  ParticleBatchDef batch;
  batch.positions = positions;
  system.createParticles(batch, handles);
  // Distinct user data per particle via the reverse creation order trick is not available
  // for a batch, so identify survivors by handle slot instead.
  std::vector<std::uint32_t> before;
  for (std::uint32_t i = 0; i < system.particleCount(); ++i) before.push_back(system.handleAt(i).slot);

  // A circle of radius 0.73 around a lattice point: squared lattice distances are k * 0.01,
  // never within 0.002 of 0.73^2 = 0.5329, so the inside set is unambiguous.
  const Shape circle = Shape::circle({0.0f, 0.0f}, 0.73f);
  const Transform xf{{1.4f, 1.5f}, 0.0f};
  std::set<std::uint32_t> inside;
  for (std::uint32_t i = 0; i < system.particleCount(); ++i) {
    const double dx = system.positionX()[i] - 1.4, dy = system.positionY()[i] - 1.5;
    if (dx * dx + dy * dy < 0.73 * 0.73) inside.insert(system.handleAt(i).slot);
  }
  ASSERT_GT(inside.size(), 100u);
  const std::uint32_t removed = system.destroyParticlesInShape(circle, xf);
  EXPECT_EQ(removed, inside.size());
  EXPECT_EQ(system.particleCount(), 900u - inside.size());
  std::vector<std::uint32_t> expected;
  for (std::uint32_t slot : before)
    if (!inside.count(slot)) expected.push_back(slot);
  std::vector<std::uint32_t> after;
  for (std::uint32_t i = 0; i < system.particleCount(); ++i) after.push_back(system.handleAt(i).slot);
  EXPECT_EQ(after, expected) << "survivors are not the outside particles in their previous order";
  for (std::size_t k = 0; k < handles.size(); ++k)
    EXPECT_EQ(system.isValid(handles[k]), !inside.count(handles[k].slot)) << "particle " << k;
  // Nothing left inside: a second call removes nothing.
  EXPECT_EQ(system.destroyParticlesInShape(circle, xf), 0u);
}

TEST(ParticleApi, DestroyParticlesInRotatedBoxAfterReordering) {
  ParticleSystem system(defaultDef());
  std::vector<ParticleHandle> handles;
  UnitRandom next{3u};
  for (int k = 0; k < 800; ++k) {
    ParticleDef p;
    p.position = {3.0f * next(), 3.0f * next()};
    p.userData = static_cast<std::uintptr_t>(k);
    handles.push_back(system.createParticle(p));
  }
  for (int step = 0; step < 5; ++step) system.step(kTimeStep, 2);  // Shuffles the order.
  std::vector<std::uintptr_t> before(system.userData().begin(), system.userData().end());
  ASSERT_FALSE(std::is_sorted(before.begin(), before.end()));
  const Shape box = Shape::box(0.6f, 0.3f, {0.0f, 0.0f}, 0.0f);
  const Transform xf{{1.5f, 1.2f}, 0.7f};
  std::set<std::uintptr_t> inside;
  for (std::uint32_t i = 0; i < system.particleCount(); ++i) {
    const Vec2 local = xf.applyInverse({system.positionX()[i], system.positionY()[i]});
    const bool in = std::abs(local.x) <= 0.6f && std::abs(local.y) <= 0.3f;
    // Skip the scene if a particle sits on the boundary (would make the check ambiguous).
    ASSERT_FALSE(std::abs(std::abs(local.x) - 0.6f) < 1e-4f && std::abs(local.y) <= 0.3f);
    if (in) inside.insert(system.userData()[i]);
  }
  ASSERT_GT(inside.size(), 10u);
  EXPECT_EQ(system.destroyParticlesInShape(box, xf), inside.size());
  std::vector<std::uintptr_t> expected;
  for (std::uintptr_t u : before)
    if (!inside.count(u)) expected.push_back(u);
  EXPECT_EQ(std::vector<std::uintptr_t>(system.userData().begin(), system.userData().end()), expected);
  for (std::size_t k = 0; k < handles.size(); ++k) {
    ASSERT_EQ(system.isValid(handles[k]), !inside.count(k));
    if (system.isValid(handles[k])) {
      EXPECT_EQ(system.userData()[system.indexOf(handles[k])], k);
    }
  }
}

TEST(ParticleApi, DestroyGroupRemovesItsParticlesOnly) {
  ParticleSystem system(defaultDef());
  const Shape box = Shape::box(0.2f, 0.2f);
  ParticleGroupDef a, b;
  a.shape = &box;
  a.userData = 1;
  b.shape = &box;
  b.position = {30 * 0.075f, 0.0f};  // A whole number of strides: same lattice cut as a.
  b.userData = 2;
  const GroupHandle ga = system.createGroup(a);
  const GroupHandle gb = system.createGroup(b);
  ParticleDef loose;
  loose.position = {-2.0f, 0.0f};
  loose.userData = 3;
  const ParticleHandle looseHandle = system.createParticle(loose);
  const std::uint32_t countA = system.groupInfo(ga).count, countB = system.groupInfo(gb).count;
  ASSERT_GT(countA, 10u);
  ASSERT_EQ(countA, countB);
  EXPECT_EQ(system.particleCount(), countA + countB + 1);
  EXPECT_EQ(system.groupCount(), 2u);
  const std::vector<ParticleHandle> membersA = system.groupParticles(ga);
  const std::vector<ParticleHandle> membersB = system.groupParticles(gb);
  system.step(kTimeStep, 1);

  system.destroyGroup(ga);
  EXPECT_EQ(system.particleCount(), countB + 1);
  EXPECT_EQ(system.groupCount(), 1u);
  EXPECT_FALSE(system.isValid(ga));
  for (ParticleHandle h : membersA) EXPECT_FALSE(system.isValid(h));
  for (ParticleHandle h : membersB) EXPECT_TRUE(system.isValid(h));
  EXPECT_TRUE(system.isValid(looseHandle));
  EXPECT_EQ(system.groupParticles(gb), membersB);
  EXPECT_EQ(system.groupInfo(gb).count, countB);
  for (std::uintptr_t u : system.userData()) EXPECT_NE(u, 1u);
  EXPECT_REJECTED(system, system.groupInfo(ga), ErrorCode::kInvalidHandle);
  EXPECT_REJECTED(system, system.groupParticles(ga), ErrorCode::kInvalidHandle);
  EXPECT_REJECTED(system, system.destroyGroup(ga), ErrorCode::kInvalidHandle);
  EXPECT_REJECTED(system, system.destroyGroup(GroupHandle{}), ErrorCode::kInvalidHandle);
  ParticleDef joinDead;
  joinDead.group = ga;
  EXPECT_REJECTED(system, system.createParticle(joinDead), ErrorCode::kInvalidHandle);
  system.step(kTimeStep, 1);
  EXPECT_EQ(system.particleCount(), countB + 1);
}

TEST(ParticleApi, GroupEmptiedByDestroyParticleDisappears) {
  ParticleSystem system(defaultDef());
  const std::vector<Vec2> points{{0, 0}, {1, 0}};
  ParticleGroupDef def;
  def.positions = points;
  const GroupHandle g = system.createGroup(def);
  for (ParticleHandle h : system.groupParticles(g)) system.destroyParticle(h);
  EXPECT_TRUE(system.isValid(g));
  system.step(kTimeStep, 1);
  EXPECT_EQ(system.particleCount(), 0u);
  EXPECT_FALSE(system.isValid(g));
  EXPECT_EQ(system.groupCount(), 0u);
  // With kParticleGroupCanBeEmpty the group outlives its particles.
  def.groupFlags = kParticleGroupCanBeEmpty;
  const GroupHandle keep = system.createGroup(def);
  for (ParticleHandle h : system.groupParticles(keep)) system.destroyParticle(h);
  system.step(kTimeStep, 1);
  EXPECT_TRUE(system.isValid(keep));
  EXPECT_EQ(system.groupInfo(keep).count, 0u);
  system.destroyGroup(keep);
  EXPECT_FALSE(system.isValid(keep));
  EXPECT_EQ(system.groupCount(), 0u);
}

// ---- Groups -----------------------------------------------------------------------------

TEST(ParticleApi, BoxGroupIsA10By10LatticeAtThreeQuarterDiameter) {
  ParticleSystem system(defaultDef(0.05f));
  const float s = 0.75f * 0.1f;
  // Half extents 4.75 strides about a half-integer lattice centre: 10 points per axis, none
  // near the boundary.
  const Shape box = Shape::box(4.75f * s, 4.75f * s);
  ParticleGroupDef def;
  def.shape = &box;
  def.position = {10.5f * s, -20.5f * s};
  def.userData = 5;
  def.strength = 0.5f;
  def.flags = kViscousParticle;
  const GroupHandle g = system.createGroup(def);
  ASSERT_EQ(system.particleCount(), 100u);
  const ParticleGroupInfo info = system.groupInfo(g);
  EXPECT_EQ(info.count, 100u);
  EXPECT_EQ(info.userData, 5u);
  EXPECT_EQ(info.strength, 0.5f);
  EXPECT_EQ(info.flags, static_cast<std::uint32_t>(kViscousParticle));
  const std::vector<ParticleHandle> members = system.groupParticles(g);
  ASSERT_EQ(members.size(), 100u);
  // Creation order is row-major: j (y) ascending, then i (x) ascending; each point is on the
  // world lattice (i * s, j * s) with i = 6..15, j = -25..-16.
  for (std::size_t k = 0; k < members.size(); ++k) {
    const Vec2 p = system.position(members[k]);
    const int i = 6 + static_cast<int>(k % 10), j = -25 + static_cast<int>(k / 10);
    EXPECT_NEAR(p.x, i * s, 1e-5) << "member " << k;
    EXPECT_NEAR(p.y, j * s, 1e-5) << "member " << k;
    EXPECT_NEAR(p.x / s, std::round(p.x / s), 1e-4);
    EXPECT_NEAR(p.y / s, std::round(p.y / s), 1e-4);
    EXPECT_EQ(system.flags()[system.indexOf(members[k])], static_cast<std::uint32_t>(kViscousParticle));
    EXPECT_EQ(system.groupSlots()[system.indexOf(members[k])], static_cast<std::int32_t>(g.slot));
    EXPECT_EQ(system.velocity(members[k]), (Vec2{0, 0}));
  }
  // An explicit stride of 0.1 m: again 10 x 10, now on multiples of 0.1.
  const Shape box2 = Shape::box(0.475f, 0.475f);
  def.shape = &box2;
  def.stride = 0.1f;
  def.position = {3.05f, 0.05f};
  const GroupHandle g2 = system.createGroup(def);
  const std::vector<ParticleHandle> members2 = system.groupParticles(g2);
  ASSERT_EQ(members2.size(), 100u);
  for (std::size_t k = 0; k < members2.size(); ++k) {
    const Vec2 p = system.position(members2[k]);
    EXPECT_NEAR(p.x, 0.1 * (26 + static_cast<int>(k % 10)), 1e-5);
    EXPECT_NEAR(p.y, 0.1 * (-4 + static_cast<int>(k / 10)), 1e-5);
  }
  EXPECT_EQ(system.groupCount(), 2u);
}

TEST(ParticleApi, CircleGroupCountMatchesLatticePointsInside) {
  ParticleSystem system(defaultDef(0.05f));
  const Shape circle = Shape::circle({0, 0}, 0.5f);
  ParticleGroupDef def;
  def.shape = &circle;
  const GroupHandle g = system.createGroup(def);
  // Lattice points (i, j) * 0.075 inside radius 0.5: i^2 + j^2 <= (0.5 / 0.075)^2 = 44.4.
  std::uint32_t expected = 0;
  for (int i = -7; i <= 7; ++i)
    for (int j = -7; j <= 7; ++j) expected += i * i + j * j <= 44 ? 1 : 0;
  EXPECT_EQ(system.groupInfo(g).count, expected);
  EXPECT_EQ(system.particleCount(), expected);
}

TEST(ParticleApi, GroupParticlesKeepCreationOrderAcrossSteps) {
  ParticleSystem system(defaultDef());
  const Shape box = Shape::box(0.4f, 0.4f);
  ParticleGroupDef def;
  def.shape = &box;
  def.position = {0.0f, 1.0f};
  const GroupHandle g = system.createGroup(def);
  const std::vector<ParticleHandle> initial = system.groupParticles(g);
  // Creation order at creation time: indices ascending (appended in order).
  for (std::size_t k = 0; k < initial.size(); ++k) EXPECT_EQ(system.indexOf(initial[k]), k);
  // Join more particles one by one, with distinct user data.
  std::vector<ParticleHandle> joined;
  for (int k = 0; k < 20; ++k) {
    ParticleDef p;
    p.position = {-1.0f + 0.1f * static_cast<float>(k), 2.0f};
    p.group = g;
    p.userData = 500u + static_cast<std::uintptr_t>(k);
    joined.push_back(system.createParticle(p));
  }
  for (int step = 0; step < 20; ++step) system.step(kTimeStep, 3);
  const std::vector<ParticleHandle> members = system.groupParticles(g);
  ASSERT_EQ(members.size(), initial.size() + joined.size());
  for (std::size_t k = 0; k < initial.size(); ++k) EXPECT_EQ(members[k], initial[k]);
  for (std::size_t k = 0; k < joined.size(); ++k) {
    EXPECT_EQ(members[initial.size() + k], joined[k]);
    EXPECT_EQ(system.userData()[system.indexOf(members[initial.size() + k])], 500u + k);
  }
  // Removing members keeps the order of the rest.
  system.destroyParticle(initial[3]);
  system.destroyParticle(joined[0]);
  system.step(kTimeStep, 1);
  std::vector<ParticleHandle> expected;
  for (std::size_t k = 0; k < initial.size(); ++k)
    if (k != 3) expected.push_back(initial[k]);
  for (std::size_t k = 1; k < joined.size(); ++k) expected.push_back(joined[k]);
  EXPECT_EQ(system.groupParticles(g), expected);
  EXPECT_EQ(system.groupInfo(g).count, expected.size());
}

TEST(ParticleApi, GroupVelocityIsRigidMotionAboutTheGroupOrigin) {
  ParticleSystem system(defaultDef());
  const Shape box = Shape::box(0.5f, 0.25f, {0.2f, 0.1f}, 0.0f);
  ParticleGroupDef def;
  def.shape = &box;
  def.position = {1.0f, 2.0f};
  def.angle = 0.3f;
  def.linearVelocity = {0.5f, -0.25f};
  def.angularVelocity = 2.0f;
  const GroupHandle g = system.createGroup(def);
  const std::vector<ParticleHandle> members = system.groupParticles(g);
  ASSERT_GT(members.size(), 50u);
  const Transform xf{def.position, def.angle};
  double maxRadius = 0;
  for (ParticleHandle h : members) {
    const Vec2 p = system.position(h), v = system.velocity(h);
    const double rx = static_cast<double>(p.x) - 1.0, ry = static_cast<double>(p.y) - 2.0;
    maxRadius = std::max(maxRadius, std::hypot(rx, ry));
    EXPECT_NEAR(v.x, 0.5 - 2.0 * ry, 1e-5);
    EXPECT_NEAR(v.y, -0.25 + 2.0 * rx, 1e-5);
    // Inside the rotated, offset box.
    const Vec2 local = xf.applyInverse(p);
    EXPECT_LE(std::abs(local.x - 0.2f), 0.5f + 1e-4f);
    EXPECT_LE(std::abs(local.y - 0.1f), 0.25f + 1e-4f);
  }
  EXPECT_GT(maxRadius, 0.5);  // The angular part was really exercised.
}

// ---- Lifetimes --------------------------------------------------------------------------

void expectLifetime(float timeStep, int stepsAlive, int stepsGone) {
  ParticleSystem system(defaultDef());
  ParticleDef mortal, immortal;
  mortal.lifetime = 0.5f;
  mortal.position = {0.0f, 0.0f};
  immortal.position = {5.0f, 0.0f};
  const ParticleHandle m = system.createParticle(mortal);
  const ParticleHandle forever = system.createParticle(immortal);
  EXPECT_NEAR(system.lifetime(m), 0.5f, 1e-6f);
  EXPECT_EQ(system.lifetime(forever), 0.0f);
  int step = 0;
  for (; step < stepsAlive; ++step) system.step(timeStep, 1);
  EXPECT_TRUE(system.isValid(m)) << "gone before its lifetime, after " << step << " steps of " << timeStep << " s";
  if (system.isValid(m)) {
    EXPECT_NEAR(system.lifetime(m), 0.5 - stepsAlive * static_cast<double>(timeStep), 1e-5);
  }
  for (; step < stepsGone; ++step) system.step(timeStep, 1);
  EXPECT_FALSE(system.isValid(m)) << "still alive after " << step << " steps of " << timeStep
                                  << " s = " << step * timeStep << " s";
  EXPECT_TRUE(system.isValid(forever));
  EXPECT_EQ(system.particleCount(), 1u);
}

TEST(ParticleApi, LifetimeExpiresAfterHalfASecondAt60Hz) { expectLifetime(1.0f / 60.0f, 29, 30); }

// Regression test for a bug fixed in 27a02c4: at 10 Hz a 0.5 s particle survived to 0.6 s. The
// remaining lifetime is a float decremented every step (core/src/step_pipeline.cpp,
// stageLifetimes), and the rounding of five subtractions of 0.1f left +1.49e-8 although
// 5 * 0.1f = 0.5000000075 > 0.5, so with the old test `lifetime <= 0` the particle lived a
// whole extra step (now: expired below half a lifetime granularity).
TEST(ParticleApi, LifetimeExpiresAfterHalfASecondAt10Hz) { expectLifetime(0.1f, 4, 5); }

TEST(ParticleApi, LifetimeOfBatchAndGroup) {
  ParticleSystem system(defaultDef());
  const std::vector<Vec2> points{{0, 0}, {1, 0}, {2, 0}};
  ParticleBatchDef batch;
  batch.positions = points;
  batch.lifetime = 0.25f;
  system.createParticles(batch);
  const Shape box = Shape::box(0.1f, 0.1f);
  ParticleGroupDef def;
  def.shape = &box;
  def.position = {5.0f, 5.0f};
  def.lifetime = 1.0f;
  const GroupHandle g = system.createGroup(def);
  const std::uint32_t groupSize = system.groupInfo(g).count;
  ASSERT_GT(groupSize, 0u);
  for (int k = 0; k < 20; ++k) system.step(1.0f / 60.0f, 1);  // 0.333 s
  EXPECT_EQ(system.particleCount(), groupSize);
  for (int k = 0; k < 45; ++k) system.step(1.0f / 60.0f, 1);  // 1.083 s
  EXPECT_EQ(system.particleCount(), 0u);
  EXPECT_FALSE(system.isValid(g));
}

// ---- Bad input: every one throws the right code and changes nothing ----------------------

TEST(ParticleApi, BadSingleParticlesAreRejected) {
  Populated p;
  ParticleSystem& s = p.system;
  auto def = [] {
    ParticleDef d;
    d.position = {3.0f, 3.0f};
    return d;
  };
  ParticleDef d = def();
  d.position = {kNaN, 0.0f};
  EXPECT_REJECTED(s, s.createParticle(d), ErrorCode::kInvalidArgument);
  d = def(), d.position = {0.0f, kInf};
  EXPECT_REJECTED(s, s.createParticle(d), ErrorCode::kInvalidArgument);
  d = def(), d.position = {-kInf, 0.0f};
  EXPECT_REJECTED(s, s.createParticle(d), ErrorCode::kInvalidArgument);
  d = def(), d.velocity = {0.0f, kNaN};
  EXPECT_REJECTED(s, s.createParticle(d), ErrorCode::kInvalidArgument);
  d = def(), d.velocity = {kInf, 0.0f};
  EXPECT_REJECTED(s, s.createParticle(d), ErrorCode::kInvalidArgument);
  for (std::uint32_t bad : {1u, 1u << 18, 1u << 31, kAllParticleFlags + 1u}) {
    d = def(), d.flags = bad;
    EXPECT_REJECTED(s, s.createParticle(d), ErrorCode::kInvalidArgument);
  }
  d = def(), d.lifetime = -0.5f;
  EXPECT_REJECTED(s, s.createParticle(d), ErrorCode::kInvalidArgument);
  d = def(), d.lifetime = kNaN;
  EXPECT_REJECTED(s, s.createParticle(d), ErrorCode::kInvalidArgument);
  d = def(), d.lifetime = kInf;
  EXPECT_REJECTED(s, s.createParticle(d), ErrorCode::kInvalidArgument);
  d = def(), d.group = GroupHandle{p.group.slot, p.group.generation + 1};
  EXPECT_REJECTED(s, s.createParticle(d), ErrorCode::kInvalidHandle);
  d = def(), d.group = GroupHandle{1234, 1};
  EXPECT_REJECTED(s, s.createParticle(d), ErrorCode::kInvalidHandle);
  // Every supported flag is accepted (the check is not too strict); barriers only in groups
  // (barrier_test.cpp).
  d = def(), d.flags = kAllParticleFlags & ~static_cast<std::uint32_t>(kZombieParticle | kBarrierParticle);
  EXPECT_NO_THROW(s.createParticle(d));
}

TEST(ParticleApi, BadBatchesAreAllOrNothing) {
  Populated p;
  ParticleSystem& s = p.system;
  std::vector<Vec2> positions(50), velocities(50);
  for (int k = 0; k < 50; ++k) positions[k] = {3.0f + 0.1f * static_cast<float>(k), 3.0f};
  ParticleBatchDef batch;
  batch.positions = positions;
  batch.velocities = velocities;
  velocities[49] = {kNaN, 0.0f};  // Only the last one is bad.
  EXPECT_REJECTED(s, s.createParticles(batch), ErrorCode::kInvalidArgument);
  velocities[49] = {0.0f, 0.0f};
  positions[20] = {kInf, 3.0f};
  EXPECT_REJECTED(s, s.createParticles(batch), ErrorCode::kInvalidArgument);
  positions[20] = {3.0f, 3.0f};
  std::vector<Vec2> shortVelocities(49);
  batch.velocities = shortVelocities;
  EXPECT_REJECTED(s, s.createParticles(batch), ErrorCode::kInvalidArgument);
  batch.velocities = velocities;
  std::vector<ParticleHandle> shortHandles(10);
  EXPECT_REJECTED(s, s.createParticles(batch, shortHandles), ErrorCode::kInvalidArgument);
  batch.flags = 1u << 20;
  EXPECT_REJECTED(s, s.createParticles(batch), ErrorCode::kInvalidArgument);
  batch.flags = 0;
  batch.lifetime = -1.0f;
  EXPECT_REJECTED(s, s.createParticles(batch), ErrorCode::kInvalidArgument);
  batch.lifetime = 0.0f;
  batch.group = GroupHandle{999, 3};
  EXPECT_REJECTED(s, s.createParticles(batch), ErrorCode::kInvalidHandle);
  batch.group = GroupHandle{};
  // And the good batch then goes in whole.
  std::vector<ParticleHandle> handles(50);
  const std::uint32_t before = s.particleCount();
  s.createParticles(batch, handles);
  EXPECT_EQ(s.particleCount(), before + 50);
  for (int k = 0; k < 50; ++k) EXPECT_EQ(s.position(handles[k]).x, positions[k].x);
}

TEST(ParticleApi, CapacityIsEnforcedForSingleBatchAndGroup) {
  ParticleSystemDef def = defaultDef();
  def.maxCount = 10;
  ParticleSystem s(def);
  for (int k = 0; k < 8; ++k) {
    ParticleDef p;
    p.position = {static_cast<float>(k), 0.0f};
    s.createParticle(p);
  }
  std::vector<Vec2> three{{0, 5}, {1, 5}, {2, 5}};
  ParticleBatchDef batch;
  batch.positions = three;
  EXPECT_REJECTED(s, s.createParticles(batch), ErrorCode::kCapacityExceeded);  // 8 + 3 > 10
  const Shape box = Shape::box(0.3f, 0.3f);
  ParticleGroupDef g;
  g.shape = &box;
  g.position = {0.0f, 10.0f};
  EXPECT_REJECTED(s, s.createGroup(g), ErrorCode::kCapacityExceeded);
  std::vector<Vec2> pair{{0, 5}, {1, 5}};
  batch.positions = pair;
  EXPECT_NO_THROW(s.createParticles(batch));  // exactly 10
  ParticleDef p;
  EXPECT_REJECTED(s, s.createParticle(p), ErrorCode::kCapacityExceeded);
  ParticleGroupDef one;
  const std::vector<Vec2> single{{0, 0}};
  one.positions = single;
  EXPECT_REJECTED(s, s.createGroup(one), ErrorCode::kCapacityExceeded);
  EXPECT_EQ(s.groupCount(), 0u);
  // Room again once a particle is gone.
  s.destroyParticle(s.handleAt(0));
  s.step(kTimeStep, 1);
  EXPECT_NO_THROW(s.createParticle(p));
  EXPECT_EQ(s.particleCount(), 10u);
}

TEST(ParticleApi, BadGroupsAreRejected) {
  Populated p;
  ParticleSystem& s = p.system;
  const Shape good = Shape::box(0.2f, 0.2f);
  auto def = [&] {
    ParticleGroupDef g;
    g.shape = &good;
    g.position = {5.0f, 5.0f};
    return g;
  };
  // Non-convex, degenerate (collinear), too few vertices, clockwise, NaN vertex, zero-radius
  // circle: all built by hand, bypassing the factories.
  Shape arrow;
  arrow.type = ShapeType::kPolygon;
  arrow.vertices = {{0, 0}, {1, 0}, {0.2f, 0.2f}, {0, 1}};
  Shape collinear;
  collinear.type = ShapeType::kPolygon;
  collinear.vertices = {{0, 0}, {1, 0}, {2, 0}};
  Shape two;
  two.type = ShapeType::kPolygon;
  two.vertices = {{0, 0}, {1, 0}};
  Shape clockwise;
  clockwise.type = ShapeType::kPolygon;
  clockwise.vertices = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};
  Shape nanVertex;
  nanVertex.type = ShapeType::kPolygon;
  nanVertex.vertices = {{0, 0}, {1, 0}, {kNaN, 1}};
  Shape dot;
  dot.type = ShapeType::kCircle;
  dot.radius = 0.0f;
  Shape nanCircle;
  nanCircle.type = ShapeType::kCircle;
  nanCircle.radius = kNaN;
  for (const Shape* bad : {&arrow, &collinear, &two, &clockwise, &nanVertex, &dot, &nanCircle}) {
    ParticleGroupDef g = def();
    g.shape = bad;
    EXPECT_REJECTED(s, s.createGroup(g), ErrorCode::kInvalidShape);
  }
  // The factories reject the same shapes.
  EXPECT_SURGE_ERROR(Shape::polygon({{0, 0}, {1, 0}, {0.2f, 0.2f}, {0, 1}}), ErrorCode::kInvalidShape);
  EXPECT_SURGE_ERROR(Shape::polygon({{0, 0}, {1, 0}, {2, 0}}), ErrorCode::kInvalidShape);

  ParticleGroupDef g = def();
  g.flags = 1u;
  EXPECT_REJECTED(s, s.createGroup(g), ErrorCode::kInvalidArgument);
  g = def(), g.groupFlags = 1u << 5;
  EXPECT_REJECTED(s, s.createGroup(g), ErrorCode::kInvalidArgument);
  g = def(), g.position = {kNaN, 0.0f};
  EXPECT_REJECTED(s, s.createGroup(g), ErrorCode::kInvalidArgument);
  g = def(), g.angle = kInf;
  EXPECT_REJECTED(s, s.createGroup(g), ErrorCode::kInvalidArgument);
  g = def(), g.linearVelocity = {0.0f, kNaN};
  EXPECT_REJECTED(s, s.createGroup(g), ErrorCode::kInvalidArgument);
  g = def(), g.angularVelocity = kNaN;
  EXPECT_REJECTED(s, s.createGroup(g), ErrorCode::kInvalidArgument);
  g = def(), g.strength = -1.0f;
  EXPECT_REJECTED(s, s.createGroup(g), ErrorCode::kInvalidArgument);
  g = def(), g.strength = kNaN;
  EXPECT_REJECTED(s, s.createGroup(g), ErrorCode::kInvalidArgument);
  g = def(), g.stride = -0.1f;
  EXPECT_REJECTED(s, s.createGroup(g), ErrorCode::kInvalidArgument);
  g = def(), g.stride = kNaN;
  EXPECT_REJECTED(s, s.createGroup(g), ErrorCode::kInvalidArgument);
  g = def(), g.lifetime = -1.0f;
  EXPECT_REJECTED(s, s.createGroup(g), ErrorCode::kInvalidArgument);
  // Huge angular velocity: finite def, but the particle velocities overflow.
  g = def(), g.position = {0.0f, 0.0f}, g.angularVelocity = 3e38f;
  Shape far = Shape::box(0.2f, 0.2f, {10.0f, 10.0f});
  g.shape = &far;
  EXPECT_REJECTED(s, s.createGroup(g), ErrorCode::kInvalidArgument);
  const std::vector<Vec2> withNaN{{0, 0}, {kNaN, 1}};
  g = def(), g.shape = nullptr, g.positions = withNaN;
  EXPECT_REJECTED(s, s.createGroup(g), ErrorCode::kInvalidArgument);
}

TEST(ParticleApi, BadSettersAndStepsAreRejected) {
  Populated p;
  ParticleSystem& s = p.system;
  const ParticleHandle h = p.loose[2];
  EXPECT_REJECTED(s, s.setPosition(h, {kNaN, 0}), ErrorCode::kInvalidArgument);
  EXPECT_REJECTED(s, s.setPosition(h, {0, kInf}), ErrorCode::kInvalidArgument);
  EXPECT_REJECTED(s, s.setVelocity(h, {kInf, 0}), ErrorCode::kInvalidArgument);
  EXPECT_REJECTED(s, s.setFlags(h, 1u << 19), ErrorCode::kInvalidArgument);
  EXPECT_REJECTED(s, s.step(kNaN, 1), ErrorCode::kInvalidArgument);
  EXPECT_REJECTED(s, s.step(-kTimeStep, 1), ErrorCode::kInvalidArgument);
  EXPECT_REJECTED(s, s.step(kInf, 1), ErrorCode::kInvalidArgument);
  EXPECT_REJECTED(s, s.step(kTimeStep, -1), ErrorCode::kInvalidArgument);
  EXPECT_REJECTED(s, s.setThreadCount(0), ErrorCode::kInvalidArgument);
  EXPECT_REJECTED(s, s.setThreadCount(-3), ErrorCode::kInvalidArgument);
  EXPECT_REJECTED(s, s.setThreadCount(257), ErrorCode::kInvalidArgument);
  EXPECT_EQ(s.threadCount(), 1);
  EXPECT_REJECTED(s, s.setRadius(-1.0f), ErrorCode::kInvalidArgument);
  EXPECT_REJECTED(s, s.setRadius(0.0f), ErrorCode::kInvalidArgument);
  EXPECT_REJECTED(s, s.setRadius(kNaN), ErrorCode::kInvalidArgument);
  EXPECT_REJECTED(s, s.setRadius(kInf), ErrorCode::kInvalidArgument);
  EXPECT_EQ(s.def().radius, 0.05f);
  EXPECT_REJECTED(s, s.setDamping(-1.0f), ErrorCode::kInvalidArgument);
  EXPECT_REJECTED(s, s.setDamping(kNaN), ErrorCode::kInvalidArgument);
  EXPECT_REJECTED(s, s.setGravityScale(kInf), ErrorCode::kInvalidArgument);
  EXPECT_REJECTED(s, s.setGravity({0.0f, kNaN}), ErrorCode::kInvalidArgument);
  Shape bad;
  bad.type = ShapeType::kCircle;
  bad.radius = -1.0f;
  EXPECT_REJECTED(s, s.destroyParticlesInShape(bad, Transform{}), ErrorCode::kInvalidShape);
  EXPECT_REJECTED(s, s.destroyParticlesInShape(Shape::circle({0, 0}, 10.0f), (Transform{{kNaN, 0}, 0})),
                  ErrorCode::kInvalidArgument);
  // A zero step is a no-op, not an error.
  const Snapshot before = snapshot(s);
  s.step(0.0f, 1);
  EXPECT_TRUE(before == snapshot(s));
  // The valid setters do take effect.
  s.setRadius(0.1f);
  EXPECT_EQ(s.def().radius, 0.1f);
  s.setThreadCount(2);
  EXPECT_EQ(s.threadCount(), 2);
}

TEST(ParticleApi, InvalidSystemDefsAreRejected) {
  std::vector<std::pair<const char*, ParticleSystemDef>> bad;
  auto add = [&bad](const char* name, auto mutate) {
    ParticleSystemDef d;
    mutate(d);
    bad.emplace_back(name, d);
  };
  add("radius 0", [](ParticleSystemDef& d) { d.radius = 0.0f; });
  add("radius -1", [](ParticleSystemDef& d) { d.radius = -1.0f; });
  add("radius NaN", [](ParticleSystemDef& d) { d.radius = kNaN; });
  add("radius Inf", [](ParticleSystemDef& d) { d.radius = kInf; });
  add("density 0", [](ParticleSystemDef& d) { d.density = 0.0f; });
  add("density -1", [](ParticleSystemDef& d) { d.density = -1.0f; });
  add("density NaN", [](ParticleSystemDef& d) { d.density = kNaN; });
  add("gravity NaN", [](ParticleSystemDef& d) { d.gravity = {kNaN, 0.0f}; });
  add("gravity Inf", [](ParticleSystemDef& d) { d.gravity = {0.0f, -kInf}; });
  add("gravityScale NaN", [](ParticleSystemDef& d) { d.gravityScale = kNaN; });
  add("lifetimeGranularity 0", [](ParticleSystemDef& d) { d.lifetimeGranularity = 0.0f; });
  add("lifetimeGranularity NaN", [](ParticleSystemDef& d) { d.lifetimeGranularity = kNaN; });
  add("threadCount 0", [](ParticleSystemDef& d) { d.threadCount = 0; });
  add("threadCount -1", [](ParticleSystemDef& d) { d.threadCount = -1; });
  add("threadCount 257", [](ParticleSystemDef& d) { d.threadCount = 257; });
  add("staticPressureIterations -1", [](ParticleSystemDef& d) { d.staticPressureIterations = -1; });
  add("maxCount above kMaxParticleCount", [](ParticleSystemDef& d) { d.maxCount = kMaxParticleCount + 1; });
  float ParticleSystemDef::*strengths[] = {&ParticleSystemDef::pressureStrength,
                                           &ParticleSystemDef::dampingStrength,
                                           &ParticleSystemDef::elasticStrength,
                                           &ParticleSystemDef::springStrength,
                                           &ParticleSystemDef::viscousStrength,
                                           &ParticleSystemDef::surfaceTensionPressureStrength,
                                           &ParticleSystemDef::surfaceTensionNormalStrength,
                                           &ParticleSystemDef::repulsiveStrength,
                                           &ParticleSystemDef::powderStrength,
                                           &ParticleSystemDef::ejectionStrength,
                                           &ParticleSystemDef::staticPressureStrength,
                                           &ParticleSystemDef::staticPressureRelaxation,
                                           &ParticleSystemDef::colorMixingStrength};
  for (auto field : strengths) {
    for (float value : {kNaN, kInf, -0.5f}) {
      ParticleSystemDef d;
      d.*field = value;
      bad.emplace_back("a strength", d);
    }
  }
  for (const auto& [name, d] : bad) {
    EXPECT_SURGE_ERROR(ParticleSystem{d}, ErrorCode::kInvalidArgument);
    EXPECT_SURGE_ERROR(validate(d), ErrorCode::kInvalidArgument);
    (void)name;
  }
  // The defaults and the limits themselves are valid.
  EXPECT_NO_THROW(validate(ParticleSystemDef{}));
  ParticleSystemDef edge;
  edge.threadCount = 256;
  edge.pressureStrength = 0.0f;
  edge.gravityScale = -1.0f;  // Negative gravity scale is allowed (anti-gravity).
  EXPECT_NO_THROW(validate(edge));
}

// ---- Degenerate scenes ------------------------------------------------------------------

TEST(ParticleApi, EmptySystemSteps) {
  ParticleSystem system(defaultDef());
  for (int k = 0; k < 3; ++k) EXPECT_NO_THROW(system.step(kTimeStep, 0));
  EXPECT_EQ(system.particleCount(), 0u);
  EXPECT_NEAR(system.time(), 3.0 * kTimeStep, 1e-9);
  EXPECT_EQ(system.profile().particleCount, 0u);
  EXPECT_EQ(system.profile().contactCount, 0u);
  EXPECT_TRUE(system.contacts().a.empty());
  EXPECT_EQ(system.destroyParticlesInShape(Shape::circle({0, 0}, 1.0f), Transform{}), 0u);
  // ... and after its last particle is gone.
  ParticleDef p;
  system.destroyParticle(system.createParticle(p));
  system.step(kTimeStep, 2);
  EXPECT_EQ(system.particleCount(), 0u);
  EXPECT_NO_THROW(system.step(kTimeStep, 2));
}

TEST(ParticleApi, CoincidentParticlesStayFiniteAndSeparate) {
  ParticleSystem system(defaultDef());
  std::vector<Vec2> points(50, Vec2{1.0f, 1.0f});
  ParticleBatchDef batch;
  batch.positions = points;
  system.createParticles(batch);
  for (int step = 0; step < 100; ++step) {
    system.step(kTimeStep, 3);
    for (std::uint32_t i = 0; i < system.particleCount(); ++i) {
      ASSERT_TRUE(std::isfinite(system.positionX()[i]) && std::isfinite(system.positionY()[i]) &&
                  std::isfinite(system.velocityX()[i]) && std::isfinite(system.velocityY()[i]) &&
                  std::isfinite(system.weights()[i]))
          << "particle " << i << " at step " << step;
    }
  }
  // Pressure pushed them apart.
  const auto [minX, maxX] = std::minmax_element(system.positionX().begin(), system.positionX().end());
  EXPECT_GT(*maxX - *minX, 0.1f);
}

}  // namespace
}  // namespace surge
