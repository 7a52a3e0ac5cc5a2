// The smallest Surge program: a block of water falls onto a floor of wall particles.
// Built with the project as `hello_world`; the README's library example is this file.

#include <cstdio>

#include "surge/particle_system.h"

int main() {
  surge::ParticleSystemDef def;  // LiquidFun's names and defaults.
  def.radius = 0.05f;            // metre
  def.threadCount = 2;           // Results do not depend on it.
  surge::ParticleSystem system(def);

  // A floor: wall particles on a lattice of 0.5 D.
  const surge::Shape floor = surge::Shape::box(4.0f, 0.1f, {0.0f, -0.2f});
  surge::ParticleGroupDef walls;
  walls.flags = surge::kWallParticle;
  walls.stride = 0.05f;
  walls.shape = &floor;
  system.createGroup(walls);

  // A block of water above it, on the default lattice of 0.75 D.
  const surge::Shape block = surge::Shape::box(0.5f, 0.5f, {0.0f, 1.0f});
  surge::ParticleGroupDef water;
  water.shape = &block;
  const surge::GroupHandle group = system.createGroup(water);

  for (int step = 0; step < 60; ++step) system.step(1.0f / 60.0f, 3);  // 1 s, 3 substeps each.

  // Spans over the SoA arrays (zero copy); handles find a particle wherever it moved.
  const surge::ParticleHandle first = system.groupParticles(group).front();
  const surge::Vec2 p = system.position(first);
  std::printf("%u particles, %llu contacts; first water particle at (%.3f, %.3f) m, %.3f ms last step\n",
              system.particleCount(), static_cast<unsigned long long>(system.profile().contactCount), p.x, p.y,
              system.profile().totalMilliseconds);
  return 0;
}
