// Destruction events: every particle with kDestructionListenerParticle is reported once
// however it goes (destroyParticle, its lifetime, destroyParticlesInShape, destroyGroup),
// with its handle, user data and position; particles without the flag are not.

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <vector>

#include "surge/particle_system.h"

namespace surge {
namespace {

ParticleDef listened(Vec2 position, std::uintptr_t userData, float lifetime = 0.0f) {
  ParticleDef d;
  d.position = position, d.userData = userData, d.lifetime = lifetime;
  d.flags = kDestructionListenerParticle;
  return d;
}

std::set<std::uintptr_t> userDataOf(const std::vector<ParticleSystem::DestructionEvent>& events) {
  std::set<std::uintptr_t> data;
  for (const auto& e : events) data.insert(e.userData);
  EXPECT_EQ(data.size(), events.size()) << "each particle once";
  return data;
}

TEST(DestructionEvents, EveryWayOfGoingIsReportedOnce) {
  ParticleSystemDef def;
  def.radius = 0.05f;
  def.gravity = {0.0f, 0.0f};
  ParticleSystem s(def);
  const ParticleHandle byCall = s.createParticle(listened({0.0f, 0.0f}, 1));
  s.createParticle(listened({1.0f, 0.0f}, 2, 0.05f));  // Three steps of 1/60 s.
  s.createParticle(listened({2.0f, 0.0f}, 3));          // In the shape below.
  ParticleDef quiet;
  quiet.position = {2.05f, 0.0f}, quiet.userData = 99;  // Destroyed too, but not listened to.
  s.createParticle(quiet);
  const Vec2 inGroup[] = {{0.0f, 0.0f}, {0.08f, 0.0f}};
  ParticleGroupDef g;
  g.positions = inGroup, g.position = {5.0f, 0.0f}, g.flags = kDestructionListenerParticle, g.userData = 4;
  const GroupHandle group = s.createGroup(g);

  s.destroyParticle(byCall);
  EXPECT_TRUE(s.takeDestructionEvents().empty()) << "a destroyed particle leaves at the next step";
  s.step(1.0f / 60.0f, 1);
  const auto first = s.takeDestructionEvents();
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].particle.slot, byCall.slot);
  EXPECT_EQ(first[0].particle.generation, byCall.generation);
  EXPECT_EQ(first[0].userData, 1u);
  EXPECT_EQ(first[0].position.x, 0.0f);
  EXPECT_TRUE(s.takeDestructionEvents().empty()) << "taken means cleared";

  const Shape box = Shape::box(0.2f, 0.2f);
  EXPECT_EQ(s.destroyParticlesInShape(box, Transform{{2.0f, 0.0f}, 0.0f}), 2u);
  EXPECT_EQ(userDataOf(s.takeDestructionEvents()), (std::set<std::uintptr_t>{3}));

  s.destroyGroup(group);
  const auto groupEvents = s.takeDestructionEvents();
  EXPECT_EQ(groupEvents.size(), 2u);
  for (const auto& e : groupEvents) EXPECT_EQ(e.userData, 4u);

  for (int k = 0; k < 3; ++k) s.step(1.0f / 60.0f, 1);
  EXPECT_EQ(userDataOf(s.takeDestructionEvents()), (std::set<std::uintptr_t>{2})) << "by age";
  EXPECT_EQ(s.particleCount(), 0u);
}

TEST(DestructionEvents, TheOrderDoesNotDependOnTheThreadCount) {
  std::vector<std::vector<std::uintptr_t>> orders;
  for (const int threads : {1, 3}) {
    ParticleSystemDef def;
    def.radius = 0.05f;
    def.threadCount = threads;
    ParticleSystem s(def);
    std::vector<Vec2> positions;
    for (int k = 0; k < 2000; ++k) positions.push_back({0.075f * static_cast<float>(k % 50), 0.075f * static_cast<float>(k / 50)});
    ParticleBatchDef batch;
    batch.positions = positions, batch.flags = kDestructionListenerParticle, batch.lifetime = 0.5f;
    s.createParticles(batch);
    std::vector<std::uintptr_t> order;
    for (int step = 0; step < 40; ++step) {
      s.step(1.0f / 60.0f, 3);
      for (const auto& e : s.takeDestructionEvents()) order.push_back((std::uintptr_t{e.particle.slot} << 32) | e.particle.generation);
    }
    EXPECT_EQ(order.size(), 2000u);
    orders.push_back(order);
  }
  EXPECT_EQ(orders[0], orders[1]);
}

}  // namespace
}  // namespace surge
