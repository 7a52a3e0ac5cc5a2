#pragma once
// The water-box scene shared by tests, benchmarks and the command-line tools: a water
// block in the lower-left corner of an open-top container of wall particles.

#include "surge/particle_system.h"

namespace surge::scenes {

struct WaterBoxOptions {
  float radius = 0.05f;
  float boxWidth = 2.0f;    // Inner width of the container (m).
  float boxHeight = 2.0f;   // Inner height (m).
  float waterWidth = 0.8f;  // Water block, in the lower-left corner (m).
  float waterHeight = 1.2f;
  std::int32_t threads = 1;
  float wallStride = 1.0f;  // In radii.
  float wallLayers = 4.0f;
};

/// A container of wall particles (open top) holding a water block.
ParticleSystem makeWaterBox(const WaterBoxOptions& o);

/// Options for about `particles` water particles: a block at most `maxDepth` tall (2:1
/// tall:wide when that fits) collapsing in a box 1.5 times its width, 2 depths high.
/// Pressure is capped at 0.25 p_c, so walls of particles hold a limited depth of water:
/// about 10 m for r = 0.05 at 1/60 s in 3 substeps (tests/wall_test.cpp holds 8 m); the
/// default cap of 6 m keeps a margin.
WaterBoxOptions waterBoxForCount(std::uint32_t particles, float radius = 0.05f, float maxDepth = 6.0f);

/// LiquidFun's dam_break geometry (tools/scenes/dam_break.json, docs/scene-format.md) with walls of
/// particles: block [0, w] x [0, 2w], w = sqrt(N / 2) * 0.75 D, in a 4w x 3w box.
WaterBoxOptions damBreakForCount(std::uint32_t particles, float radius = 0.05f);

}  // namespace surge::scenes
