/* Surge from C: a tank, a pour of water, a dropped box. Prints the box's height each second.
 * Build: cc hello_surge.c $(pkg-config --cflags --libs surge)   (or the hello_surge target)
 * Every call returns a surge_status; surge_last_error() says what went wrong. */
#include <stdio.h>
#include <stdlib.h>

#include "surge/surge.h"

/* Stops the program on a failed call, with Surge's message (it names the argument). */
static void check(surge_status status) {
  if (status != SURGE_OK) {
    fprintf(stderr, "hello_surge: %s: %s\n", surge_status_name(status), surge_last_error());
    exit(1);
  }
}

int main(void) {
  const float time_step = 1.0f / 60.0f;
  surge_world_def world_def = surge_default_world_def(); /* Box2D's and LiquidFun's defaults */
  surge_world_id world;
  surge_body_def tank_def = surge_default_body_def();
  surge_body_id tank, box;
  surge_fixture_def fixture_def = surge_default_fixture_def();
  /* The tank: a U of three segments, 2 m wide and 1.5 m deep, open at the top. Box2D 2.4
     chains collide with bodies on one side only, the right of their direction: this one runs
     right wall, floor, left wall, so the inside faces the box. (Particles see both sides.) */
  const surge_vec2 outline[4] = {{1.0f, 1.5f}, {1.0f, 0.0f}, {-1.0f, 0.0f}, {-1.0f, 1.5f}};
  surge_shape tank_shape = {.type = SURGE_SHAPE_CHAIN};
  surge_body_def box_def = surge_default_body_def();
  surge_shape box_shape = {.type = SURGE_SHAPE_BOX};
  surge_vec2 nozzle[6];
  surge_particle_batch_def pour = surge_default_particle_batch_def();
  surge_transform where;
  uint32_t particle_count;
  int step, k;

  world_def.particle_system.radius = 0.04f; /* metre */
  world_def.particle_iterations = 3;
  world_def.thread_count = 2; /* results do not depend on it */
  check(surge_world_create(&world_def, &world));

  check(surge_body_create(world, &tank_def, &tank)); /* static by default */
  tank_shape.vertices = outline;
  tank_shape.vertex_count = 4;
  check(surge_fixture_create(world, tank, &fixture_def, &tank_shape, NULL));

  box_def.type = SURGE_BODY_DYNAMIC;
  box_def.position.x = 0.2f;
  box_def.position.y = 2.5f;
  box_def.angle = 0.3f;
  check(surge_body_create(world, &box_def, &box));
  box_shape.half_width = 0.2f;
  box_shape.half_height = 0.15f;
  fixture_def.density = 0.5f; /* kg/m^2: lighter than the water (1 kg/m^2), so it floats */
  check(surge_fixture_create(world, box, &fixture_def, &box_shape, NULL));

  /* The pour: a row of 6 particles leaves a nozzle every step for the first second. */
  for (k = 0; k < 6; ++k) {
    nozzle[k].x = -0.6f + 0.06f * (float)k;
    nozzle[k].y = 1.2f;
  }
  pour.positions = nozzle;
  pour.count = 6;
  pour.color.b = 255;
  pour.color.a = 255;

  for (step = 1; step <= 5 * 60; ++step) {
    if (step <= 60) check(surge_particles_create(world, &pour, NULL));
    check(surge_world_step(world, time_step));
    if (step % 60 == 0) {
      check(surge_body_get_transform(world, box, &where));
      check(surge_world_get_particle_count(world, &particle_count));
      printf("t = %d s: box height %.3f m, %u particles\n", step / 60, where.position.y, particle_count);
    }
  }

  check(surge_world_destroy(world));
  /* The box fell into the tank and floats: above the floor, below where it started. */
  if (!(where.position.y > 0.0f && where.position.y < 2.5f)) {
    fprintf(stderr, "hello_surge: the box ended at %.3f m, outside the tank\n", where.position.y);
    return 1;
  }
  return 0;
}
