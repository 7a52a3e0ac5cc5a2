#pragma once
// Floating bodies against Archimedes: the water's level beside a body and the share of the
// body below it. Shared by `surge sweep` (its E_buoyancy column) and the buoyancy tests.

#include <box2d/b2_body.h>

#include "surge/particle_system.h"

namespace surge::validation {

/// The water's surface over x in [lo, hi] (unit: metre): the mean height of the highest row's
/// worth of particles there ((hi - lo) / stride of them), plus half a lattice pitch, since the
/// top particles' centres sit half a row below the surface. NaN with fewer particles than
/// that; std::invalid_argument unless lo <= hi (finite) and stride > 0.
double waterLevel(const ParticleSystem& particles, double lo, double hi, double stride);

/// Share of the area of the fixture at the head of `body`'s list (Box2D's most recently made;
/// a circle or a polygon; others are ignored) below the line y = level. NaN for a NaN level,
/// a body without fixtures, another shape, or one of no area.
double submergedFraction(const b2Body& body, double level);

}  // namespace surge::validation
