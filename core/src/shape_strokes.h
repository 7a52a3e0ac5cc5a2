#pragma once
// Stroking of an edge or chain: the unfilled half of fillShape.

#include <vector>

#include "surge/math.h"
#include "surge/shapes.h"

namespace surge::detail {

/// Appends the stroke points of a validated edge or chain placed by `xf` (see fillShape).
/// @throws Error(kInvalidArgument) before touching `out` if a transformed vertex leaves
///         the float range or the stroke would exceed kMaxFillPoints.
void strokeShape(const Shape& shape, const Transform& xf, float stride, std::vector<Vec2>& out);

}  // namespace surge::detail
