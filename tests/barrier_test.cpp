// Barrier particles (barrier.h): the crossing test against hand-solved cases, then whole
// steps: no particle of another group passes between paired barrier particles, whether
// the barrier stands or sweeps (also as a rigid group), the change lasts for the move only,
// the bits do not depend on the thread count, and a barrier that could not be paired is
// refused.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "barrier.h"
#include "surge/error.h"
#include "motion_state.h"
#include "surge/particle_system.h"

namespace surge {
namespace {

using detail::barrierCrossing;

TEST(BarrierCrossing, StaticSegmentAndApproachingParticle) {
  // Segment (0,0)-(1,0) at rest; c at (0.25, 0.1) moving down at 1: crosses at t = 0.1, s = 0.25.
  double s = -1;
  ASSERT_TRUE(barrierCrossing(1, 0, 0, 0, 0.25, 0.1, 0, -1, 0.2, s));
  EXPECT_NEAR(s, 0.25, 1e-12);
  EXPECT_FALSE(barrierCrossing(1, 0, 0, 0, 0.25, 0.1, 0, -1, 0.1, s)) << "t = tMax is outside [0, tMax)";
  EXPECT_FALSE(barrierCrossing(1, 0, 0, 0, 0.25, 0.1, 0, 1, 1.0, s)) << "moving away: t < 0";
  EXPECT_FALSE(barrierCrossing(1, 0, 0, 0, 1.5, 0.1, 0, -1, 1.0, s)) << "passes beyond the end: s > 1";
  EXPECT_FALSE(barrierCrossing(1, 0, 0, 0, 0.5, 0.1, 1, 0, 1.0, s)) << "parallel: never crosses";
}

TEST(BarrierCrossing, TurningSegmentSweepsOverAParticle) {
  // Relative to a, b goes round: b - a = (1, 0) + t (0, 1); c at rest at (0.5, 0.2) relative to a.
  // cross((1, t), (0.5, 0.2)) = 0.2 - 0.5 t: t = 0.4, where the segment is (1, 0.4), s = 0.5.
  double s = -1;
  ASSERT_TRUE(barrierCrossing(1, 0, 0, 1, 0.5, 0.2, 0, 0, 1.0, s));
  EXPECT_NEAR(s, (1 * 0.5 + 0.4 * 0.2) / (1 + 0.16), 1e-12);
}

TEST(BarrierCrossing, QuadraticTakesTheFirstRootOnTheSegment) {
  // Both move: b - a = (1, 0) + t (0, 0.5), c - a = (0.5, 0.5) + t (0.2, -1). The crossing
  // solves -0.1 t^2 - 1.25 t + 0.5 = 0: t = (-12.5 + sqrt(176.25)) / 2 (the other root is
  // negative). There c - a = s (b - a).
  double s = -1;
  ASSERT_TRUE(barrierCrossing(1, 0, 0, 0.5, 0.5, 0.5, 0.2, -1, 1.0, s));
  const double t = (-12.5 + std::sqrt(176.25)) / 2;
  EXPECT_NEAR(s * 1.0, 0.5 + 0.2 * t, 1e-12);
  EXPECT_NEAR(s * 0.5 * t, 0.5 - t, 1e-12);
  EXPECT_FALSE(barrierCrossing(1, 0, 0, 0.5, 0.5, 0.5, 0.2, -1, 0.9 * t, s)) << "after tMax";
}

constexpr float kRadius = 0.05f;
constexpr float kDiameter = 2 * kRadius;
constexpr float kDt = 1.0f / 60.0f;

// A barrier along y = 0 from x = -1 to 1: a stroked edge of wall+barrier particles
// (paired: walls connect), or wall particles alone.
GroupHandle addLine(ParticleSystem& s, std::uint32_t flags, std::uint32_t groupFlags = 0, Vec2 velocity = {}) {
  const Shape line = Shape::edge({-1.0f, 0.0f}, {1.0f, 0.0f});
  ParticleGroupDef g;
  g.shape = &line, g.flags = flags, g.groupFlags = groupFlags, g.linearVelocity = velocity;
  g.stride = 0.9f * kDiameter;  // Gaps a fast particle can slip through without the barrier.
  return s.createGroup(g);
}

// Water particles above the line, fired straight down at the speed limit; how many end up
// below it.
int crossedAfter(std::uint32_t lineFlags, int steps) {
  ParticleSystemDef def = zeroGravityDef();
  def.pressureStrength = 0.0f;  // Nothing but the barrier (and the walls' damping) between them.
  ParticleSystem s(def);
  addLine(s, lineFlags);
  std::vector<ParticleHandle> water;
  for (int i = 0; i < 40; ++i) {
    ParticleDef p;
    p.position = {-0.8f + 0.04f * float(i), 0.3f};
    p.velocity = {0.0f, -0.9f * kDiameter / (kDt / 3)};
    water.push_back(s.createParticle(p));
  }
  for (int k = 0; k < steps; ++k) s.step(kDt, 3);
  int crossed = 0;
  for (const ParticleHandle h : water) crossed += s.position(h).y < 0.0f;
  return crossed;
}

TEST(Barrier, StopsFastParticlesThatPassBetweenWallParticles) {
  const int withoutBarrier = crossedAfter(kWallParticle, 20);
  EXPECT_GT(withoutBarrier, 0) << "the test needs a line that leaks without the barrier";
  EXPECT_EQ(crossedAfter(kWallParticle | kBarrierParticle, 20), 0);
}

// One barrier pair of wall particles pulled `span` apart along y = 0 (made 0.9 D apart), and
// a particle fired down through its middle: whether it ends up below.
bool crossesAPairSpanning(float span) {
  ParticleSystemDef def = zeroGravityDef();
  def.pressureStrength = 0.0f;
  ParticleSystem s(def);
  const Vec2 ends[] = {{0.0f, 0.0f}, {0.9f * kDiameter, 0.0f}};
  ParticleGroupDef g;
  g.positions = ends, g.flags = kWallParticle | kBarrierParticle;
  const GroupHandle pair = s.createGroup(g);
  s.setPosition(s.groupParticles(pair)[1], {span, 0.0f});
  ParticleDef p;
  p.position = {0.5f * span, 0.3f};
  p.velocity = {0.0f, -0.9f * kDiameter / (kDt / 3)};
  const ParticleHandle shot = s.createParticle(p);
  for (int k = 0; k < 20; ++k) s.step(kDt, 3);
  return s.position(shot).y < 0.0f;
}

TEST(Barrier, APairTornApartStopsActing) {
  EXPECT_FALSE(crossesAPairSpanning(3.0f * kDiameter)) << "stretched, still a barrier";
  EXPECT_TRUE(crossesAPairSpanning((detail::kMaxBarrierSpanDiameters + 1.0f) * kDiameter))
      << "beyond kMaxBarrierSpanDiameters it no longer is";
}

TEST(Barrier, TheChangeLastsForTheMoveOnly) {
  // A lone particle fast enough to be stopped more than D from the line (12 m/s: it would
  // reach the line within 2.5 substeps from 0.117 m) is held there, out of reach of any
  // contact, and keeps the velocity it had: the barrier stores no momentum.
  ParticleSystem s(zeroGravityDef());
  addLine(s, kWallParticle | kBarrierParticle);
  ParticleDef p;
  p.position = {0.0f, 0.25f};
  p.velocity = {0.0f, -12.0f};
  const ParticleHandle h = s.createParticle(p);
  for (int k = 0; k < 10; ++k) {
    s.step(kDt, 3);
    EXPECT_GT(s.position(h).y, kDiameter) << "step " << k;
    EXPECT_EQ(s.velocity(h).y, -12.0f) << "step " << k;
    EXPECT_EQ(s.velocity(h).x, 0.0f) << "step " << k;
  }
  EXPECT_EQ(s.profile().contactCount, 0u);
}

// A barrier driven at 8 m/s through a cloud of resting water; how many water particles
// end on the side the barrier came from, and whether any came through it.
struct Sweep {
  int behind = 0;
  std::vector<float> state;
};

Sweep sweep(std::uint32_t lineFlags, std::uint32_t groupFlags, std::int32_t threads) {
  ParticleSystemDef def = zeroGravityDef(threads);
  ParticleSystem s(def);
  const float speed = 8.0f;
  // The line is driven: its particles get the sweep's velocity before every step.
  const GroupHandle line = addLine(s, lineFlags, groupFlags);
  std::vector<ParticleHandle> driven;
  for (std::uint32_t i = 0; i < s.particleCount(); ++i) driven.push_back(s.handleAt(i));
  std::vector<ParticleHandle> water;
  for (int row = 0; row < 6; ++row)
    for (int column = 0; column < 30; ++column) {
      ParticleDef p;
      p.position = {-0.6f + 0.04f * float(column), 0.3f + 0.12f * float(row)};
      water.push_back(s.createParticle(p));
    }
  for (int k = 0; k < 12; ++k) {
    for (const ParticleHandle h : driven) s.setVelocity(h, {0.0f, speed});
    s.step(kDt, 3);
  }
  Sweep result;
  EXPECT_GT(s.groupInfo(line).center.y, 1.0f) << "the line swept through the cloud";
  // A spring line bends where the water holds it back: behind is below the line where the
  // particle is (between the two line particles either side of it, in the line's order).
  for (const ParticleHandle h : water) {
    const Vec2 w = s.position(h);
    for (std::size_t i = 0; i + 1 < driven.size(); ++i) {
      const Vec2 l = s.position(driven[i]), r = s.position(driven[i + 1]);
      if (!(l.x <= w.x && w.x < r.x)) continue;
      const float lineY = l.y + (r.y - l.y) * (w.x - l.x) / (r.x - l.x);
      result.behind += w.y < lineY;
    }
  }
  result.state = motionState(s);
  return result;
}

TEST(Barrier, ASweepingSpringBarrierPushesWaterAhead) {
  // Spring+barrier particles sweeping up (springs hold the line together).
  EXPECT_GT(sweep(kSpringParticle, 0, 1).behind, 0) << "without the barrier some water slips through";
  EXPECT_EQ(sweep(kSpringParticle | kBarrierParticle, 0, 1).behind, 0);
}

TEST(Barrier, ASweepingRigidBarrierPushesWaterAhead) {
  EXPECT_GT(sweep(0, kRigidParticleGroup, 1).behind, 0) << "without the barrier some water slips through";
  EXPECT_EQ(sweep(kBarrierParticle, kRigidParticleGroup, 1).behind, 0);
}

TEST(Barrier, SameBitsOnAnyThreadCount) {
  for (const std::uint32_t groupFlags : {0u, std::uint32_t{kRigidParticleGroup}}) {
    const std::uint32_t flags = kBarrierParticle | (groupFlags ? 0u : std::uint32_t{kSpringParticle});
    const Sweep one = sweep(flags, groupFlags, 1);
    EXPECT_EQ(sweep(flags, groupFlags, 2).state, one.state);
    EXPECT_EQ(sweep(flags, groupFlags, 3).state, one.state);
  }
}

TEST(Barrier, UnpairableBarriersAreRefusedByName) {
  ParticleSystem s(zeroGravityDef());
  ParticleDef lone;
  lone.flags = kBarrierParticle;
  EXPECT_THROW(s.createParticle(lone), Error);
  const Vec2 positions[] = {{0, 0}, {0.05f, 0}};
  ParticleBatchDef batch;
  batch.flags = kBarrierParticle, batch.positions = positions;
  EXPECT_THROW(s.createParticles(batch), Error);
  try {
    addLine(s, kBarrierParticle);  // Water with the barrier flag cannot be paired.
    ADD_FAILURE() << "createGroup accepted a barrier group that cannot be paired";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("kBarrierParticle"), std::string::npos) << e.what();
  }
  {
    const Shape line = Shape::edge({-1.0f, 0.0f}, {1.0f, 0.0f});
    ParticleGroupDef sparse;
    sparse.shape = &line, sparse.flags = kWallParticle | kBarrierParticle, sparse.stride = 1.5f * kDiameter;
    EXPECT_THROW(s.createGroup(sparse), Error) << "particles too far apart to be paired";
  }
  {
    // Packed so densely that every particle is within a diameter of every other: all N^2 / 2
    // pairs, each scanning the pile for crossings every substep.
    const Shape disc = Shape::circle({0.0f, 0.0f}, 0.4f * kDiameter);
    ParticleGroupDef pile;
    pile.shape = &disc, pile.flags = kWallParticle | kBarrierParticle, pile.stride = 0.02f * kDiameter;
    try {
      s.createGroup(pile);
      ADD_FAILURE() << "createGroup accepted a barrier group packed beyond the pair bound";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
      EXPECT_NE(std::string(e.what()).find("packed too densely"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(s.particleCount(), 0u) << "a refusal changes nothing";
  const ParticleHandle water = s.createParticle(ParticleDef{});
  EXPECT_THROW(s.setFlags(water, kBarrierParticle), Error);
  EXPECT_EQ(s.flags()[0], 0u);
  // A particle of a barrier group keeps its barrier flag through setFlags.
  addLine(s, kWallParticle | kBarrierParticle);
  const ParticleHandle member = s.handleAt(1);  // The line's first particle.
  EXPECT_NO_THROW(s.setFlags(member, kWallParticle | kBarrierParticle | kColorMixingParticle));
}

}  // namespace
}  // namespace surge
