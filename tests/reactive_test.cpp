// Reactive particles (reactive.h): in the substep after they get the flag they are paired
// and joined in triads with what they touch, by the flags (as createGroup would), then
// lose it; nothing is doubled, unconnectable reactive particles are refused, and the bits
// do not depend on the thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "surge/error.h"
#include "motion_state.h"
#include "surge/particle_system.h"

namespace surge {
namespace {

constexpr float kRadius = 0.05f;
constexpr float kDiameter = 2 * kRadius;
constexpr float kDt = 1.0f / 60.0f;

ParticleSystemDef def(std::int32_t threads = 1, Vec2 gravity = {0.0f, 0.0f}) {
  ParticleSystemDef d;
  d.radius = kRadius;
  d.gravity = gravity;
  d.threadCount = threads;
  return d;
}

// A horizontal line of particles along y = 0 from x = -0.5 to 0.5.
void addLine(ParticleSystem& s, std::uint32_t flags) {
  const Shape line = Shape::edge({-0.5f, 0.0f}, {0.5f, 0.0f});
  ParticleGroupDef g;
  g.shape = &line, g.flags = flags;
  s.createGroup(g);
}

std::set<std::pair<std::uint32_t, std::uint32_t>> pairSlots(const ParticleSystem& s) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> out;
  const auto pairs = s.pairs();
  for (std::size_t k = 0; k < pairs.a.size(); ++k) {
    std::uint32_t a = s.handleAt(pairs.a[k]).slot, b = s.handleAt(pairs.b[k]).slot;
    out.insert({std::min(a, b), std::max(a, b)});
  }
  return out;
}

TEST(Reactive, PairsWithWhatItTouchesThenLosesTheFlag) {
  ParticleSystem s(def());
  addLine(s, kWallParticle);
  const std::size_t before = s.pairs().a.size();
  EXPECT_EQ(before, 0u) << "walls alone make no pairs";
  ParticleDef d;
  d.flags = kSpringParticle | kReactiveParticle;
  d.position = {0.01f, 0.5f * kDiameter};
  const ParticleHandle h = s.createParticle(d);
  // The wall particles it touches (closer than D), by brute force.
  std::set<std::uint32_t> touching;
  for (std::uint32_t i = 0; i + 1 < s.particleCount(); ++i) {
    const float dx = s.positionX()[i] - d.position.x, dy = s.positionY()[i] - d.position.y;
    if (dx * dx + dy * dy < kDiameter * kDiameter) touching.insert(s.handleAt(i).slot);
  }
  ASSERT_GE(touching.size(), 2u);
  s.step(kDt, 1);
  EXPECT_EQ(s.flags()[s.indexOf(h)] & kReactiveParticle, 0u) << "the flag is cleared";
  const auto pairs = pairSlots(s);
  EXPECT_EQ(pairs.size(), touching.size());
  for (const std::uint32_t wall : touching)
    EXPECT_TRUE(pairs.count({std::min(wall, h.slot), std::max(wall, h.slot)})) << "wall slot " << wall;
  // Made reactive again, it doubles nothing.
  s.setFlags(h, kSpringParticle | kReactiveParticle);
  s.step(kDt, 1);
  EXPECT_EQ(pairSlots(s), pairs);
  EXPECT_EQ(s.pairs().a.size(), pairs.size());
}

TEST(Reactive, AReactiveSpringParticleHangsFromAWallAndAPlainOneFalls) {
  for (const bool reactive : {false, true}) {
    ParticleSystem s(def(1, {0.0f, -10.0f}));
    addLine(s, kWallParticle);
    ParticleDef d;
    d.flags = kSpringParticle | (reactive ? std::uint32_t{kReactiveParticle} : 0u);
    d.position = {0.01f, -0.8f * kDiameter};
    const ParticleHandle h = s.createParticle(d);
    for (int k = 0; k < 60; ++k) s.step(kDt, 3);
    if (reactive) {
      EXPECT_GT(s.position(h).y, -1.5f * kDiameter);
    } else {
      EXPECT_LT(s.position(h).y, -1.0f);
    }
  }
}

TEST(Reactive, ElasticReactiveParticlesJoinTriadsThatHoldThem) {
  ParticleSystem s(def());
  const Shape box = Shape::box(0.3f, 0.3f);
  ParticleGroupDef g;
  g.shape = &box, g.flags = kElasticParticle;
  s.createGroup(g);
  const std::size_t triadsBefore = s.triads().a.size();
  ParticleDef d;
  d.flags = kElasticParticle | kReactiveParticle;
  d.position = {0.3f + 0.7f * kDiameter, 0.01f};
  const ParticleHandle h = s.createParticle(d);
  s.step(kDt, 1);
  const auto triads = s.triads();
  ASSERT_GT(triads.a.size(), triadsBefore);
  // Every new triad holds the new particle (the step may order the triads anew).
  const std::uint32_t index = s.indexOf(h);
  std::size_t holding = 0;
  for (std::size_t k = 0; k < triads.a.size(); ++k)
    holding += triads.a[k] == index || triads.b[k] == index || triads.c[k] == index;
  EXPECT_EQ(holding, triads.a.size() - triadsBefore);
  EXPECT_EQ(s.flags()[index] & kReactiveParticle, 0u);
  // Pulled away, the triads pull it back.
  s.setVelocity(h, {2.0f, 0.0f});
  for (int k = 0; k < 30; ++k) s.step(kDt, 3);
  EXPECT_LT(s.position(h).x, 0.3f + 2.0f * kDiameter);
}

TEST(Reactive, UnconnectableReactiveParticlesAreRefused) {
  ParticleSystem s(def());
  ParticleDef d;
  d.flags = kReactiveParticle | kViscousParticle;
  try {
    s.createParticle(d);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("kReactiveParticle"), std::string::npos) << e.what();
  }
  const ParticleHandle water = s.createParticle(ParticleDef{});
  EXPECT_THROW(s.setFlags(water, kReactiveParticle), Error);
  EXPECT_EQ(s.flags()[0], 0u);
  // In a rigid group it connects.
  const Shape box = Shape::box(0.1f, 0.1f);
  ParticleGroupDef g;
  g.shape = &box, g.flags = kReactiveParticle, g.groupFlags = kRigidParticleGroup;
  EXPECT_NO_THROW(s.createGroup(g));
}

std::vector<float> stateAfter(std::int32_t threads) {
  ParticleSystem s(def(threads, {0.0f, -10.0f}));
  addLine(s, kWallParticle);
  const Shape box = Shape::box(0.2f, 0.2f);
  ParticleGroupDef g;
  g.shape = &box, g.flags = kElasticParticle | kSpringParticle | kReactiveParticle, g.position = {0.0f, 0.3f};
  s.createGroup(g);
  g.flags = kSpringParticle, g.position = {0.45f, 0.3f};
  s.createGroup(g);
  for (int k = 0; k < 40; ++k) {
    s.step(kDt, 3);
    if (k == 20) {
      for (std::uint32_t i = 0; i < s.particleCount(); i += 7) s.setFlags(s.handleAt(i), s.flags()[i] | kReactiveParticle);
    }
  }
  std::vector<float> state = motionState(s);
  state.push_back(float(s.pairs().a.size())), state.push_back(float(s.triads().a.size()));
  return state;
}

TEST(Reactive, SameBitsOnAnyThreadCount) {
  const std::vector<float> one = stateAfter(1);
  EXPECT_EQ(stateAfter(2), one);
  EXPECT_EQ(stateAfter(3), one);
}

}  // namespace
}  // namespace surge
