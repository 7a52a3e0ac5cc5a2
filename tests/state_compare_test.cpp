// The determinism tests' bitwise state comparison (state_compare.h): that it tells apart
// what == on floats would not, and that it sees a change to each part of the state the
// public API can change.
#include "state_compare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "surge/particle_system.h"

namespace surge {
namespace {

std::string firstDifference(std::span<const float> a, std::span<const float> b) {
  testing::Differences d;
  d.compare("x", a, b);
  return d.first();
}

TEST(StateCompare, TellsSignedZerosAndNaNsApart) {
  const float zero[] = {1.0f, 0.0f}, negativeZero[] = {1.0f, -0.0f};
  EXPECT_EQ(firstDifference(zero, negativeZero), "x differs first at index 1: 0 vs -0 (bits 0x0 vs 0x80000000)");
  const float quiet[] = {std::numeric_limits<float>::quiet_NaN()};
  const float otherNaN[] = {-std::numeric_limits<float>::quiet_NaN()};
  EXPECT_TRUE(firstDifference(quiet, quiet).empty()) << "the same NaN bits are the same state";
  EXPECT_FALSE(firstDifference(quiet, otherNaN).empty());
  EXPECT_EQ(firstDifference(zero, std::span<const float>(zero, 1)), "x: sizes 2 vs 1");
}

// A few particles with colours, user data, a lifetime and a group.
ParticleSystem smallScene() {
  ParticleSystemDef def;
  def.radius = 0.05f;
  ParticleSystem system(def);
  const Shape box = Shape::box(0.2f, 0.2f);
  ParticleGroupDef group;
  group.shape = &box;
  group.flags = kSpringParticle;
  group.color = {10, 20, 30, 255};
  system.createGroup(group);
  ParticleDef loose;
  loose.position = {1.0f, 0.0f};
  loose.userData = 42;
  loose.lifetime = 2.0f;
  system.createParticle(loose);
  return system;
}

TEST(StateCompare, SeesEachChangeThroughTheApi) {
  struct Change {
    const char* expected;  // What the comparison must name first.
    std::function<void(ParticleSystem&)> apply;
  };
  const auto last = [](ParticleSystem& s) { return s.handleAt(s.particleCount() - 1); };
  const Change changes[] = {
      {"positionX",
       [&](ParticleSystem& s) {
         s.setPosition(last(s), {std::nextafter(1.0f, 2.0f), 0.0f});
       }},
      {"velocityY",
       [&](ParticleSystem& s) {
         s.setVelocity(last(s), {0.0f, -0.0f});
       }},  // From +0.
      {"flags", [&](ParticleSystem& s) { s.setFlags(last(s), kPowderParticle); }},
      {"flags", [&](ParticleSystem& s) { s.destroyParticle(last(s)); }},  // A zombie until the next step.
      {"handleAt",
       [&](ParticleSystem& s) {  // The last particle made again: same slot and state, next generation.
         ParticleDef again;
         again.position = s.position(last(s));
         again.userData = 42;
         again.lifetime = 2.0f;
         s.destroyParticlesInShape(Shape::circle(again.position, 0.01f), Transform{});
         s.createParticle(again);
       }},
  };
  const ParticleSystem reference = smallScene();
  for (const Change& change : changes) {
    ParticleSystem changed = smallScene();
    ASSERT_EQ(testing::firstStateDifference(reference, changed), "");
    change.apply(changed);
    const std::string diff = testing::firstStateDifference(reference, changed);
    EXPECT_EQ(diff.substr(0, std::string(change.expected).size()), change.expected) << diff;
  }
}

}  // namespace
}  // namespace surge
