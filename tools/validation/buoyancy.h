#pragma once
// Floating bodies against Archimedes: the water's level beside a body and the share of the
// body below it. Shared by `surge sweep` (its E_buoyancy column) and the buoyancy tests.

#include <box2d/b2_body.h>

#include "surge/particle_system.h"

namespace surge::validation {

/// The water's surface over x in [lo, hi] (unit: metre): the mean height of the highest row's
/// worth of particles there ((hi - lo) / stride of them), plus half a lattice pitch, since the
/// top particles' centres sit half a row below the surface. 0 with fewer particles than that.
double waterLevel(const ParticleSystem& particles, double lo, double hi, double stride);

/// Share of the area of `body`'s first fixture (a circle or a polygon) below the line
/// y = level; 0 for a body without one or of another shape.
double submergedFraction(const b2Body& body, double level);

}  // namespace surge::validation
