#pragma once
// The water-box scene shared by tests, benchmarks and the command-line tools: a water
// block in the lower-left corner of an open-top container of wall particles.

#include "surge/particle_system.h"

namespace surge::scenes {

struct WaterBoxOptions {
  float radius = 0.05f;
  float boxWidth = 2.0f;     // Inner width of the container (m).
  float boxHeight = 2.0f;    // Inner height (m).
  float waterWidth = 0.8f;   // Water block, in the lower-left corner (m).
  float waterHeight = 1.2f;
  std::int32_t threads = 1;
  float wallStride = 1.0f;  // In radii.
  float wallLayers = 4.0f;
};

/// A container of wall particles (open top) holding a water block.
ParticleSystem makeWaterBox(const WaterBoxOptions& o);

/// Options for about `particles` water particles: a dam-break-shaped block (w x 2w) in a
/// 4w x 3w box, like ../shared/anchors' dam_break but with wall particles for walls.
WaterBoxOptions waterBoxForCount(std::uint32_t particles, float radius = 0.05f);

}  // namespace surge::scenes
