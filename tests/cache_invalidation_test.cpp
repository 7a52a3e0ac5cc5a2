// What makes the kept caches stale (core/src/system_state.cpp, invalidateCaches): a call
// that is refused, or that changes nothing, leaves them, so the next steps are the same
// bits as a twin's that never made the call.

#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "state_compare.h"
#include "surge/error.h"
#include "surge/particle_system.h"
#include "water_box.h"

namespace surge {
namespace {

constexpr float kTimeStep = 1.0f / 60.0f;

ParticleSystem wallScene() {
  ParticleSystem system = scenes::makeWaterBox(scenes::WaterBoxOptions{});
  for (int k = 0; k < 5; ++k) system.step(kTimeStep, 3);  // Wall-pair weights are stored by now.
  return system;
}

TEST(CacheInvalidation, RefusedOrEmptyCallsLeaveTheNextStepsAlone) {
  ParticleSystem twin = wallScene();
  ParticleSystem system = wallScene();
  ASSERT_EQ(testing::firstStateDifference(system, twin), "");

  ParticleDef bad;
  bad.position = {std::numeric_limits<float>::quiet_NaN(), 0.0f};
  EXPECT_THROW(system.createParticle(bad), Error);
  ParticleDef unknownFlags;
  unknownFlags.flags = 1u << 30;
  EXPECT_THROW(system.createParticle(unknownFlags), Error);
  system.createParticles(ParticleBatchDef{});  // No particle.
  const Shape farAway = Shape::circle({100.0f, 100.0f}, 0.1f);
  EXPECT_EQ(system.destroyParticlesInShape(farAway, Transform{}), 0u);

  for (int k = 0; k < 5; ++k) {
    system.step(kTimeStep, 3);
    twin.step(kTimeStep, 3);
    ASSERT_EQ(testing::firstStateDifference(system, twin), "") << "step " << k;
  }
}

// The control: a call that may change walls (a wall particle set where it was) makes the
// weights be found again, which the twin without the call does not do.
TEST(CacheInvalidation, SettingAWallParticleFindsTheWallWeightsAgain) {
  ParticleSystem twin = wallScene();
  ParticleSystem system = wallScene();
  std::uint32_t wall = 0;
  while (!(system.flags()[wall] & kWallParticle)) ++wall;
  const ParticleHandle handle = system.handleAt(wall);
  system.setPosition(handle, system.position(handle));
  system.step(kTimeStep, 1);
  twin.step(kTimeStep, 1);
  // The one substep searched the wall-wall pairs again; the twin's skipped them.
  EXPECT_NE(system.profile().contactCount, twin.profile().contactCount);
}

}  // namespace
}  // namespace surge
