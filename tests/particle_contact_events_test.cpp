// Particle contact events against a brute-force diff of the listened contact sets between
// steps (from contacts() after each step), identical for 1, 2 and 3 threads.

#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <set>
#include <vector>

#include "surge/particle_system.h"

namespace surge {
namespace {

using Event = ParticleSystem::ParticleContactEvent;

// The listened pairs touching now, by the definition: contacts() with a listener at one end.
std::set<Event> listenedPairs(const ParticleSystem& s) {
  std::set<Event> pairs;
  const ParticleSystem::ContactList c = s.contacts();
  for (std::size_t k = 0; k < c.a.size(); ++k) {
    if (!((s.flags()[c.a[k]] | s.flags()[c.b[k]]) & kParticleContactListenerParticle)) continue;
    ParticleHandle a = s.handleAt(c.a[k]), b = s.handleAt(c.b[k]);
    if (b.slot < a.slot) std::swap(a, b);
    pairs.insert({a, b});
  }
  return pairs;
}

// A listened block falls onto a block of plain water, some pairs touch and part.
ParticleSystem scene(int threads) {
  ParticleSystemDef def;
  def.radius = 0.05f;
  def.threadCount = threads;
  ParticleSystem s(def);
  const Shape floor = Shape::box(1.5f, 0.05f);
  ParticleGroupDef wall;
  wall.shape = &floor, wall.flags = kWallParticle;
  s.createGroup(wall);
  const Shape water = Shape::box(1.0f, 0.3f);
  ParticleGroupDef pool;
  pool.shape = &water, pool.position = {0.0f, 0.4f};
  s.createGroup(pool);
  const Shape drop = Shape::box(0.2f, 0.2f);
  ParticleGroupDef listened;
  listened.shape = &drop, listened.position = {0.0f, 1.4f}, listened.flags = kParticleContactListenerParticle;
  s.createGroup(listened);
  return s;
}

TEST(ParticleContactEvents, MatchABruteForceDiffOfContactSets) {
  ParticleSystem s = scene(2);
  std::set<Event> before;
  std::size_t begun = 0, ended = 0;
  for (int step = 0; step < 90; ++step) {
    s.step(1.0f / 60.0f, 3);
    const std::set<Event> now = listenedPairs(s);
    std::vector<Event> expectBegun, expectEnded;
    std::set_difference(now.begin(), now.end(), before.begin(), before.end(), std::back_inserter(expectBegun));
    std::set_difference(before.begin(), before.end(), now.begin(), now.end(), std::back_inserter(expectEnded));
    const auto gotBegun = s.particleContactsBegun(), gotEnded = s.particleContactsEnded();
    ASSERT_EQ(std::vector<Event>(gotBegun.begin(), gotBegun.end()), expectBegun) << "step " << step;
    ASSERT_EQ(std::vector<Event>(gotEnded.begin(), gotEnded.end()), expectEnded) << "step " << step;
    begun += expectBegun.size(), ended += expectEnded.size();
    before = now;
  }
  EXPECT_GT(begun, 200u) << "the block's own pairs and the splash";
  EXPECT_GT(ended, 10u);
  // The listeners destroyed: every pair they were in ends with the next step.
  for (std::uint32_t i = 0; i < s.particleCount(); ++i)
    if (s.flags()[i] & kParticleContactListenerParticle) s.destroyParticle(s.handleAt(i));
  s.step(1.0f / 60.0f, 3);
  EXPECT_EQ(s.particleContactsEnded().size(), before.size());
  EXPECT_TRUE(s.particleContactsBegun().empty());
  s.step(1.0f / 60.0f, 3);
  EXPECT_TRUE(s.particleContactsEnded().empty());
  EXPECT_EQ(s.profile().runs("particleContactEvents"), 0u) << "nothing left to listen to";
}

TEST(ParticleContactEvents, AreTheSameForAnyThreadCount) {
  std::vector<std::vector<Event>> runs;
  for (const int threads : {1, 2, 3}) {
    ParticleSystem s = scene(threads);
    std::vector<Event> all;
    for (int step = 0; step < 60; ++step) {
      s.step(1.0f / 60.0f, 3);
      all.insert(all.end(), s.particleContactsBegun().begin(), s.particleContactsBegun().end());
      all.insert(all.end(), s.particleContactsEnded().begin(), s.particleContactsEnded().end());
    }
    runs.push_back(all);
  }
  EXPECT_EQ(runs[0], runs[1]);
  EXPECT_EQ(runs[0], runs[2]);
}

TEST(ParticleContactEvents, AWaterSceneDoesNotRunTheStage) {
  ParticleSystemDef def;
  def.radius = 0.05f;
  ParticleSystem s(def);
  const Shape water = Shape::box(0.5f, 0.5f);
  ParticleGroupDef g;
  g.shape = &water;
  s.createGroup(g);
  s.step(1.0f / 60.0f, 3);
  EXPECT_EQ(s.profile().runs("particleContactEvents"), 0u);
  EXPECT_TRUE(s.particleContactsBegun().empty());
}

}  // namespace
}  // namespace surge
