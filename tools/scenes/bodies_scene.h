#pragma once
// LiquidFun's `bodies` comparison scene (as tools/scenes/bodies.json; docs/scene-format.md): a water
// layer in an open-top container of three Box2D edges, with 40 dynamic bodies (boxes and
// circles, density 0.5) above it. Owns the world, the particles and the bridge.

#include <box2d/b2_world.h>

#include <memory>

#include "surge/box2d/bridge.h"
#include "surge/particle_system.h"

namespace surge::scenes {

struct BodiesScene {
  std::unique_ptr<b2World> world;
  std::unique_ptr<ParticleSystem> particles;
  std::unique_ptr<box2d::Bridge> bridge;
  float width = 0.0f;  // w: the container is 4w wide and 3w tall.

  /// One 1/60 s step with the anchor's iterations (Box2D 8 and 3, particles 3).
  void step() { bridge->step(1.0f / 60.0f, 8, 3, 3); }
};

/// The scene for about `particles` water particles (30,000 gives the anchor's 30,380).
BodiesScene makeBodiesScene(std::uint32_t particles = 30000, std::int32_t threads = 1, std::int32_t bodyRows = 4);

}  // namespace surge::scenes
