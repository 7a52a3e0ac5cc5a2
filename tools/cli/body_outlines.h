#pragma once
/// @file body_outlines.h
/// The fixtures of a Box2D world as picture outlines (world coordinates).

#include <box2d/b2_world.h>

#include <vector>

#include "particle_picture.h"

namespace surge::cli {

/// One outline per fixture child: polygons closed, circles as 32-gons, edges and chains
/// as open polylines (a chain loop is closed).
std::vector<render::Outline> bodyOutlines(const b2World& world);

}  // namespace surge::cli
