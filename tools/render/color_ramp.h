#pragma once
/// @file color_ramp.h
/// The colour ramp of pictures coloured by a scalar (speed): deep blue at 0 through blue,
/// cyan and yellow to red at 1, so still water looks like water and the fastest parts stand
/// out against it and against grey walls.

#include "image.h"

namespace surge::render {

/// The ramp's colour at `fraction`, clamped to [0, 1]; NaN gives the colour at 0.
Rgba rampColor(double fraction);

}  // namespace surge::render
