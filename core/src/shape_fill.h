#pragma once
// fillShape (surge/shapes.h) with a bound on the points, for callers that refuse beyond it.

#include <cstddef>
#include <vector>

#include "surge/math.h"
#include "surge/shapes.h"

namespace surge::detail {

/// fillShape with a bound: fills `out` and returns true, or returns false without touching
/// it when the shape has more than maxPoints points (so a caller can refuse a group beyond
/// its capacity before the points exist). Throws what fillShape throws otherwise.
bool fillShapeAtMost(const Shape& shape, const Transform& xf, float stride, std::size_t maxPoints,
                     std::vector<Vec2>& out);

}  // namespace surge::detail
