#pragma once
/// @file strip_view.h
/// What a strip of frames shows: the world window common to its panels and the top of its
/// speed colour scale, both chosen from the frames so that every panel is comparable.

#include <vector>

#include "snapshot.h"
#include "surge/shapes.h"

namespace surge::render {

/// The window (metre) around where the water is in any frame: across the box's walls, from
/// below the floor to a little above the highest water, never outside the walls' extent
/// (escaped particles do not stretch it), plus a particle radius on each side. Without
/// walls, the water's extent; without particles, a unit box at the origin. Non-finite
/// particles are ignored.
Aabb stripView(const std::vector<ParticleSnapshot>& frames, double radius);

/// `view` with its left part cut off so that it is at most `maxAspect` times as wide as tall
/// (a long box whose water starts on the left and runs right keeps the front and the wall
/// it runs into); unchanged if it is narrow enough.
Aabb keepRightEnd(Aabb view, double maxAspect);

/// The top of the speed scale (m/s): the fastest water particle in any frame, rounded up to
/// a round step (roundLength of a quarter of it); 1 if all water is still.
double stripSpeedTop(const std::vector<ParticleSnapshot>& frames);

}  // namespace surge::render
