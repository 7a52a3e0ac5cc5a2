#pragma once
// Stroking of an edge or chain: the unfilled half of fillShape.

#include <cstddef>
#include <vector>

#include "surge/math.h"
#include "surge/shapes.h"

namespace surge::detail {

/// Appends the stroke points of a validated edge or chain placed by `xf` (see fillShape),
/// unless there would be more than maxPoints: then returns false, `out` untouched.
/// @throws Error(kInvalidArgument) before touching `out` if a transformed vertex leaves
///         the float range.
bool strokeShape(const Shape& shape, const Transform& xf, float stride, std::size_t maxPoints, std::vector<Vec2>& out);


}  // namespace surge::detail
