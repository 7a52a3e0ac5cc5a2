// Particles piled on one spot: the contact search's bounds (contacts.h) keep memory and
// time linear in the pile's size, the profile reports them, and the pile spreads out
// without NaN, no faster than the speed limit. Ordinary scenes never reach the bounds.

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <vector>

#include "contacts.h"
#include "surge/particle_system.h"
#include "system_state.h"
#include "test_access.h"
#include "water_box.h"

namespace surge {
namespace {

// Bytes held by the contact buffers and the search scratch.
std::size_t contactBytes(const ParticleSystem& system) {
  const detail::SystemState& s = detail::TestAccess::state(system);
  std::size_t bytes = 0;
  for (const detail::ContactBuffer& c : s.tileContacts) {
    bytes += 4 * (c.a.capacity() + c.b.capacity() + c.weight.capacity() + c.normalX.capacity() +
                  c.normalY.capacity() + c.wallBits.capacity());
  }
  for (const detail::SearchHits& h : s.workers.search)
    bytes += 4 * (h.a.capacity() + h.b.capacity() + h.dx.capacity() + h.dy.capacity());
  return bytes;
}

TEST(PileUp, ThousandsOfParticlesOnOnePointCostLinearMemoryAndSpreadWithoutNaN) {
  constexpr std::uint32_t kCount = 6000;
  ParticleSystemDef def;
  def.radius = 0.05f;
  def.gravity = {0.0f, 0.0f};
  def.threadCount = 2;
  ParticleSystem system(def);
  const std::vector<Vec2> positions(kCount, Vec2{1.0f, 2.0f});
  ParticleBatchDef batch;
  batch.positions = positions;
  system.createParticles(batch);
  system.step(1.0f / 60.0f, 3);
  // Every pair is closer than a diameter: without the bounds, N^2 / 2 contacts.
  const StepProfile& first = system.profile();
  // All but the last ~64 of the pile in search order, which have fewer partners after them.
  EXPECT_GT(first.cappedContactParticles, kCount * 9 / 10);
  EXPECT_LE(first.contactCount, std::uint64_t{kCount} * detail::kMaxContactsPerParticle);
  EXPECT_GT(first.contactCount, std::uint64_t{kCount} * detail::kMaxContactsPerParticle / 2);
  // Room for what a substep may hold, with headroom: about 40 bytes per contact.
  const std::size_t bound = std::size_t{kCount} * detail::kMaxContactsPerParticle * 40 * 3;
  EXPECT_LT(contactBytes(system), bound);

  double spread = 0.0, fastest = 0.0;
  for (int step = 0; step < 240; ++step) {
    system.step(1.0f / 60.0f, 3);
    ASSERT_LT(contactBytes(system), bound) << "step " << step;
  }
  const auto x = system.positionX(), y = system.positionY();
  const auto vx = system.velocityX(), vy = system.velocityY();
  for (std::size_t i = 0; i < x.size(); ++i) {
    ASSERT_TRUE(std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(vx[i]) && std::isfinite(vy[i])) << i;
    spread = std::max(spread, std::hypot(double{x[i]} - 1.0, double{y[i]} - 2.0));
    fastest = std::max(fastest, std::hypot(double{vx[i]}, double{vy[i]}));
  }
  // The pile's pressure throws it apart (nothing slows it in empty space) at no more than
  // the step's speed limit, a diameter per substep (0.1 m per 1/180 s), and it is no longer
  // piled: the bounds are not reached any more.
  EXPECT_GT(spread, 3.9);  // Past the radius of its particles packed in a disc.
  EXPECT_LE(fastest, 0.1 * 180.0 * 1.0001);
  EXPECT_LE(spread, 0.1 * 180.0 * 241.0 / 60.0);
  EXPECT_EQ(system.profile().cappedContactParticles, 0u);
}

TEST(PileUp, OrdinaryWaterNeverReachesTheBounds) {
  ParticleSystem system = scenes::makeWaterBox(scenes::damBreakForCount(20000));
  for (int step = 0; step < 60; ++step) {
    system.step(1.0f / 60.0f, 3);
    ASSERT_EQ(system.profile().cappedContactParticles, 0u) << "step " << step;
  }
}

}  // namespace
}  // namespace surge
