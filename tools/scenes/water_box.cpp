#include "water_box.h"

#include <algorithm>
#include <cmath>

namespace surge::scenes {

ParticleSystem makeWaterBox(const WaterBoxOptions& o) {
  ParticleSystemDef def;
  def.radius = o.radius;
  def.threadCount = o.threads;
  ParticleSystem system(def);
  // Walls are packed tighter than water (pitch 0.5 D instead of 0.75 D): pressure is capped
  // at 0.25 p_c, and at the water's pitch a deep column squeezes particles between them.
  const float stride = o.wallStride * o.radius;
  const float wall = o.wallLayers * stride;
  ParticleGroupDef walls;
  walls.flags = kWallParticle;
  walls.stride = stride;
  walls.color = {90, 90, 100, 255};
  // Floor, left and right walls as boxes of wall particles.
  const Shape floor = Shape::box(0.5f * o.boxWidth + wall, 0.5f * wall, {0.5f * o.boxWidth, -0.5f * wall - stride});
  const Shape left = Shape::box(0.5f * wall, 0.5f * o.boxHeight, {-0.5f * wall - stride, 0.5f * o.boxHeight});
  const Shape right =
      Shape::box(0.5f * wall, 0.5f * o.boxHeight, {o.boxWidth + 0.5f * wall + stride, 0.5f * o.boxHeight});
  for (const Shape* shape : {&floor, &left, &right}) {
    walls.shape = shape;
    system.createGroup(walls);
  }
  ParticleGroupDef water;
  water.color = {40, 120, 230, 255};
  const Shape block =
      Shape::box(0.5f * o.waterWidth, 0.5f * o.waterHeight, {0.5f * o.waterWidth, 0.5f * o.waterHeight});
  water.shape = &block;
  system.createGroup(water);
  return system;
}

WaterBoxOptions waterBoxForCount(std::uint32_t particles, float radius, float maxDepth) {
  WaterBoxOptions o;
  o.radius = radius;
  const float stride = 1.5f * radius;
  const float area = static_cast<float>(particles) * stride * stride;
  o.waterHeight = std::min(std::sqrt(2.0f * area), maxDepth);
  o.waterWidth = area / o.waterHeight;
  o.boxWidth = 1.5f * o.waterWidth;
  o.boxHeight = 2.0f * o.waterHeight;
  return o;
}

WaterBoxOptions damBreakForCount(std::uint32_t particles, float radius) {
  WaterBoxOptions o;
  o.radius = radius;
  const float stride = 1.5f * radius;
  const float w = std::sqrt(static_cast<float>(particles) / 2.0f) * stride;
  o.waterWidth = w;
  o.waterHeight = 2.0f * w;
  o.boxWidth = 4.0f * w;
  o.boxHeight = 3.0f * w;
  return o;
}

}  // namespace surge::scenes
