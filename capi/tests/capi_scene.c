/* A whole scene driven through the C API only (C11): water, a dynamic body, every fixture
 * shape, contact events and destruction. Prints the state hash, the event counts and the
 * particle count after the last step; capi_scene_test.cpp builds the same scene with the C++
 * API and requires the same figures. Exits non-zero if any call fails or nothing happened.
 *
 * The scene (the C++ twin follows it line by line):
 *   world: gravity (0, -10), particle radius 0.05, particle iterations 3, 2 threads;
 *   body 1, static: a floor box 1.2 x 0.1 at (0, -0.1); a right wall box 0.1 x 0.8 at (1.3, 0.7);
 *     a left wall chain (-1.2, 1.5) (-1.2, 0.0) (-1.0, -0.01); a ramp edge (0.3, 0.3) (1.2, 0.6);
 *     a triangle polygon (-0.2, 0) (0.2, 0) (0, 0.15); a peg circle r 0.08 at (-0.6, 1.2);
 *   body 2, dynamic at (0.4, 1.6), angle 0.2: a box 0.15 x 0.1, density 1, friction 0.3, and a
 *     circle r 0.05 at (0.15, 0), density 2;
 *   a water group: box 0.45 x 0.35 at (-0.55, 0.45), listener flag, colour (30, 90, 200, 255);
 *   a second group: circle r 0.12 at (0.6, 1.1), velocity (0, -1);
 *   one particle at (0.0, 1.0), velocity (0.5, 0), listener flag, lifetime 1 s;
 *   a batch of 5 particles at (-0.9 + 0.1 k, 1.3);
 *   90 steps of 1/60 s; before step 20 an impulse (0.05, 0) on body 2 at its centre; before
 *   step 40 every particle in a circle r 0.15 at (-0.5, 0.2) is destroyed; before step 50 the
 *   second group is destroyed; before step 60 the first batch particle is destroyed; before
 *   step 70 body 2's circle fixture is destroyed; before step 80 body 2 gets velocity (0, 0.5).
 */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>

#include "surge/surge.h"

static int failures = 0;

static void check(surge_status status, const char* what) {
  if (status != SURGE_OK) {
    fprintf(stderr, "capi_scene: %s: %s: %s\n", what, surge_status_name(status), surge_last_error());
    exit(1);
  }
}

static void expect(int condition, const char* what) {
  if (!condition) {
    fprintf(stderr, "capi_scene: expected %s\n", what);
    ++failures;
  }
}

static surge_fixture_id add_fixture(surge_world_id world, surge_body_id body, const surge_fixture_def* def,
                                    const surge_shape* shape) {
  surge_fixture_id fixture = {0, 0};
  check(surge_fixture_create(world, body, def, shape, &fixture), "surge_fixture_create");
  return fixture;
}

int main(void) {
  surge_world_def world_def = surge_default_world_def();
  surge_world_id world = {0, 0};
  surge_body_def ground_def = surge_default_body_def(), dynamic_def = surge_default_body_def();
  surge_body_id ground, dynamic;
  surge_fixture_def fixture_def = surge_default_fixture_def();
  surge_fixture_id small_circle;
  surge_group_def water_def = surge_default_group_def(), ball_def = surge_default_group_def();
  surge_group_id water, ball;
  surge_particle_def single_def = surge_default_particle_def();
  surge_particle_batch_def batch_def = surge_default_particle_batch_def();
  surge_particle_id single, batch[5];
  surge_vec2 batch_positions[5];
  const surge_vec2 wall_chain[3] = {{-1.2f, 1.5f}, {-1.2f, 0.0f}, {-1.0f, -0.01f}};
  const surge_vec2 ramp[2] = {{0.3f, 0.3f}, {1.2f, 0.6f}};
  const surge_vec2 triangle[3] = {{-0.2f, 0.0f}, {0.2f, 0.0f}, {0.0f, 0.15f}};
  surge_shape shape;
  surge_contact_events events;
  uint64_t hash = 0, begins = 0, ends = 0;
  uint32_t count = 0, destroyed = 0, k;
  int step;

  world_def.particle_system.radius = 0.05f;
  world_def.particle_iterations = 3;
  world_def.thread_count = 2;
  check(surge_world_create(&world_def, &world), "surge_world_create");

  check(surge_body_create(world, &ground_def, &ground), "surge_body_create ground");
  shape = (surge_shape){.type = SURGE_SHAPE_BOX, .half_width = 1.2f, .half_height = 0.1f, .center = {0.0f, -0.1f}};
  add_fixture(world, ground, &fixture_def, &shape);
  shape = (surge_shape){.type = SURGE_SHAPE_BOX, .half_width = 0.1f, .half_height = 0.8f, .center = {1.3f, 0.7f}};
  add_fixture(world, ground, &fixture_def, &shape);
  shape = (surge_shape){.type = SURGE_SHAPE_CHAIN, .vertices = wall_chain, .vertex_count = 3};
  add_fixture(world, ground, &fixture_def, &shape);
  shape = (surge_shape){.type = SURGE_SHAPE_EDGE, .vertices = ramp, .vertex_count = 2};
  add_fixture(world, ground, &fixture_def, &shape);
  shape = (surge_shape){.type = SURGE_SHAPE_POLYGON, .vertices = triangle, .vertex_count = 3};
  add_fixture(world, ground, &fixture_def, &shape);
  shape = (surge_shape){.type = SURGE_SHAPE_CIRCLE, .radius = 0.08f, .center = {-0.6f, 1.2f}};
  add_fixture(world, ground, &fixture_def, &shape);

  dynamic_def.type = SURGE_BODY_DYNAMIC;
  dynamic_def.position = (surge_vec2){0.4f, 1.6f};
  dynamic_def.angle = 0.2f;
  check(surge_body_create(world, &dynamic_def, &dynamic), "surge_body_create dynamic");
  fixture_def.density = 1.0f;
  fixture_def.friction = 0.3f;
  shape = (surge_shape){.type = SURGE_SHAPE_BOX, .half_width = 0.15f, .half_height = 0.1f};
  add_fixture(world, dynamic, &fixture_def, &shape);
  fixture_def.density = 2.0f;
  shape = (surge_shape){.type = SURGE_SHAPE_CIRCLE, .radius = 0.05f, .center = {0.15f, 0.0f}};
  small_circle = add_fixture(world, dynamic, &fixture_def, &shape);

  shape = (surge_shape){.type = SURGE_SHAPE_BOX, .half_width = 0.45f, .half_height = 0.35f};
  water_def.shape = &shape;
  water_def.position = (surge_vec2){-0.55f, 0.45f};
  water_def.flags = SURGE_PARTICLE_FIXTURE_CONTACT_LISTENER;
  water_def.color = (surge_color){30, 90, 200, 255};
  check(surge_group_create(world, &water_def, &water), "surge_group_create water");

  shape = (surge_shape){.type = SURGE_SHAPE_CIRCLE, .radius = 0.12f};
  ball_def.shape = &shape;
  ball_def.position = (surge_vec2){0.6f, 1.1f};
  ball_def.linear_velocity = (surge_vec2){0.0f, -1.0f};
  check(surge_group_create(world, &ball_def, &ball), "surge_group_create ball");

  single_def.position = (surge_vec2){0.0f, 1.0f};
  single_def.velocity = (surge_vec2){0.5f, 0.0f};
  single_def.flags = SURGE_PARTICLE_FIXTURE_CONTACT_LISTENER;
  single_def.lifetime = 1.0f;
  check(surge_particle_create(world, &single_def, &single), "surge_particle_create");

  for (k = 0; k < 5; ++k) batch_positions[k] = (surge_vec2){-0.9f + 0.1f * (float)k, 1.3f};
  batch_def.positions = batch_positions;
  batch_def.count = 5;
  check(surge_particles_create(world, &batch_def, batch), "surge_particles_create");

  for (step = 1; step <= 90; ++step) {
    if (step == 20) {
      surge_vec2 center;
      check(surge_body_get_world_center(world, dynamic, &center), "surge_body_get_world_center");
      check(surge_body_apply_linear_impulse(world, dynamic, (surge_vec2){0.05f, 0.0f}, center, true), "impulse");
    }
    if (step == 40) {
      shape = (surge_shape){.type = SURGE_SHAPE_CIRCLE, .radius = 0.15f};
      check(surge_particles_destroy_in_shape(world, &shape, (surge_transform){{-0.5f, 0.2f}, 0.0f}, &destroyed),
            "surge_particles_destroy_in_shape");
      expect(destroyed > 0, "particles destroyed in the circle");
    }
    if (step == 50) {
      check(surge_group_destroy(world, ball), "surge_group_destroy");
      expect(!surge_group_is_valid(world, ball), "the destroyed group's handle to be stale");
    }
    if (step == 60) check(surge_particle_destroy(world, batch[0]), "surge_particle_destroy");
    if (step == 70) {
      check(surge_fixture_destroy(world, small_circle), "surge_fixture_destroy");
      expect(!surge_fixture_is_valid(world, small_circle), "the destroyed fixture's handle to be stale");
    }
    if (step == 80) check(surge_body_set_linear_velocity(world, dynamic, (surge_vec2){0.0f, 0.5f}), "velocity");
    check(surge_world_step(world, 1.0f / 60.0f), "surge_world_step");
    check(surge_world_get_contact_events(world, &events), "surge_world_get_contact_events");
    begins += events.begin_count;
    ends += events.end_count;
    for (k = 0; k < events.begin_count; ++k)
      expect(surge_fixture_is_valid(world, events.begin_events[k].fixture), "begin events to name live fixtures");
  }
  expect(!surge_particle_is_valid(world, single), "the particle with a 1 s lifetime to be gone after 1.5 s");
  expect(!surge_particle_is_valid(world, batch[0]), "the destroyed particle's handle to be stale");
  expect(surge_particle_is_valid(world, batch[1]), "the other batch particles to live");
  expect(begins > 0 && ends > 0, "begin and end contact events");

  check(surge_world_get_state_hash(world, &hash), "surge_world_get_state_hash");
  check(surge_world_get_particle_count(world, &count), "surge_world_get_particle_count");
  printf("state_hash %016" PRIx64 "\nbegin_events %" PRIu64 "\nend_events %" PRIu64 "\nparticles %" PRIu32 "\n", hash,
         begins, ends, count);

  check(surge_world_destroy(world), "surge_world_destroy");
  expect(!surge_world_is_valid(world), "the destroyed world's handle to be stale");
  expect(surge_body_get_transform(world, ground, &(surge_transform){{0.0f, 0.0f}, 0.0f}) == SURGE_ERROR_INVALID_HANDLE,
         "a call on a destroyed world to be refused");
  return failures == 0 ? 0 : 1;
}
