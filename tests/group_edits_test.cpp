// joinGroups and splitGroup: particle counts, membership, flags, and the pairs and triads
// they make or keep; refusals.

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "surge/particle_system.h"

namespace surge {
namespace {

constexpr float kRadius = 0.05f;

ParticleSystem emptySystem() {
  ParticleSystemDef def;
  def.radius = kRadius;
  def.gravity = {0.0f, 0.0f};
  return ParticleSystem(def);
}

GroupHandle boxGroup(ParticleSystem& s, Vec2 at, std::uint32_t flags, std::uint32_t groupFlags = 0) {
  const Shape box = Shape::box(0.2f, 0.2f);
  ParticleGroupDef g;
  g.shape = &box, g.position = at, g.flags = flags, g.groupFlags = groupFlags;
  return s.createGroup(g);
}

std::set<std::uint32_t> slotsOf(const std::vector<ParticleHandle>& handles) {
  std::set<std::uint32_t> slots;
  for (const ParticleHandle h : handles) slots.insert(h.slot);
  return slots;
}

TEST(GroupEdits, JoinMovesTheParticlesAndMakesSpringsAcross) {
  ParticleSystem s = emptySystem();
  const GroupHandle a = boxGroup(s, {0.0f, 0.0f}, kSpringParticle);
  const GroupHandle b = boxGroup(s, {0.4f, 0.0f}, kSpringParticle | kViscousParticle, kSolidParticleGroup);
  const std::vector<ParticleHandle> inA = s.groupParticles(a), inB = s.groupParticles(b);
  const std::size_t pairsBefore = s.pairs().a.size();
  s.joinGroups(a, b);
  EXPECT_FALSE(s.isValid(b));
  EXPECT_EQ(s.groupCount(), 1u);
  std::vector<ParticleHandle> expected = inA;
  expected.insert(expected.end(), inB.begin(), inB.end());
  const std::vector<ParticleHandle> members = s.groupParticles(a);
  ASSERT_EQ(members.size(), expected.size());
  for (std::size_t k = 0; k < members.size(); ++k) EXPECT_EQ(members[k].slot, expected[k].slot);
  const ParticleGroupInfo info = s.groupInfo(a);
  EXPECT_EQ(info.flags, kSpringParticle | kViscousParticle);
  EXPECT_EQ(info.groupFlags, kSolidParticleGroup);
  for (std::uint32_t i = 0; i < s.particleCount(); ++i) EXPECT_EQ(s.groupSlots()[i], static_cast<std::int32_t>(a.slot));
  // The new pairs join a particle of each group, closer than a diameter.
  const std::set<std::uint32_t> slotsA = slotsOf(inA), slotsB = slotsOf(inB);
  const auto pairs = s.pairs();
  ASSERT_GT(pairs.a.size(), pairsBefore);
  for (std::size_t k = pairsBefore; k < pairs.a.size(); ++k) {
    const std::uint32_t sa = s.handleAt(pairs.a[k]).slot, sb = s.handleAt(pairs.b[k]).slot;
    EXPECT_TRUE((slotsA.count(sa) && slotsB.count(sb)) || (slotsA.count(sb) && slotsB.count(sa))) << k;
    EXPECT_LT(pairs.restLength[k], 2.0f * kRadius);
  }
  for (int k = 0; k < 10; ++k) s.step(1.0f / 60.0f, 3);
  for (std::uint32_t i = 0; i < s.particleCount(); ++i) ASSERT_TRUE(std::isfinite(s.positionX()[i]));
}

TEST(GroupEdits, JoinMakesElasticTriadsAcrossAndNoneForWater) {
  ParticleSystem s = emptySystem();
  const GroupHandle a = boxGroup(s, {0.0f, 0.0f}, kElasticParticle);
  const GroupHandle b = boxGroup(s, {0.4f, 0.0f}, kElasticParticle);
  const std::set<std::uint32_t> slotsA = slotsOf(s.groupParticles(a));
  const std::size_t triadsBefore = s.triads().a.size();
  s.joinGroups(a, b);
  const auto t = s.triads();
  ASSERT_GT(t.a.size(), triadsBefore);
  for (std::size_t k = triadsBefore; k < t.a.size(); ++k) {
    const int fromA = int(slotsA.count(s.handleAt(t.a[k]).slot)) + int(slotsA.count(s.handleAt(t.b[k]).slot)) +
                      int(slotsA.count(s.handleAt(t.c[k]).slot));
    EXPECT_TRUE(fromA == 1 || fromA == 2) << "a triad across the two groups";
  }
  const GroupHandle w1 = boxGroup(s, {3.0f, 0.0f}, 0), w2 = boxGroup(s, {3.4f, 0.0f}, 0);
  const std::size_t pairs = s.pairs().a.size(), triads = s.triads().a.size();
  s.joinGroups(w1, w2);
  EXPECT_EQ(s.pairs().a.size(), pairs);
  EXPECT_EQ(s.triads().a.size(), triads);
}

TEST(GroupEdits, JoinRefusesItselfAndStaleHandles) {
  ParticleSystem s = emptySystem();
  const GroupHandle a = boxGroup(s, {0.0f, 0.0f}, 0), b = boxGroup(s, {1.0f, 0.0f}, 0);
  EXPECT_THROW(s.joinGroups(a, a), Error);
  s.destroyGroup(b);
  try {
    s.joinGroups(a, b);
    ADD_FAILURE() << "a stale group was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidHandle);
  }
  EXPECT_TRUE(s.isValid(a));
}

TEST(GroupEdits, JoinRefusesGroupsThatOverlapBeyondThePairBound) {
  // Spring lattices at 0.34 D on one spot: each pairs a particle with up to 24 others, two
  // joined with 49 (within joinGroups' bound of 64), a third on top with 74.
  ParticleSystem s = emptySystem();
  const Shape box = Shape::box(0.2f, 0.2f);
  ParticleGroupDef g;
  g.shape = &box, g.flags = kSpringParticle, g.stride = 0.34f * 2.0f * kRadius;
  const GroupHandle a = s.createGroup(g), b = s.createGroup(g), c = s.createGroup(g);
  s.joinGroups(a, b);
  const std::size_t pairs = s.pairs().a.size(), count = s.particleCount();
  try {
    s.joinGroups(a, c);
    ADD_FAILURE() << "joinGroups accepted groups packed beyond the pair bound";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("too densely"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(s.isValid(a) && s.isValid(c)) << "a refusal changes nothing";
  EXPECT_EQ(s.groupCount(), 2u);
  EXPECT_EQ(s.pairs().a.size(), pairs);
  EXPECT_EQ(s.particleCount(), count);
}

TEST(GroupEdits, SplittingAPileKeepsItWholeWithoutListingItsPairs) {
  // 20,000 particles of a solid group within a diameter of each other (2e8 pairs): one part.
  ParticleSystem s = emptySystem();
  std::vector<Vec2> pile;
  for (int k = 0; k < 20000; ++k) pile.push_back({1e-6f * static_cast<float>(k % 100), 1e-6f * static_cast<float>(k / 100)});
  ParticleGroupDef g;
  g.positions = pile, g.groupFlags = kSolidParticleGroup;
  const GroupHandle group = s.createGroup(g);
  EXPECT_TRUE(s.splitGroup(group).empty());
  EXPECT_EQ(s.groupInfo(group).count, 20000u);
}

TEST(GroupEdits, SplitMakesAGroupOfEachConnectedPart) {
  ParticleSystem s = emptySystem();
  // A solid group of two blobs apart: 25 and 9 particles.
  std::vector<Vec2> points;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) points.push_back({0.075f * i, 0.075f * j});
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) points.push_back({2.0f + 0.075f * i, 0.075f * j});
  ParticleGroupDef g;
  g.positions = points, g.groupFlags = kSolidParticleGroup, g.flags = kElasticParticle, g.strength = 0.7f;
  g.userData = 7;
  const GroupHandle group = s.createGroup(g);
  const std::size_t triads = s.triads().a.size();
  const std::vector<GroupHandle> made = s.splitGroup(group);
  ASSERT_EQ(made.size(), 1u);
  EXPECT_EQ(s.groupInfo(group).count, 25u) << "the larger part stays";
  const ParticleGroupInfo part = s.groupInfo(made[0]);
  EXPECT_EQ(part.count, 9u);
  EXPECT_EQ(part.groupFlags, kSolidParticleGroup);
  EXPECT_EQ(part.flags, kElasticParticle);
  EXPECT_EQ(s.triads().a.size(), triads) << "pairs and triads are kept";
  EXPECT_EQ(s.splitGroup(group).size(), 0u) << "one part: nothing to split";
  for (int k = 0; k < 10; ++k) s.step(1.0f / 60.0f, 3);
  EXPECT_EQ(s.groupInfo(made[0]).count, 9u);
}

TEST(GroupEdits, SplittingWaterLeavesEveryParticleAlone) {
  ParticleSystem s = emptySystem();
  const Vec2 points[] = {{0.0f, 0.0f}, {0.07f, 0.0f}, {0.14f, 0.0f}};
  ParticleGroupDef g;
  g.positions = points;
  const GroupHandle group = s.createGroup(g);
  EXPECT_EQ(s.splitGroup(group).size(), 2u) << "water particles do not connect (LiquidFun's rule)";
  EXPECT_EQ(s.groupCount(), 3u);
  EXPECT_EQ(s.groupInfo(group).count, 1u);
}

}  // namespace
}  // namespace surge

namespace surge {
namespace {

// A group kept alive with no particles (kParticleGroupCanBeEmpty) splits into nothing, and
// joins as a group of none (found by api_sequence_fuzz: the split indexed an empty table).
TEST(GroupEdits, AnEmptyGroupSplitsIntoNothingAndJoins) {
  ParticleSystem s = emptySystem();
  const GroupHandle empty = boxGroup(s, {0.0f, 0.0f}, 0, kParticleGroupCanBeEmpty);
  const GroupHandle other = boxGroup(s, {1.0f, 0.0f}, kSpringParticle);
  s.destroyParticlesInShape(Shape::box(0.5f, 0.5f), Transform{});
  s.step(1.0f / 60.0f, 1);
  ASSERT_TRUE(s.isValid(empty));
  ASSERT_EQ(s.groupInfo(empty).count, 0u);
  EXPECT_TRUE(s.splitGroup(empty).empty());
  EXPECT_TRUE(s.isValid(empty));
  const std::uint32_t count = s.groupInfo(other).count;
  s.joinGroups(other, empty);
  EXPECT_EQ(s.groupInfo(other).count, count);
  EXPECT_FALSE(s.isValid(empty));
}

}  // namespace
}  // namespace surge
