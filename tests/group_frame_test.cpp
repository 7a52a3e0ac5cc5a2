// Group frames and rest offsets (groupInfo().position/angle, restOffset): a rigid group's
// frame moves with it, so each particle's rest offset placed by the frame stays on the
// particle; other groups' frames stay where createGroup put them; splits and joins say
// where their particles sit.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "motion_state.h"
#include "surge/particle_system.h"

namespace surge {
namespace {

constexpr float kDt = 1.0f / 60.0f;

GroupHandle spinningBox(ParticleSystem& s, std::uint32_t groupFlags) {
  const Shape box = Shape::box(0.3f, 0.2f);
  ParticleGroupDef g;
  g.shape = &box, g.groupFlags = groupFlags, g.flags = groupFlags ? 0u : std::uint32_t{kElasticParticle};
  g.position = {1.0f, 2.0f}, g.angle = 0.3f;
  g.linearVelocity = {0.5f, -0.25f}, g.angularVelocity = 2.0f;
  return s.createGroup(g);
}

float angleDifference(float a, float b) {
  return std::remainder(a - b, 2.0f * std::numbers::pi_v<float>);
}

TEST(GroupFrame, RestOffsetsAreTheCreationLocalPlaces) {
  ParticleSystem s(zeroGravityDef());
  const GroupHandle g = spinningBox(s, kRigidParticleGroup);
  const ParticleGroupInfo info = s.groupInfo(g);
  EXPECT_EQ(info.position.x, 1.0f);
  EXPECT_EQ(info.position.y, 2.0f);
  EXPECT_FLOAT_EQ(info.angle, 0.3f);
  const Transform frame{info.position, info.angle};
  for (std::uint32_t i = 0; i < s.particleCount(); ++i) {
    const Vec2 offset = s.restOffset(s.handleAt(i));
    EXPECT_LE(std::abs(offset.x), 0.3f + 1e-5f);
    EXPECT_LE(std::abs(offset.y), 0.2f + 1e-5f);
    const Vec2 placed = frame.apply(offset);
    EXPECT_NEAR(placed.x, s.positionX()[i], 1e-5f);
    EXPECT_NEAR(placed.y, s.positionY()[i], 1e-5f);
  }
  const ParticleHandle lone = s.createParticle(ParticleDef{});
  EXPECT_EQ(s.restOffset(lone).x, 0.0f);
  EXPECT_EQ(s.restOffset(lone).y, 0.0f);
}

TEST(GroupFrame, ARigidGroupsFrameCarriesItsParticles) {
  ParticleSystem s(zeroGravityDef());
  const GroupHandle g = spinningBox(s, kRigidParticleGroup);
  for (int k = 0; k < 90; ++k) s.step(kDt, 3);
  const ParticleGroupInfo info = s.groupInfo(g);
  // Turned by about 2 rad/s x 1.5 s: the spin decays a little (LiquidFun's rigid motion
  // takes Omega from chord velocities, sin(Omega dt) / dt, every substep).
  EXPECT_NEAR(angleDifference(info.angle, 0.3f + 2.0f * 90 * kDt), 0.0f, 0.02f);
  const Transform frame{info.position, info.angle};
  for (std::uint32_t i = 0; i < s.particleCount(); ++i) {
    const Vec2 placed = frame.apply(s.restOffset(s.handleAt(i)));
    EXPECT_NEAR(placed.x, s.positionX()[i], 1e-3f) << i;
    EXPECT_NEAR(placed.y, s.positionY()[i], 1e-3f) << i;
  }
}

TEST(GroupFrame, OtherGroupsKeepTheirCreationFrame) {
  ParticleSystem s(zeroGravityDef());
  const GroupHandle g = spinningBox(s, 0);
  for (int k = 0; k < 30; ++k) s.step(kDt, 3);
  const ParticleGroupInfo info = s.groupInfo(g);
  EXPECT_EQ(info.position.x, 1.0f);
  EXPECT_EQ(info.position.y, 2.0f);
  EXPECT_FLOAT_EQ(info.angle, 0.3f);
}

TEST(GroupFrame, SplitPartsGetTheWorldsFrameAndJoinsTheJoinedGroups) {
  ParticleSystem s(zeroGravityDef());
  // Two separate blocks of spring particles in one group (positions given), split apart.
  std::vector<Vec2> points;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      points.push_back({0.075f * float(i), 0.075f * float(j)});
      points.push_back({1.0f + 0.075f * float(i), 0.075f * float(j)});
    }
  ParticleGroupDef g;
  g.flags = kSpringParticle, g.positions = points, g.position = {0.5f, 0.5f};
  const GroupHandle whole = s.createGroup(g);
  const std::vector<GroupHandle> parts = s.splitGroup(whole);
  ASSERT_EQ(parts.size(), 1u);
  const ParticleGroupInfo part = s.groupInfo(parts[0]);
  EXPECT_EQ(part.position.x, 0.0f);
  EXPECT_EQ(part.angle, 0.0f);
  EXPECT_EQ(s.groupInfo(whole).position.x, 0.5f) << "the largest part keeps the frame";
  for (std::uint32_t i = 0; i < s.particleCount(); ++i) {
    const bool inPart = s.groupSlots()[i] == static_cast<std::int32_t>(parts[0].slot);
    const Vec2 offset = s.restOffset(s.handleAt(i));
    const Vec2 expected = inPart ? Vec2{s.positionX()[i], s.positionY()[i]}
                                 : Vec2{s.positionX()[i] - 0.5f, s.positionY()[i] - 0.5f};
    EXPECT_NEAR(offset.x, expected.x, 1e-6f);
    EXPECT_NEAR(offset.y, expected.y, 1e-6f);
  }
  s.joinGroups(whole, parts[0]);
  for (std::uint32_t i = 0; i < s.particleCount(); ++i) {
    EXPECT_NEAR(s.restOffset(s.handleAt(i)).x, s.positionX()[i] - 0.5f, 1e-6f);
    EXPECT_NEAR(s.restOffset(s.handleAt(i)).y, s.positionY()[i] - 0.5f, 1e-6f);
  }
}

}  // namespace
}  // namespace surge
