// The particle contact filter (setParticleContactFilter): asked only for pairs with the
// filter flag, once per pair and substep, in an order that does not depend on the thread
// count; a refused pair exchanges nothing; an accepting filter changes no bit.
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include "motion_state.h"
#include "surge/particle_system.h"

namespace surge {
namespace {

constexpr float kDt = 1.0f / 60.0f;

TEST(ContactFilter, ARefusedPairExchangesNothing) {
  for (const bool collide : {false, true}) {
    ParticleSystem s(zeroGravityDef());
    // Two particles closing in on each other: damping slows them if they are a contact.
    ParticleDef d;
    d.flags = kParticleContactFilterParticle;
    d.velocity = {1.0f, 0.0f};
    const ParticleHandle a = s.createParticle(d);
    d.flags = 0, d.position = {0.08f, 0.0f}, d.velocity = {-1.0f, 0.0f};
    const ParticleHandle b = s.createParticle(d);
    std::set<std::pair<std::uint32_t, std::uint32_t>> asked;
    s.setParticleContactFilter([&](ParticleHandle x, ParticleHandle y) {
      asked.insert({x.slot, y.slot});
      return collide;
    });
    s.step(kDt, 1);
    EXPECT_EQ(asked.size(), 1u);
    EXPECT_TRUE(asked.count({a.slot, b.slot}) || asked.count({b.slot, a.slot}));
    if (collide) {
      EXPECT_LT(s.velocity(a).x, 1.0f);
      EXPECT_GT(s.velocity(b).x, -1.0f);
    } else {
      EXPECT_EQ(s.velocity(a).x, 1.0f);
      EXPECT_EQ(s.velocity(b).x, -1.0f);
      EXPECT_EQ(s.profile().contactCount, 0u);
    }
  }
}

// A block of water, every third particle with the filter flag, falling on a wall floor; the
// filter refuses pairs whose slots differ by a multiple of 5.
struct FilteredRun {
  std::vector<float> state;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> asked;
  std::size_t flaggedAsked = 0, unflaggedAsked = 0;
};

FilteredRun run(std::int32_t threads, bool filter, bool refuseSome) {
  ParticleSystemDef def = zeroGravityDef(threads);
  def.gravity = {0.0f, -10.0f};
  ParticleSystem s(def);
  const Shape floor = Shape::box(1.0f, 0.05f);
  ParticleGroupDef g;
  g.shape = &floor, g.flags = kWallParticle;
  s.createGroup(g);
  const Shape block = Shape::box(0.4f, 0.3f);
  g.shape = &block, g.flags = 0, g.position = {0.0f, 0.45f};
  s.createGroup(g);
  std::set<std::uint32_t> flaggedSlots;  // The filter may not ask the system: it is stepping.
  for (std::uint32_t i = 0; i < s.particleCount(); i += 3) {
    if (s.flags()[i] & kWallParticle) continue;
    s.setFlags(s.handleAt(i), kParticleContactFilterParticle);
    flaggedSlots.insert(s.handleAt(i).slot);
  }
  FilteredRun r;
  if (filter) {
    s.setParticleContactFilter([&](ParticleHandle x, ParticleHandle y) {
      r.asked.push_back({x.slot, y.slot});
      const bool flagged = flaggedSlots.count(x.slot) || flaggedSlots.count(y.slot);
      (flagged ? r.flaggedAsked : r.unflaggedAsked) += 1;
      return !refuseSome || (x.slot > y.slot ? x.slot - y.slot : y.slot - x.slot) % 5 != 0;
    });
  }
  for (int k = 0; k < 20; ++k) s.step(kDt, 3);
  r.state = motionState(s);
  return r;
}

TEST(ContactFilter, AcceptingEverythingChangesNoBit) {
  EXPECT_EQ(run(1, true, false).state, run(1, false, false).state);
}

TEST(ContactFilter, RefusingSomeChangesTheMotion) {
  EXPECT_NE(run(1, true, true).state, run(1, false, false).state);
}

TEST(ContactFilter, AskedOnlyForFlaggedPairsInTheSameOrderOnAnyThreadCount) {
  const FilteredRun one = run(1, true, true);
  EXPECT_GT(one.flaggedAsked, 0u);
  EXPECT_EQ(one.unflaggedAsked, 0u);
  for (const std::int32_t threads : {2, 3}) {
    const FilteredRun many = run(threads, true, true);
    EXPECT_EQ(many.asked, one.asked) << threads << " threads";
    EXPECT_EQ(many.state, one.state) << threads << " threads";
  }
}

TEST(ContactFilter, AThrowingFilterEndsTheStepAndTheSystemGoesOn) {
  ParticleSystem s(zeroGravityDef(2));
  ParticleDef d;
  d.flags = kParticleContactFilterParticle;
  s.createParticle(d);
  d.position = {0.05f, 0.0f};
  s.createParticle(d);
  s.setParticleContactFilter([](ParticleHandle, ParticleHandle) -> bool { throw std::runtime_error("filter"); });
  EXPECT_THROW(s.step(kDt, 3), std::runtime_error);
  s.setParticleContactFilter({});
  EXPECT_NO_THROW(s.step(kDt, 3));
  EXPECT_EQ(s.particleCount(), 2u);
  EXPECT_LT(s.positionX()[0], s.positionX()[1]);
}

}  // namespace
}  // namespace surge
