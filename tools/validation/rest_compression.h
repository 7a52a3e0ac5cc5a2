#pragma once
// Compression of water at rest: how far a settled layer's surface sits below the height its
// particles would fill at the initial lattice packing. LiquidFun's figure (bodies scene
// settled 10 s; bench/README.md, "LiquidFun's figures"): surface 2.98 against a lattice
// height of 4.65, compression 0.64. Physical water is incompressible: the ideal is 1.
// Shared by `surge sweep` (its rest_compression column) and the validation tests.

#include "surge/particle_system.h"

namespace surge::validation {

/// The water surface (unit: metre): the 99th percentile of the heights of the particles that
/// are not walls and have a finite y, linearly interpolated between order statistics; 0 if
/// there are none.
double surfaceHeight(const ParticleSystem& particles);

/// The height the system's non-wall particles would fill in a container `width` wide at the
/// lattice packing of pitch `stride` (unit: metre): N stride^2 / width. `stride` <= 0 means
/// the default lattice pitch, 0.75 diameter (1.5 radius). 0 if width <= 0.
double latticeHeight(const ParticleSystem& particles, double width, double stride = 0.0);

/// surfaceHeight / latticeHeight (0 if the lattice height is 0). A layer filled on the
/// lattice and not yet stepped gives 1 - stride / height, up to the rounding of the lattice
/// to the box: its top row of particle centres lies one row below the packing height.
double restCompression(const ParticleSystem& particles, double width, double stride = 0.0);

}  // namespace surge::validation
