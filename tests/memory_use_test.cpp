// ParticleSystem::memoryUse: it accounts for the particle arrays and the contact buffers,
// and a plain water scene holds nothing for the stages it does not run.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "surge/particle_system.h"

namespace surge {
namespace {

std::size_t bytesOf(const std::vector<ParticleSystem::MemoryUse>& uses, std::string_view name) {
  for (const auto& use : uses)
    if (use.name == name) return use.bytes;
  ADD_FAILURE() << "no entry " << name;
  return 0;
}

TEST(MemoryUse, AccountsForParticlesAndContactsAndNothingAWaterSceneDoesNotUse) {
  ParticleSystemDef def;
  def.radius = 0.05f;
  ParticleSystem s(def);
  const Shape box = Shape::box(1.0f, 1.0f);
  ParticleGroupDef g;
  g.shape = &box;
  s.createGroup(g);
  for (int k = 0; k < 5; ++k) s.step(1.0f / 60.0f, 3);
  const auto uses = s.memoryUse();
  std::set<std::string_view> names;
  for (const auto& use : uses) {
    EXPECT_FALSE(use.name.empty());
    names.insert(use.name);
  }
  EXPECT_EQ(names.size(), uses.size()) << "names are unique";
  const std::size_t n = s.particleCount();
  // Positions, velocities, flags, weight and the cold arrays: at least 48 bytes a particle.
  EXPECT_GE(bytesOf(uses, "particle arrays"), 48 * n);
  EXPECT_GE(bytesOf(uses, "spare particle arrays (reorder targets)"), 16 * n);
  // Indices, weight and normal of every contact of the last substep.
  EXPECT_GE(bytesOf(uses, "contact buffers"), 20 * s.profile().contactCount);
  EXPECT_GT(s.profile().contactCount, 0u);
  for (const char* unused : {"material contact lists", "pairs and triads", "body contacts", "query grid",
                             "scratch of the rarer stages", "static pressure"})
    EXPECT_EQ(bytesOf(uses, unused), 0u) << unused << ": a water scene should hold nothing for it";
}

TEST(MemoryUse, AQueryBuildsItsGridAndSpringsTheirPairs) {
  ParticleSystemDef def;
  def.radius = 0.05f;
  ParticleSystem s(def);
  const Shape box = Shape::box(0.3f, 0.3f);
  ParticleGroupDef g;
  g.shape = &box, g.flags = kSpringParticle;
  s.createGroup(g);
  s.queryAabb(Aabb{{-0.1f, -0.1f}, {0.1f, 0.1f}});
  const auto uses = s.memoryUse();
  EXPECT_GE(bytesOf(uses, "query grid"), 4 * s.particleCount());
  EXPECT_GE(bytesOf(uses, "pairs and triads"), 20 * s.pairs().a.size());
}

}  // namespace
}  // namespace surge
