#pragma once
// An open bin of wall particles whose inside is [0, width] x [0, height]: a floor and two
// sides `thickness` thick, at a pitch of one radius (tighter than the fluid's, so nothing
// squeezes through).

#include "surge/particle_system.h"

namespace surge::testing {

inline void addWallBin(ParticleSystem& system, float radius, float width, float height, float thickness,
                       Color color = {}) {
  ParticleGroupDef walls;
  walls.flags = kWallParticle;
  walls.stride = radius;
  walls.color = color;
  const float t = thickness;
  const Shape floor = Shape::box(0.5f * width + t, 0.5f * t, {0.5f * width, -0.5f * t - radius});
  const Shape left = Shape::box(0.5f * t, 0.5f * height, {-0.5f * t - radius, 0.5f * height});
  const Shape right = Shape::box(0.5f * t, 0.5f * height, {width + 0.5f * t + radius, 0.5f * height});
  for (const Shape* shape : {&floor, &left, &right}) {
    walls.shape = shape;
    system.createGroup(walls);
  }
}

}  // namespace surge::testing
