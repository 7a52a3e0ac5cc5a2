#include "capi_world.h"

namespace surge::capi_test {

TestWorld::TestWorld() {
  surge_world_def def = surge_default_world_def();
  def.particle_system.radius = 0.05f;
  def.particle_system.max_count = 400;
  def.particle_iterations = 2;
  EXPECT_EQ(surge_world_create(&def, &world), SURGE_OK) << surge_last_error();

  const surge_body_def floorDef = surge_default_body_def();
  EXPECT_EQ(surge_body_create(world, &floorDef, &floor), SURGE_OK) << surge_last_error();
  const surge_fixture_def fixtureDef = surge_default_fixture_def();
  surge_shape slab{};
  slab.type = SURGE_SHAPE_BOX;
  slab.half_width = 2.0f;
  slab.half_height = 0.1f;
  slab.center = {0.0f, -0.1f};
  EXPECT_EQ(surge_fixture_create(world, floor, &fixtureDef, &slab, &floorFixture), SURGE_OK) << surge_last_error();

  surge_body_def boxDef = surge_default_body_def();
  boxDef.type = SURGE_BODY_DYNAMIC;
  boxDef.position = {1.0f, 1.0f};
  EXPECT_EQ(surge_body_create(world, &boxDef, &box), SURGE_OK) << surge_last_error();
  surge_fixture_def dense = fixtureDef;
  dense.density = 1.0f;
  surge_shape square{};
  square.type = SURGE_SHAPE_BOX;
  square.half_width = 0.2f;
  square.half_height = 0.2f;
  EXPECT_EQ(surge_fixture_create(world, box, &dense, &square, &boxFixture), SURGE_OK) << surge_last_error();

  surge_group_def waterDef = surge_default_group_def();
  surge_shape block{};
  block.type = SURGE_SHAPE_BOX;
  block.half_width = 0.3f;
  block.half_height = 0.3f;
  waterDef.shape = &block;
  waterDef.position = {-0.5f, 0.4f};
  EXPECT_EQ(surge_group_create(world, &waterDef, &water), SURGE_OK) << surge_last_error();

  surge_particle_def one = surge_default_particle_def();
  one.position = {0.5f, 0.5f};
  EXPECT_EQ(surge_particle_create(world, &one, &particle), SURGE_OK) << surge_last_error();
}

TestWorld::~TestWorld() { surge_world_destroy(world); }

Snapshot TestWorld::snapshot() const {
  Snapshot s;
  EXPECT_EQ(surge_world_get_state_hash(world, &s.hash), SURGE_OK);
  EXPECT_EQ(surge_world_get_particle_count(world, &s.particles), SURGE_OK);
  EXPECT_EQ(surge_world_get_group_count(world, &s.groups), SURGE_OK);
  EXPECT_EQ(surge_world_get_body_count(world, &s.bodies), SURGE_OK);
  std::uint32_t boxFixtures = 0, floorFixtures = 0;
  if (surge_body_is_valid(world, box)) {
    EXPECT_EQ(surge_body_get_fixtures(world, box, nullptr, 0, &boxFixtures), SURGE_OK);
  }
  if (surge_body_is_valid(world, floor)) {
    EXPECT_EQ(surge_body_get_fixtures(world, floor, nullptr, 0, &floorFixtures), SURGE_OK);
  }
  s.fixtures = boxFixtures + floorFixtures;
  EXPECT_EQ(surge_world_get_gravity(world, &s.gravity), SURGE_OK);
  EXPECT_EQ(surge_world_get_iterations(world, &s.velocityIterations, &s.positionIterations, &s.particleIterations),
            SURGE_OK);
  EXPECT_EQ(surge_world_get_thread_count(world, &s.threads), SURGE_OK);
  surge_particle_system_def def;
  EXPECT_EQ(surge_world_get_particle_system_def(world, &def), SURGE_OK);
  s.radius = def.radius;
  s.damping = def.damping_strength;
  s.gravityScale = def.gravity_scale;
  surge_uint32_array flags;
  EXPECT_EQ(surge_particles_get_flags(world, &flags), SURGE_OK);
  s.flags.assign(flags.data, flags.data + flags.count);
  return s;
}

}  // namespace surge::capi_test
