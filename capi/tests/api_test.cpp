// What the C API does when used right: defaults, round trips, zero-copy arrays, groups,
// bodies, events, queries and the profile, checked against the C++ API where it has the
// same call.
#include <box2d/b2_body.h>
#include <box2d/b2_fixture.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "capi_world.h"
#include "surge/particle_system.h"
#include "surge/step_profile.h"
#include "surge/surge.h"

namespace surge::capi_test {
namespace {

TEST(CApi, VersionComesFromTheProject) {
  const surge_version v = surge_get_version();
  EXPECT_EQ(v.major, SURGE_VERSION_MAJOR);
  EXPECT_EQ(v.minor, SURGE_VERSION_MINOR);
  EXPECT_EQ(v.patch, SURGE_VERSION_PATCH);
  EXPECT_EQ(SURGE_VERSION, v.major * 1000000 + v.minor * 1000 + v.patch);
  EXPECT_EQ(std::string(SURGE_VERSION_STRING),
            std::to_string(v.major) + "." + std::to_string(v.minor) + "." + std::to_string(v.patch));
}

TEST(CApi, DefaultDefsAreTheCppDefaults) {
  const surge_world_def w = surge_default_world_def();
  const ParticleSystemDef p;
  EXPECT_EQ(w.gravity.x, p.gravity.x);
  EXPECT_EQ(w.gravity.y, p.gravity.y);
  EXPECT_EQ(w.thread_count, p.threadCount);
  EXPECT_EQ(w.particle_system.radius, p.radius);
  EXPECT_EQ(w.particle_system.pressure_strength, p.pressureStrength);
  EXPECT_EQ(w.particle_system.color_mixing_strength, p.colorMixingStrength);
  EXPECT_EQ(w.particle_system.static_pressure_iterations, p.staticPressureIterations);
  EXPECT_EQ(w.particle_system.lifetime_granularity, p.lifetimeGranularity);
  EXPECT_EQ(w.particle_system.enable_sleep, p.enableSleep);
  EXPECT_EQ(w.particle_system.linear_sleep_tolerance, p.linearSleepTolerance);
  EXPECT_EQ(w.particle_system.max_sleep_speed, p.maxSleepSpeed);
  EXPECT_EQ(w.particle_system.angular_sleep_tolerance, p.angularSleepTolerance);
  EXPECT_EQ(w.particle_system.time_to_sleep, p.timeToSleep);
  EXPECT_EQ(w.particle_filter.category_bits, 1);
  EXPECT_EQ(w.particle_filter.mask_bits, 0xFFFF);
  const surge_body_def b = surge_default_body_def();
  const b2BodyDef bd;
  EXPECT_EQ(static_cast<int>(b.type), static_cast<int>(bd.type));
  EXPECT_EQ(b.gravity_scale, bd.gravityScale);
  EXPECT_EQ(b.allow_sleep, bd.allowSleep);
  const surge_fixture_def f = surge_default_fixture_def();
  const b2FixtureDef fd;
  EXPECT_EQ(f.friction, fd.friction);
  EXPECT_EQ(f.restitution_threshold, fd.restitutionThreshold);
  EXPECT_EQ(surge_default_group_def().strength, ParticleGroupDef{}.strength);
}

TEST(CApi, PresetWritesTheCppPresetsValues) {
  surge_world_def w = surge_default_world_def();
  EXPECT_EQ(w.particle_system.body_contact_offset, ParticleSystemDef{}.bodyContactOffset);
  w.particle_system.radius = 0.02f;
  ASSERT_EQ(surge_apply_preset(&w.particle_system, SURGE_PRESET_ACCURATE_WATER), SURGE_OK);
  EXPECT_EQ(w.particle_system.pressure_strength, kAccurateWaterPressureStrength);
  EXPECT_EQ(w.particle_system.body_contact_offset, kAccurateWaterBodyContactOffset);
  EXPECT_EQ(w.particle_system.radius, 0.02f);
  ASSERT_EQ(surge_apply_preset(&w.particle_system, SURGE_PRESET_LIQUIDFUN), SURGE_OK);
  EXPECT_EQ(w.particle_system.pressure_strength, ParticleSystemDef{}.pressureStrength);
  EXPECT_EQ(w.particle_system.body_contact_offset, 0.0f);
  EXPECT_EQ(surge_apply_preset(&w.particle_system, 2), SURGE_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(surge_last_error()).find("preset"), std::string::npos) << surge_last_error();
  EXPECT_EQ(surge_apply_preset(nullptr, SURGE_PRESET_LIQUIDFUN), SURGE_ERROR_INVALID_ARGUMENT);
  w.particle_system.body_contact_offset = 1.0f;
  surge_world_id world{};
  EXPECT_EQ(surge_world_create(&w, &world), SURGE_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(surge_last_error()).find("def.particle_system.body_contact_offset"), std::string::npos)
      << surge_last_error();
}

TEST(CApi, SleepFallsAsleepReportsAndWakes) {
  surge_world_def w = surge_default_world_def();
  w.particle_system.radius = 0.05f;
  w.particle_system.enable_sleep = true;
  w.particle_system.linear_sleep_tolerance = 1e3f;  // Anything counts as still ...
  w.particle_system.max_sleep_speed = 1e3f;
  w.particle_system.time_to_sleep = 0.0f;  // ... at once.
  surge_world_id world{};
  SURGE_OK_OR_FAIL(surge_world_create(&w, &world));
  surge_particle_def p = surge_default_particle_def();
  for (int k = 0; k < 3; ++k) {
    p.position = {0.08f * k, 1.0f};
    SURGE_OK_OR_FAIL(surge_particle_create(world, &p, nullptr));
  }
  bool asleep = true;
  SURGE_OK_OR_FAIL(surge_world_get_particles_asleep(world, &asleep));
  EXPECT_FALSE(asleep);
  SURGE_OK_OR_FAIL(surge_world_step(world, 1.0f / 60.0f));
  SURGE_OK_OR_FAIL(surge_world_get_particles_asleep(world, &asleep));
  EXPECT_TRUE(asleep);
  surge_step_profile profile{};
  SURGE_OK_OR_FAIL(surge_world_step(world, 1.0f / 60.0f));
  SURGE_OK_OR_FAIL(surge_world_get_profile(world, &profile));
  EXPECT_EQ(profile.sleeping_particles, 3u);
  EXPECT_EQ(profile.awake_particles, 0u);
  SURGE_OK_OR_FAIL(surge_world_wake_particles(world));
  SURGE_OK_OR_FAIL(surge_world_get_particles_asleep(world, &asleep));
  EXPECT_FALSE(asleep);
  EXPECT_EQ(surge_world_get_particles_asleep(world, nullptr), SURGE_ERROR_INVALID_ARGUMENT);
  w.particle_system.time_to_sleep = -1.0f;
  surge_world_id refused{};
  EXPECT_EQ(surge_world_create(&w, &refused), SURGE_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(surge_last_error()).find("def.particle_system.time_to_sleep"), std::string::npos)
      << surge_last_error();
  SURGE_OK_OR_FAIL(surge_world_destroy(world));
}

TEST(CApi, ParticleRoundTripsAndZeroCopyArrays) {
  TestWorld tw;
  surge_particle_def def = surge_default_particle_def();
  def.flags = SURGE_PARTICLE_VISCOUS;
  def.position = {0.25f, 1.5f};
  def.velocity = {1.0f, -2.0f};
  def.color = {1, 2, 3, 4};
  def.user_data = 77;
  def.lifetime = 3.0f;
  def.group = tw.water;
  surge_particle_id p{};
  SURGE_OK_OR_FAIL(surge_particle_create(tw.world, &def, &p));
  EXPECT_TRUE(surge_particle_is_valid(tw.world, p));
  surge_vec2 v;
  SURGE_OK_OR_FAIL(surge_particle_get_position(tw.world, p, &v));
  EXPECT_TRUE(v == def.position);
  SURGE_OK_OR_FAIL(surge_particle_get_velocity(tw.world, p, &v));
  EXPECT_TRUE(v == def.velocity);
  uint32_t flags = 0;
  SURGE_OK_OR_FAIL(surge_particle_get_flags(tw.world, p, &flags));
  EXPECT_EQ(flags, SURGE_PARTICLE_VISCOUS);
  surge_color color;
  SURGE_OK_OR_FAIL(surge_particle_get_color(tw.world, p, &color));
  EXPECT_EQ(color.r + 10 * color.g + 100 * color.b + 1000 * color.a, 4321);
  uintptr_t user = 0;
  SURGE_OK_OR_FAIL(surge_particle_get_user_data(tw.world, p, &user));
  EXPECT_EQ(user, 77u);
  float lifetime = 0;
  SURGE_OK_OR_FAIL(surge_particle_get_lifetime(tw.world, p, &lifetime));
  EXPECT_NEAR(lifetime, 3.0f, 1.0f / 60.0f);

  SURGE_OK_OR_FAIL(surge_particle_set_position(tw.world, p, {0.5f, 2.0f}));
  SURGE_OK_OR_FAIL(surge_particle_set_velocity(tw.world, p, {0.0f, 0.0f}));
  SURGE_OK_OR_FAIL(surge_particle_set_flags(tw.world, p, SURGE_PARTICLE_POWDER));
  SURGE_OK_OR_FAIL(surge_world_step(tw.world, 1.0f / 60.0f));  // Reorders the arrays.

  // Index <-> handle, and every array at that index agrees with the per-particle getters.
  uint32_t index = 0;
  SURGE_OK_OR_FAIL(surge_particle_get_index(tw.world, p, &index));
  surge_particle_id back{};
  SURGE_OK_OR_FAIL(surge_particle_at_index(tw.world, index, &back));
  EXPECT_EQ(back.slot, p.slot);
  EXPECT_EQ(back.generation, p.generation);
  surge_float_array x, y, vx, vy, weights;
  surge_uint32_array flagArray;
  surge_color_array colors;
  surge_uintptr_array users;
  surge_int32_array groups;
  SURGE_OK_OR_FAIL(surge_particles_get_positions(tw.world, &x, &y));
  SURGE_OK_OR_FAIL(surge_particles_get_velocities(tw.world, &vx, &vy));
  SURGE_OK_OR_FAIL(surge_particles_get_flags(tw.world, &flagArray));
  SURGE_OK_OR_FAIL(surge_particles_get_colors(tw.world, &colors));
  SURGE_OK_OR_FAIL(surge_particles_get_weights(tw.world, &weights));
  SURGE_OK_OR_FAIL(surge_particles_get_user_data(tw.world, &users));
  SURGE_OK_OR_FAIL(surge_particles_get_group_slots(tw.world, &groups));
  uint32_t count = 0;
  SURGE_OK_OR_FAIL(surge_world_get_particle_count(tw.world, &count));
  for (const uint32_t n :
       {x.count, y.count, vx.count, vy.count, weights.count, flagArray.count, colors.count, users.count, groups.count})
    EXPECT_EQ(n, count);
  SURGE_OK_OR_FAIL(surge_particle_get_position(tw.world, p, &v));
  EXPECT_EQ(x.data[index], v.x);
  EXPECT_EQ(y.data[index], v.y);
  SURGE_OK_OR_FAIL(surge_particle_get_velocity(tw.world, p, &v));
  EXPECT_EQ(vx.data[index], v.x);
  EXPECT_EQ(vy.data[index], v.y);
  EXPECT_EQ(flagArray.data[index], SURGE_PARTICLE_POWDER);
  EXPECT_EQ(colors.data[index].b, 3);
  EXPECT_EQ(users.data[index], 77u);
  EXPECT_EQ(groups.data[index], static_cast<int32_t>(tw.water.slot));
  EXPECT_GT(*std::max_element(weights.data, weights.data + weights.count), 0.0f);  // The water touches itself.

  // A batch, with velocities and handles out.
  const std::vector<surge_vec2> positions = {{3, 3}, {3.2f, 3}, {3.4f, 3}};
  const std::vector<surge_vec2> velocities = {{1, 0}, {2, 0}, {3, 0}};
  surge_particle_batch_def batch = surge_default_particle_batch_def();
  batch.positions = positions.data();
  batch.velocities = velocities.data();
  batch.count = 3;
  batch.user_data = 5;
  surge_particle_id ids[3];
  SURGE_OK_OR_FAIL(surge_particles_create(tw.world, &batch, ids));
  for (int k = 0; k < 3; ++k) {
    SURGE_OK_OR_FAIL(surge_particle_get_velocity(tw.world, ids[k], &v));
    EXPECT_TRUE(v == velocities[k]);
  }
  SURGE_OK_OR_FAIL(surge_particle_destroy(tw.world, ids[1]));
  EXPECT_TRUE(surge_particle_is_valid(tw.world, ids[1]));  // A zombie until the next step.
  SURGE_OK_OR_FAIL(surge_world_step(tw.world, 1.0f / 60.0f));
  EXPECT_FALSE(surge_particle_is_valid(tw.world, ids[1]));
  EXPECT_TRUE(surge_particle_is_valid(tw.world, ids[0]));
}

// The group API against the C++ API on the same group.
TEST(CApi, GroupsMatchTheCppApi) {
  TestWorld tw;
  const std::vector<surge_vec2> hexagon = {{0.3f, 0},  {0.15f, 0.26f},   {-0.15f, 0.26f},
                                           {-0.3f, 0}, {-0.15f, -0.26f}, {0.15f, -0.26f}};
  surge_shape shape{};
  shape.type = SURGE_SHAPE_POLYGON;
  shape.vertices = hexagon.data();
  shape.vertex_count = 6;
  surge_group_def def = surge_default_group_def();
  def.shape = &shape;
  def.position = {0.0f, 2.0f};
  def.angle = 0.3f;
  def.linear_velocity = {1.0f, 0.0f};
  def.angular_velocity = 2.0f;
  def.flags = SURGE_PARTICLE_SPRING | SURGE_PARTICLE_ELASTIC;
  def.group_flags = SURGE_GROUP_SOLID;
  def.strength = 0.5f;
  def.user_data = 9;
  surge_group_id group{};
  SURGE_OK_OR_FAIL(surge_group_create(tw.world, &def, &group));

  ParticleSystemDef cppDef;
  cppDef.radius = 0.05f;
  ParticleSystem cpp(cppDef);
  std::vector<Vec2> vertices;
  for (surge_vec2 v : hexagon) vertices.push_back({v.x, v.y});
  const Shape cppShape = Shape::polygon(vertices);
  ParticleGroupDef g;
  g.shape = &cppShape;
  g.position = {0.0f, 2.0f};
  g.angle = 0.3f;
  g.linearVelocity = {1.0f, 0.0f};
  g.angularVelocity = 2.0f;
  g.flags = kSpringParticle | kElasticParticle;
  g.groupFlags = kSolidParticleGroup;
  g.strength = 0.5f;
  g.userData = 9;
  const ParticleGroupInfo expected = cpp.groupInfo(cpp.createGroup(g));

  surge_group_info info;
  SURGE_OK_OR_FAIL(surge_group_get_info(tw.world, group, &info));
  EXPECT_EQ(info.count, expected.count);
  EXPECT_EQ(info.flags, expected.flags);
  EXPECT_EQ(info.group_flags, expected.groupFlags);
  EXPECT_EQ(info.strength, expected.strength);
  EXPECT_EQ(info.user_data, expected.userData);
  EXPECT_EQ(info.mass, expected.mass);
  EXPECT_EQ(info.inertia, expected.inertia);
  EXPECT_EQ(info.center.x, expected.center.x);
  EXPECT_EQ(info.center.y, expected.center.y);
  EXPECT_EQ(info.linear_velocity.x, expected.linearVelocity.x);
  EXPECT_EQ(info.angular_velocity, expected.angularVelocity);
  EXPECT_GT(info.count, 10u);

  uint32_t count = 0;
  SURGE_OK_OR_FAIL(surge_group_get_particles(tw.world, group, nullptr, 0, &count));
  EXPECT_EQ(count, info.count);
  std::vector<surge_particle_id> members(count);
  SURGE_OK_OR_FAIL(surge_group_get_particles(tw.world, group, members.data(), count, &count));
  for (const surge_particle_id m : members) EXPECT_TRUE(surge_particle_is_valid(tw.world, m));

  // Springs and triads, zero copy, as the C++ API has them.
  surge_particle_pairs pairs;
  surge_particle_triads triads;
  SURGE_OK_OR_FAIL(surge_world_get_particle_pairs(tw.world, &pairs));
  SURGE_OK_OR_FAIL(surge_world_get_particle_triads(tw.world, &triads));
  EXPECT_EQ(pairs.count, cpp.pairs().a.size());
  EXPECT_EQ(triads.count, cpp.triads().a.size());
  EXPECT_GT(pairs.count, 0u);
  EXPECT_GT(triads.count, 0u);

  uint32_t groups = 0;
  SURGE_OK_OR_FAIL(surge_world_get_group_count(tw.world, &groups));
  EXPECT_EQ(groups, 2u);
  SURGE_OK_OR_FAIL(surge_group_destroy(tw.world, group));
  SURGE_OK_OR_FAIL(surge_world_get_group_count(tw.world, &groups));
  EXPECT_EQ(groups, 1u);
  EXPECT_FALSE(surge_particle_is_valid(tw.world, members[0]));
}

TEST(CApi, BodiesAndFixtures) {
  TestWorld tw;
  surge_body_type type;
  SURGE_OK_OR_FAIL(surge_body_get_type(tw.world, tw.box, &type));
  EXPECT_EQ(type, SURGE_BODY_DYNAMIC);
  float mass = 0, inertia = 0;
  SURGE_OK_OR_FAIL(surge_body_get_mass(tw.world, tw.box, &mass));
  SURGE_OK_OR_FAIL(surge_body_get_inertia(tw.world, tw.box, &inertia));
  EXPECT_FLOAT_EQ(mass, 0.16f);                        // 0.4 m x 0.4 m at 1 kg/m^2.
  EXPECT_NEAR(inertia, 0.16f * 0.32f / 12.0f, 1e-4f);  // m (w^2 + h^2) / 12, Box2D's rounded corners aside.

  SURGE_OK_OR_FAIL(surge_body_set_transform(tw.world, tw.box, {{1.5f, 2.0f}, 0.5f}));
  surge_transform xf;
  SURGE_OK_OR_FAIL(surge_body_get_transform(tw.world, tw.box, &xf));
  EXPECT_TRUE((xf.position == surge_vec2{1.5f, 2.0f}));
  EXPECT_EQ(xf.angle, 0.5f);
  SURGE_OK_OR_FAIL(surge_body_set_linear_velocity(tw.world, tw.box, {0.5f, 0.0f}));
  SURGE_OK_OR_FAIL(surge_body_set_angular_velocity(tw.world, tw.box, 1.0f));
  surge_vec2 v;
  float w = 0;
  SURGE_OK_OR_FAIL(surge_body_get_linear_velocity(tw.world, tw.box, &v));
  SURGE_OK_OR_FAIL(surge_body_get_angular_velocity(tw.world, tw.box, &w));
  EXPECT_TRUE((v == surge_vec2{0.5f, 0.0f}));
  EXPECT_EQ(w, 1.0f);

  // A force of m g upward cancels gravity for a step; an impulse changes velocity by J / m.
  SURGE_OK_OR_FAIL(surge_world_set_gravity(tw.world, {0.0f, -10.0f}));
  SURGE_OK_OR_FAIL(surge_body_apply_force_to_center(tw.world, tw.box, {0.0f, 10.0f * mass}, true));
  SURGE_OK_OR_FAIL(surge_world_step(tw.world, 1.0f / 60.0f));
  SURGE_OK_OR_FAIL(surge_body_get_linear_velocity(tw.world, tw.box, &v));
  EXPECT_NEAR(v.y, 0.0f, 1e-5f);
  SURGE_OK_OR_FAIL(surge_body_apply_linear_impulse_to_center(tw.world, tw.box, {0.0f, mass}, true));
  surge_vec2 after;
  SURGE_OK_OR_FAIL(surge_body_get_linear_velocity(tw.world, tw.box, &after));
  EXPECT_NEAR(after.y - v.y, 1.0f, 1e-5f);
  bool awake = false;
  SURGE_OK_OR_FAIL(surge_body_is_awake(tw.world, tw.box, &awake));
  EXPECT_TRUE(awake);

  // Every fixture shape; user data, filters and the fixture lists.
  surge_body_def kinematic = surge_default_body_def();
  kinematic.type = SURGE_BODY_KINEMATIC;
  kinematic.user_data = 1234;
  surge_body_id body{};
  SURGE_OK_OR_FAIL(surge_body_create(tw.world, &kinematic, &body));
  uintptr_t user = 0;
  SURGE_OK_OR_FAIL(surge_body_get_user_data(tw.world, body, &user));
  EXPECT_EQ(user, 1234u);
  const std::vector<surge_vec2> points = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  std::vector<surge_shape> shapes(5);
  shapes[0].type = SURGE_SHAPE_CIRCLE, shapes[0].radius = 0.2f;
  shapes[1].type = SURGE_SHAPE_BOX, shapes[1].half_width = 0.1f, shapes[1].half_height = 0.2f, shapes[1].angle = 1.0f;
  shapes[2].type = SURGE_SHAPE_POLYGON, shapes[2].vertices = points.data(), shapes[2].vertex_count = 4;
  shapes[3].type = SURGE_SHAPE_EDGE, shapes[3].vertices = points.data(), shapes[3].vertex_count = 2;
  shapes[4].type = SURGE_SHAPE_CHAIN, shapes[4].vertices = points.data(), shapes[4].vertex_count = 4;
  shapes[4].loop = true;
  surge_fixture_def fd = surge_default_fixture_def();
  std::vector<surge_fixture_id> made;
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    fd.user_data = 100 + k;
    surge_fixture_id f{};
    SURGE_OK_OR_FAIL(surge_fixture_create(tw.world, body, &fd, &shapes[k], &f));
    made.push_back(f);
    surge_shape_type t;
    SURGE_OK_OR_FAIL(surge_fixture_get_shape_type(tw.world, f, &t));
    EXPECT_EQ(t, shapes[k].type == SURGE_SHAPE_BOX ? SURGE_SHAPE_POLYGON : shapes[k].type);
    SURGE_OK_OR_FAIL(surge_fixture_get_user_data(tw.world, f, &user));
    EXPECT_EQ(user, 100 + k);
    surge_body_id owner{};
    SURGE_OK_OR_FAIL(surge_fixture_get_body(tw.world, f, &owner));
    EXPECT_EQ(owner.slot, body.slot);
  }
  uint32_t count = 0;
  std::vector<surge_fixture_id> listed(8);
  SURGE_OK_OR_FAIL(surge_body_get_fixtures(tw.world, body, listed.data(), 8, &count));
  ASSERT_EQ(count, 5u);
  EXPECT_EQ(listed[0].slot, made.back().slot);  // Newest first.
  const surge_filter filter = {2, 0xFFFD, -3};
  SURGE_OK_OR_FAIL(surge_fixture_set_filter(tw.world, made[0], filter));
  surge_filter read{};
  SURGE_OK_OR_FAIL(surge_fixture_get_filter(tw.world, made[0], &read));
  EXPECT_EQ(read.category_bits, 2);
  EXPECT_EQ(read.mask_bits, 0xFFFD);
  EXPECT_EQ(read.group_index, -3);
  SURGE_OK_OR_FAIL(surge_fixture_destroy(tw.world, made[2]));
  SURGE_OK_OR_FAIL(surge_body_get_fixtures(tw.world, body, nullptr, 0, &count));
  EXPECT_EQ(count, 4u);

  std::vector<surge_body_id> bodies(2);
  SURGE_OK_OR_FAIL(surge_world_get_bodies(tw.world, bodies.data(), 2, &count));
  EXPECT_EQ(count, 3u);
  EXPECT_EQ(bodies[0].slot, tw.floor.slot);  // Creation order; the first `capacity` of them.
  EXPECT_EQ(bodies[1].slot, tw.box.slot);
}

TEST(CApi, ContactEventsNameTheParticleBodyAndFixture) {
  TestWorld tw;
  surge_particle_def def = surge_default_particle_def();
  def.flags = SURGE_PARTICLE_FIXTURE_CONTACT_LISTENER;
  def.position = {1.5f, 0.3f};
  surge_particle_id drop{};
  SURGE_OK_OR_FAIL(surge_particle_create(tw.world, &def, &drop));
  std::vector<surge_contact_event> begins;
  for (int step = 0; step < 60 && begins.empty(); ++step) {
    SURGE_OK_OR_FAIL(surge_world_step(tw.world, 1.0f / 60.0f));
    surge_contact_events events;
    SURGE_OK_OR_FAIL(surge_world_get_contact_events(tw.world, &events));
    begins.assign(events.begin_events, events.begin_events + events.begin_count);
  }
  ASSERT_EQ(begins.size(), 1u);
  EXPECT_EQ(begins[0].particle.slot, drop.slot);
  EXPECT_EQ(begins[0].particle.generation, drop.generation);
  EXPECT_EQ(begins[0].body.slot, tw.floor.slot);
  EXPECT_EQ(begins[0].fixture.slot, tw.floorFixture.slot);
  EXPECT_EQ(begins[0].child_index, 0);
  // Moved away, it ends the contact.
  SURGE_OK_OR_FAIL(surge_particle_set_position(tw.world, drop, {1.5f, 3.0f}));
  SURGE_OK_OR_FAIL(surge_world_step(tw.world, 1.0f / 60.0f));
  surge_contact_events events;
  SURGE_OK_OR_FAIL(surge_world_get_contact_events(tw.world, &events));
  ASSERT_EQ(events.end_count, 1u);
  EXPECT_EQ(events.end_events[0].fixture.slot, tw.floorFixture.slot);
  EXPECT_EQ(events.begin_count, 0u);
}

TEST(CApi, Queries) {
  TestWorld tw;
  SURGE_OK_OR_FAIL(surge_world_step(tw.world, 1.0f / 60.0f));
  const surge_aabb box = {{-0.6f, 0.2f}, {-0.3f, 0.6f}};
  uint32_t found = 0;
  auto count = [](void* context, surge_particle_id, uint32_t) {
    ++*static_cast<uint32_t*>(context);
    return true;
  };
  SURGE_OK_OR_FAIL(surge_world_query_particles(tw.world, box, count, &found));
  surge_float_array x, y;
  SURGE_OK_OR_FAIL(surge_particles_get_positions(tw.world, &x, &y));
  uint32_t inside = 0;
  for (uint32_t i = 0; i < x.count; ++i)
    inside +=
        x.data[i] >= box.lower.x && x.data[i] <= box.upper.x && y.data[i] >= box.lower.y && y.data[i] <= box.upper.y;
  EXPECT_EQ(found, inside);
  EXPECT_GT(found, 0u);

  std::vector<surge_fixture_id> fixtures;
  auto collect = [](void* context, surge_fixture_id f) {
    static_cast<std::vector<surge_fixture_id>*>(context)->push_back(f);
    return true;
  };
  SURGE_OK_OR_FAIL(surge_world_query_fixtures(tw.world, {{0.9f, 0.9f}, {1.1f, 1.1f}}, collect, &fixtures));
  ASSERT_EQ(fixtures.size(), 1u);
  EXPECT_EQ(fixtures[0].slot, tw.boxFixture.slot);

  // Straight down onto the floor's top (y = 0) from y = 1, away from the box.
  struct Hit {
    surge_fixture_id fixture{};
    float fraction = -1;
    surge_vec2 normal{};
  } hit;
  auto closest = [](void* context, surge_fixture_id f, surge_vec2, surge_vec2 normal, float fraction) {
    auto& h = *static_cast<Hit*>(context);
    h = {f, fraction, normal};
    return fraction;
  };
  SURGE_OK_OR_FAIL(surge_world_ray_cast(tw.world, {-1.5f, 1.0f}, {-1.5f, -1.0f}, closest, &hit));
  EXPECT_EQ(hit.fixture.slot, tw.floorFixture.slot);
  EXPECT_NEAR(hit.fraction, 0.5f, 0.01f);  // Box2D polygons have a skin of b2_polygonRadius.
  EXPECT_EQ(hit.normal.y, 1.0f);
}

TEST(CApi, ProfileByStageNameAndIndex) {
  TestWorld tw;
  ASSERT_EQ(surge_stage_count(), stageNames().size());
  for (uint32_t k = 0; k < surge_stage_count(); ++k) EXPECT_EQ(std::string(surge_stage_name(k)), stageNames()[k]);
  EXPECT_EQ(surge_stage_name(surge_stage_count()), nullptr);
  for (int k = 0; k < 30; ++k) SURGE_OK_OR_FAIL(surge_world_step(tw.world, 1.0f / 60.0f));  // Water on the floor.
  surge_step_profile profile;
  SURGE_OK_OR_FAIL(surge_world_get_profile(tw.world, &profile));
  EXPECT_EQ(profile.substeps, 2u);  // TestWorld's particle_iterations.
  uint32_t particles = 0;
  SURGE_OK_OR_FAIL(surge_world_get_particle_count(tw.world, &particles));
  EXPECT_EQ(profile.particle_count, particles);
  EXPECT_GT(profile.contact_count, 0u);
  EXPECT_GT(profile.body_contact_count, 0u);
  uint32_t totalRuns = 0;
  for (uint32_t k = 0; k < surge_stage_count(); ++k) {
    surge_stage_figures byIndex, byName;
    SURGE_OK_OR_FAIL(surge_world_get_stage_figures(tw.world, k, &byIndex));
    SURGE_OK_OR_FAIL(surge_world_get_stage_figures_by_name(tw.world, surge_stage_name(k), &byName));
    EXPECT_STREQ(byIndex.name, surge_stage_name(k));
    EXPECT_EQ(byIndex.runs, byName.runs);
    EXPECT_EQ(byIndex.milliseconds, byName.milliseconds);
    totalRuns += byIndex.runs;
  }
  EXPECT_GT(totalRuns, 0u);
  surge_stage_figures sort;
  SURGE_OK_OR_FAIL(surge_world_get_stage_figures_by_name(tw.world, "sort", &sort));
  EXPECT_EQ(sort.runs, 2u);  // Once per substep.
  surge_particle_contacts contacts;
  SURGE_OK_OR_FAIL(surge_world_get_particle_contacts(tw.world, &contacts));
  EXPECT_GT(contacts.count, 0u);
  for (uint32_t k = 0; k < contacts.count; ++k) ASSERT_LT(std::max(contacts.a[k], contacts.b[k]), particles);
}

TEST(CApi, SettersTakeEffect) {
  TestWorld tw;
  SURGE_OK_OR_FAIL(surge_world_set_thread_count(tw.world, 3));
  SURGE_OK_OR_FAIL(surge_world_set_particle_radius(tw.world, 0.04f));
  SURGE_OK_OR_FAIL(surge_world_set_particle_damping(tw.world, 0.5f));
  SURGE_OK_OR_FAIL(surge_world_set_particle_gravity_scale(tw.world, 2.0f));
  SURGE_OK_OR_FAIL(surge_world_set_gravity(tw.world, {1.0f, -5.0f}));
  SURGE_OK_OR_FAIL(surge_world_set_iterations(tw.world, 5, 4, 1));
  SURGE_OK_OR_FAIL(surge_world_set_simd_enabled(tw.world, false));
  int32_t threads = 0, vi = 0, pi = 0, particle = 0;
  SURGE_OK_OR_FAIL(surge_world_get_thread_count(tw.world, &threads));
  EXPECT_EQ(threads, 3);
  SURGE_OK_OR_FAIL(surge_world_get_iterations(tw.world, &vi, &pi, &particle));
  EXPECT_EQ(vi * 100 + pi * 10 + particle, 541);
  surge_particle_system_def def;
  SURGE_OK_OR_FAIL(surge_world_get_particle_system_def(tw.world, &def));
  EXPECT_EQ(def.radius, 0.04f);
  EXPECT_EQ(def.damping_strength, 0.5f);
  EXPECT_EQ(def.gravity_scale, 2.0f);
  EXPECT_EQ(def.max_count, 400u);
  surge_vec2 g;
  SURGE_OK_OR_FAIL(surge_world_get_gravity(tw.world, &g));
  EXPECT_TRUE((g == surge_vec2{1.0f, -5.0f}));
  bool simd = true;
  SURGE_OK_OR_FAIL(surge_world_get_simd_enabled(tw.world, &simd));
  EXPECT_FALSE(simd);
  for (int k = 0; k < 3; ++k) SURGE_OK_OR_FAIL(surge_world_step(tw.world, 0.02f));
  double time = 0;
  SURGE_OK_OR_FAIL(surge_world_get_time(tw.world, &time));
  EXPECT_NEAR(time, 0.06, 1e-6);
  surge_step_profile profile;
  SURGE_OK_OR_FAIL(surge_world_get_profile(tw.world, &profile));
  EXPECT_EQ(profile.substeps, 1u);
  int32_t recommended = 0;
  SURGE_OK_OR_FAIL(surge_recommended_particle_iterations({0, -10}, 0.05f, 1.0f / 60.0f, &recommended));
  EXPECT_EQ(recommended, recommendedParticleIterations({0, -10}, 0.05f, 1.0f / 60.0f));
}

// The thread count and the SIMD switch do not change the bits, through the C API as well.
TEST(CApi, SameHashForEveryThreadCountAndKernel) {
  std::vector<std::uint64_t> hashes;
  for (const auto& [threads, simd] : {std::pair{1, true}, std::pair{3, true}, std::pair{2, false}}) {
    TestWorld tw;
    SURGE_OK_OR_FAIL(surge_world_set_thread_count(tw.world, threads));
    SURGE_OK_OR_FAIL(surge_world_set_simd_enabled(tw.world, simd));
    for (int k = 0; k < 30; ++k) SURGE_OK_OR_FAIL(surge_world_step(tw.world, 1.0f / 60.0f));
    hashes.push_back(tw.snapshot().hash);
  }
  EXPECT_EQ(hashes[0], hashes[1]);
  EXPECT_EQ(hashes[0], hashes[2]);
}

// Every kernel width the library offers, chosen through the C API, gives the same bits.
TEST(CApi, SimdWidthsAreOfferedChosenAndGiveTheSameHash) {
  uint32_t count = 0;
  SURGE_OK_OR_FAIL(surge_simd_widths(nullptr, 0, &count));
  ASSERT_GE(count, 1u);
  std::vector<uint32_t> widths(count);
  uint32_t again = 0;
  SURGE_OK_OR_FAIL(surge_simd_widths(widths.data(), count, &again));
  EXPECT_EQ(again, count);
  std::vector<uint32_t> expected;
  for (const std::size_t w : simdWidths()) expected.push_back(static_cast<uint32_t>(w));
  EXPECT_EQ(widths, expected);
  EXPECT_EQ(surge_simd_widths(nullptr, 2, &again), SURGE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(surge_simd_widths(widths.data(), count, nullptr), SURGE_ERROR_INVALID_ARGUMENT);
  std::vector<std::uint64_t> hashes;
  for (const uint32_t width : widths) {
    TestWorld tw;
    SURGE_OK_OR_FAIL(surge_world_set_simd_width(tw.world, width));
    uint32_t chosen = 0;
    SURGE_OK_OR_FAIL(surge_world_get_simd_width(tw.world, &chosen));
    EXPECT_EQ(chosen, width);
    for (int k = 0; k < 30; ++k) SURGE_OK_OR_FAIL(surge_world_step(tw.world, 1.0f / 60.0f));
    hashes.push_back(tw.snapshot().hash);
  }
  for (std::size_t k = 1; k < hashes.size(); ++k) EXPECT_EQ(hashes[k], hashes[0]) << widths[k] << " lanes";
  TestWorld tw;
  uint32_t before = 0;
  SURGE_OK_OR_FAIL(surge_world_get_simd_width(tw.world, &before));
  EXPECT_EQ(surge_world_set_simd_width(tw.world, 3), SURGE_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(surge_last_error()).find("lanes"), std::string::npos) << surge_last_error();
  uint32_t after = 0;
  SURGE_OK_OR_FAIL(surge_world_get_simd_width(tw.world, &after));
  EXPECT_EQ(after, before);
  EXPECT_EQ(surge_world_get_simd_width(tw.world, nullptr), SURGE_ERROR_INVALID_ARGUMENT);
}

}  // namespace
}  // namespace surge::capi_test

namespace surge::capi_test {
namespace {

// surge_world_def.particle_filter is matched against fixtures' filters with Box2D's rule.
TEST(CApi, ParticleFilterAgainstFixtureFilters) {
  for (const bool masked : {false, true}) {
    surge_world_def def = surge_default_world_def();
    def.particle_system.radius = 0.05f;
    def.particle_filter.category_bits = 0x0002;
    surge_world_id world{};
    SURGE_OK_OR_FAIL(surge_world_create(&def, &world));
    const surge_body_def floorDef = surge_default_body_def();
    surge_body_id floor{};
    SURGE_OK_OR_FAIL(surge_body_create(world, &floorDef, &floor));
    surge_fixture_def fixtureDef = surge_default_fixture_def();
    if (masked) fixtureDef.filter.mask_bits = 0xFFFD;  // Everything but the particles' category.
    surge_shape slab{};
    slab.type = SURGE_SHAPE_BOX;
    slab.half_width = 2.0f;
    slab.half_height = 0.1f;
    slab.center = {0.0f, -0.1f};
    SURGE_OK_OR_FAIL(surge_fixture_create(world, floor, &fixtureDef, &slab, nullptr));
    surge_group_def water = surge_default_group_def();
    surge_shape block{};
    block.type = SURGE_SHAPE_BOX;
    block.half_width = 0.3f;
    block.half_height = 0.2f;
    block.center = {0.0f, 0.3f};
    water.shape = &block;
    SURGE_OK_OR_FAIL(surge_group_create(world, &water, nullptr));
    for (int k = 0; k < 60; ++k) SURGE_OK_OR_FAIL(surge_world_step(world, 1.0f / 60.0f));
    surge_float_array y;
    SURGE_OK_OR_FAIL(surge_particles_get_positions(world, nullptr, &y));
    const float lowest = *std::min_element(y.data, y.data + y.count);
    if (masked) {
      EXPECT_LT(lowest, -1.0f);
    } else {
      EXPECT_GT(lowest, -0.1f);
    }
    SURGE_EXPECT_OK(surge_world_destroy(world));
  }
}

}  // namespace
}  // namespace surge::capi_test

namespace surge::capi_test {
namespace {

// Groups of every shape type give the particles the C++ API gives for the same shape.
TEST(CApi, GroupsOfEveryShape) {
  const std::vector<surge_vec2> points = {{-0.4f, 0.0f}, {0.0f, 0.3f}, {0.4f, 0.0f}, {0.2f, -0.3f}};
  const std::vector<Vec2> cppPoints = {{-0.4f, 0.0f}, {0.0f, 0.3f}, {0.4f, 0.0f}, {0.2f, -0.3f}};
  std::vector<std::pair<surge_shape, Shape>> cases;
  surge_shape s{};
  s.type = SURGE_SHAPE_CIRCLE, s.radius = 0.3f, s.center = {0.1f, 0.0f};
  cases.emplace_back(s, Shape::circle({0.1f, 0.0f}, 0.3f));
  s = {}, s.type = SURGE_SHAPE_BOX, s.half_width = 0.3f, s.half_height = 0.2f, s.angle = 0.4f;
  cases.emplace_back(s, Shape::box(0.3f, 0.2f, {}, 0.4f));
  s = {}, s.type = SURGE_SHAPE_POLYGON, s.vertices = points.data(), s.vertex_count = 4;
  cases.emplace_back(s, Shape::polygon(cppPoints));
  s = {}, s.type = SURGE_SHAPE_EDGE, s.vertices = points.data(), s.vertex_count = 2;
  cases.emplace_back(s, Shape::edge(cppPoints[0], cppPoints[1]));
  s = {}, s.type = SURGE_SHAPE_CHAIN, s.vertices = points.data(), s.vertex_count = 4, s.loop = true;
  cases.emplace_back(s, Shape::chain(cppPoints, true));
  for (const auto& [shape, cppShape] : cases) {
    SCOPED_TRACE(static_cast<int>(shape.type));
    TestWorld tw;
    surge_group_def def = surge_default_group_def();
    def.shape = &shape;
    def.position = {0.0f, 3.0f};
    def.stride = 0.07f;
    def.lifetime = 2.0f;
    def.color = {9, 8, 7, 6};
    surge_group_id group{};
    SURGE_OK_OR_FAIL(surge_group_create(tw.world, &def, &group));
    surge_group_info info;
    SURGE_OK_OR_FAIL(surge_group_get_info(tw.world, group, &info));

    ParticleSystemDef cppDef;
    cppDef.radius = 0.05f;
    ParticleSystem cpp(cppDef);
    ParticleGroupDef g;
    g.shape = &cppShape;
    g.position = {0.0f, 3.0f};
    g.stride = 0.07f;
    g.lifetime = 2.0f;
    const ParticleGroupInfo expected = cpp.groupInfo(cpp.createGroup(g));
    EXPECT_EQ(info.count, expected.count);
    EXPECT_EQ(info.center.x, expected.center.x);
    EXPECT_EQ(info.center.y, expected.center.y);
    EXPECT_GT(info.count, 3u);
    std::vector<surge_particle_id> members(info.count);
    uint32_t count = 0;
    SURGE_OK_OR_FAIL(surge_group_get_particles(tw.world, group, members.data(), info.count, &count));
    float lifetime = 0.0f;
    SURGE_OK_OR_FAIL(surge_particle_get_lifetime(tw.world, members[0], &lifetime));
    EXPECT_NEAR(lifetime, 2.0f, 1.0f / 60.0f);
    surge_color color;
    SURGE_OK_OR_FAIL(surge_particle_get_color(tw.world, members[0], &color));
    EXPECT_EQ(color.r, 9);
  }
}

}  // namespace
}  // namespace surge::capi_test

namespace surge::capi_test {
namespace {

// The C forms of applyForce, applyLinearImpulse and pause reach the C++ ones
// (tests/forces_test.cpp checks their figures); paused particles stand still while the
// bodies go on.
TEST(CApi, ForcesImpulsesAndPauseMatchTheCppApi) {
  TestWorld tw;
  surge_vec2 before{};
  SURGE_OK_OR_FAIL(surge_particle_get_velocity(tw.world, tw.particle, &before));
  SURGE_OK_OR_FAIL(surge_particle_apply_linear_impulse(tw.world, tw.particle, {0.001f, 0.0f}));
  surge_vec2 after{};
  SURGE_OK_OR_FAIL(surge_particle_get_velocity(tw.world, tw.particle, &after));
  surge_particle_system_def def{};
  SURGE_OK_OR_FAIL(surge_world_get_particle_system_def(tw.world, &def));
  const float stride = 0.75f * 2.0f * def.radius;
  const float mass = def.density * stride * stride;
  EXPECT_FLOAT_EQ(after.x - before.x, 0.001f / mass);
  SURGE_OK_OR_FAIL(surge_particle_apply_force(tw.world, tw.particle, {1.0f, 0.0f}));
  SURGE_OK_OR_FAIL(surge_group_apply_force(tw.world, tw.water, {0.0f, 2.0f}));
  SURGE_OK_OR_FAIL(surge_group_apply_linear_impulse(tw.world, tw.water, {0.0f, 0.01f}));
  EXPECT_EQ(surge_particle_apply_force(tw.world, tw.particle, {NAN, 0.0f}), SURGE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(surge_group_apply_force(tw.world, surge_group_id{999, 3}, {1.0f, 0.0f}), SURGE_ERROR_INVALID_HANDLE);
  SURGE_OK_OR_FAIL(surge_world_step(tw.world, 1.0f / 60.0f));
  bool paused = true;
  SURGE_OK_OR_FAIL(surge_world_get_particles_paused(tw.world, &paused));
  EXPECT_FALSE(paused);
  SURGE_OK_OR_FAIL(surge_world_set_particles_paused(tw.world, true));
  SURGE_OK_OR_FAIL(surge_world_get_particles_paused(tw.world, &paused));
  EXPECT_TRUE(paused);
  surge_vec2 still{}, stillAfter{};
  SURGE_OK_OR_FAIL(surge_particle_get_position(tw.world, tw.particle, &still));
  surge_vec2 boxBefore{}, boxAfter{};
  SURGE_OK_OR_FAIL(surge_body_get_world_center(tw.world, tw.box, &boxBefore));
  for (int k = 0; k < 10; ++k) SURGE_OK_OR_FAIL(surge_world_step(tw.world, 1.0f / 60.0f));
  SURGE_OK_OR_FAIL(surge_particle_get_position(tw.world, tw.particle, &stillAfter));
  SURGE_OK_OR_FAIL(surge_body_get_world_center(tw.world, tw.box, &boxAfter));
  EXPECT_TRUE(still == stillAfter) << "paused particles stand still";
  EXPECT_FALSE(boxBefore == boxAfter) << "the bodies go on";
}

}  // namespace
}  // namespace surge::capi_test

namespace surge::capi_test {
namespace {

TEST(CApi, DestructionEventsReportListenedParticlesOnce) {
  TestWorld tw;
  surge_particle_def def = surge_default_particle_def();
  def.flags = SURGE_PARTICLE_DESTRUCTION_LISTENER;
  def.position = {0.3f, 2.0f};
  def.user_data = 42;
  surge_particle_id p{};
  SURGE_OK_OR_FAIL(surge_particle_create(tw.world, &def, &p));
  SURGE_OK_OR_FAIL(surge_particle_destroy(tw.world, p));
  SURGE_OK_OR_FAIL(surge_particle_destroy(tw.world, tw.particle));  // Not listened to.
  SURGE_OK_OR_FAIL(surge_world_step(tw.world, 1.0f / 60.0f));
  const surge_destruction_event* events = nullptr;
  uint32_t count = 0;
  SURGE_OK_OR_FAIL(surge_world_take_destruction_events(tw.world, &events, &count));
  ASSERT_EQ(count, 1u);
  EXPECT_EQ(events[0].particle.slot, p.slot);
  EXPECT_EQ(events[0].user_data, 42u);
  EXPECT_EQ(events[0].position.x, 0.3f);
  SURGE_OK_OR_FAIL(surge_world_take_destruction_events(tw.world, &events, &count));
  EXPECT_EQ(count, 0u);
  EXPECT_EQ(events, nullptr);
  EXPECT_EQ(surge_world_take_destruction_events(tw.world, nullptr, &count), SURGE_ERROR_INVALID_ARGUMENT);
}

}  // namespace
}  // namespace surge::capi_test

namespace surge::capi_test {
namespace {

TEST(CApi, JoinAndSplitGroupsMatchTheCppApi) {
  TestWorld tw;
  surge_group_def def = surge_default_group_def();
  const surge_vec2 left[] = {{-1.0f, 2.0f}, {-0.93f, 2.0f}}, right[] = {{1.0f, 2.0f}};
  def.positions = left, def.position_count = 2, def.group_flags = SURGE_GROUP_SOLID;
  surge_group_id a{}, b{};
  SURGE_OK_OR_FAIL(surge_group_create(tw.world, &def, &a));
  def.positions = right, def.position_count = 1;
  SURGE_OK_OR_FAIL(surge_group_create(tw.world, &def, &b));
  SURGE_OK_OR_FAIL(surge_group_join(tw.world, a, b));
  EXPECT_FALSE(surge_group_is_valid(tw.world, b));
  surge_group_info info{};
  SURGE_OK_OR_FAIL(surge_group_get_info(tw.world, a, &info));
  EXPECT_EQ(info.count, 3u);
  EXPECT_EQ(surge_group_join(tw.world, a, a), SURGE_ERROR_INVALID_ARGUMENT);
  uint32_t count = 0;
  EXPECT_EQ(surge_group_split(tw.world, a, nullptr, 1, &count), SURGE_ERROR_INVALID_ARGUMENT);
  SURGE_OK_OR_FAIL(surge_group_get_info(tw.world, a, &info));
  EXPECT_EQ(info.count, 3u) << "a refused split changes nothing";
  surge_group_id made[4]{};
  SURGE_OK_OR_FAIL(surge_group_split(tw.world, a, made, 4, &count));
  ASSERT_EQ(count, 1u) << "the far particle is a part of its own";
  SURGE_OK_OR_FAIL(surge_group_get_info(tw.world, made[0], &info));
  EXPECT_EQ(info.count, 1u);
  EXPECT_EQ(info.group_flags, SURGE_GROUP_SOLID);
}

}  // namespace
}  // namespace surge::capi_test

namespace surge::capi_test {
namespace {

// The particle system's events, filter, stuck candidates, queries and frames through the C
// API, against brute force over the world's arrays.
TEST(CApi, ParticleEventsFilterQueriesAndFrames) {
  TestWorld tw;
  SURGE_OK_OR_FAIL(surge_world_step(tw.world, 1.0f / 60.0f));
  surge_float_array x, y;
  SURGE_OK_OR_FAIL(surge_particles_get_positions(tw.world, &x, &y));
  surge_particle_system_def system{};
  SURGE_OK_OR_FAIL(surge_world_get_particle_system_def(tw.world, &system));
  const float diameter = 2 * system.radius;

  // Shape query: every particle well inside the circle is found, none well outside.
  surge_shape circle{};
  circle.type = SURGE_SHAPE_CIRCLE, circle.radius = 0.3f, circle.center = {-0.5f, 0.4f};
  std::vector<uint32_t> inShape;
  auto collect = [](void* context, surge_particle_id, uint32_t index) {
    static_cast<std::vector<uint32_t>*>(context)->push_back(index);
    return true;
  };
  SURGE_OK_OR_FAIL(surge_world_query_particles_in_shape(tw.world, &circle, {{0, 0}, 0}, collect, &inShape));
  EXPECT_TRUE(std::is_sorted(inShape.begin(), inShape.end()));
  for (uint32_t i = 0; i < x.count; ++i) {
    const float d = std::hypot(x.data[i] + 0.5f, y.data[i] - 0.4f);
    const bool found = std::find(inShape.begin(), inShape.end(), i) != inShape.end();
    if (d < 0.299f) {
      EXPECT_TRUE(found) << i;
    } else if (d > 0.301f) {
      EXPECT_FALSE(found) << i;
    }
  }
  EXPECT_FALSE(inShape.empty());

  // Ray cast: by fraction, each hit within a diameter of its particle.
  struct RayHits {
    const surge_float_array *x, *y;
    float diameter;
    std::vector<float> fractions;
    bool near = true;
  } rayHits{&x, &y, diameter, {}, true};
  auto ray = [](void* context, surge_particle_id, uint32_t index, surge_vec2 point, surge_vec2, float fraction) {
    auto& h = *static_cast<RayHits*>(context);
    h.fractions.push_back(fraction);
    h.near = h.near && std::hypot(point.x - h.x->data[index], point.y - h.y->data[index]) <= h.diameter * 1.001f;
    return true;
  };
  SURGE_OK_OR_FAIL(surge_world_ray_cast_particles(tw.world, {-2.0f, 0.3f}, {2.0f, 0.3f}, ray, &rayHits));
  EXPECT_FALSE(rayHits.fractions.empty());
  EXPECT_TRUE(std::is_sorted(rayHits.fractions.begin(), rayHits.fractions.end()));
  EXPECT_TRUE(rayHits.near);
  EXPECT_EQ(surge_world_ray_cast_particles(tw.world, {0, 0}, {1, 0}, nullptr, nullptr), SURGE_ERROR_INVALID_ARGUMENT);

  surge_aabb box{};
  SURGE_OK_OR_FAIL(surge_world_compute_particle_aabb(tw.world, &box));
  EXPECT_EQ(box.lower.x, *std::min_element(x.data, x.data + x.count) - diameter);
  EXPECT_EQ(box.upper.y, *std::max_element(y.data, y.data + y.count) + diameter);
  double energy = -1;
  SURGE_OK_OR_FAIL(surge_world_get_collision_energy(tw.world, &energy));
  EXPECT_GE(energy, 0.0);

  // Particle contact events for a listened pair, and a filter that refuses everything.
  surge_particle_def def = surge_default_particle_def();
  def.flags = SURGE_PARTICLE_PARTICLE_CONTACT_LISTENER | SURGE_PARTICLE_PARTICLE_CONTACT_FILTER;
  def.position = {5.0f, 5.0f};
  surge_particle_id a{}, b{};
  SURGE_OK_OR_FAIL(surge_particle_create(tw.world, &def, &a));
  def.position = {5.06f, 5.0f};
  SURGE_OK_OR_FAIL(surge_particle_create(tw.world, &def, &b));
  SURGE_OK_OR_FAIL(surge_world_step(tw.world, 1.0f / 60.0f));
  surge_particle_contact_events events{};
  SURGE_OK_OR_FAIL(surge_world_get_particle_contact_events(tw.world, &events));
  ASSERT_EQ(events.begin_count, 1u);
  EXPECT_EQ(events.begin_events[0].a.slot, std::min(a.slot, b.slot));
  uint32_t asked = 0;
  auto refuse = [](void* context, surge_particle_id, surge_particle_id) {
    ++*static_cast<uint32_t*>(context);
    return false;
  };
  SURGE_OK_OR_FAIL(surge_world_set_particle_contact_filter(tw.world, refuse, &asked));
  SURGE_OK_OR_FAIL(surge_world_step(tw.world, 1.0f / 60.0f));
  EXPECT_GT(asked, 0u);
  SURGE_OK_OR_FAIL(surge_world_get_particle_contact_events(tw.world, &events));
  EXPECT_EQ(events.begin_count, 0u);
  EXPECT_EQ(events.end_count, 1u) << "refused, the pair no longer touches";
  SURGE_OK_OR_FAIL(surge_world_set_particle_contact_filter(tw.world, nullptr, nullptr));

  // Stuck candidates: the call works and the threshold is checked.
  EXPECT_EQ(surge_world_set_stuck_threshold(tw.world, -1), SURGE_ERROR_INVALID_ARGUMENT);
  SURGE_OK_OR_FAIL(surge_world_set_stuck_threshold(tw.world, 1));
  SURGE_OK_OR_FAIL(surge_world_step(tw.world, 1.0f / 60.0f));
  const surge_particle_id* stuck = nullptr;
  uint32_t stuckCount = 99;
  SURGE_OK_OR_FAIL(surge_world_get_stuck_candidates(tw.world, &stuck, &stuckCount));
  EXPECT_EQ(stuckCount, 0u) << "nothing is wedged between two fixtures";
  EXPECT_EQ(stuck, nullptr);

  // A rigid group's frame and a particle's rest offset.
  surge_group_def group = surge_default_group_def();
  surge_shape square{};
  square.type = SURGE_SHAPE_BOX, square.half_width = 0.1f, square.half_height = 0.1f;
  group.shape = &square, group.group_flags = SURGE_GROUP_RIGID, group.position = {-5.0f, 5.0f}, group.angle = 0.5f;
  surge_group_id g{};
  SURGE_OK_OR_FAIL(surge_group_create(tw.world, &group, &g));
  surge_group_info info{};
  SURGE_OK_OR_FAIL(surge_group_get_info(tw.world, g, &info));
  EXPECT_EQ(info.position.x, -5.0f);
  EXPECT_FLOAT_EQ(info.angle, 0.5f);
  surge_particle_id first{};
  uint32_t count = 0;
  SURGE_OK_OR_FAIL(surge_group_get_particles(tw.world, g, &first, 1, &count));
  surge_vec2 offset{}, at{};
  SURGE_OK_OR_FAIL(surge_particle_get_rest_offset(tw.world, first, &offset));
  SURGE_OK_OR_FAIL(surge_particle_get_position(tw.world, first, &at));
  const Vec2 placed = Transform{{info.position.x, info.position.y}, info.angle}.apply({offset.x, offset.y});
  EXPECT_NEAR(placed.x, at.x, 1e-5f);
  EXPECT_NEAR(placed.y, at.y, 1e-5f);
  EXPECT_LE(std::abs(offset.x), 0.1f + 1e-5f);
}

}  // namespace
}  // namespace surge::capi_test
