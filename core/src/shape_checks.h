#pragma once
// The checks behind the Shape factories, validateShape and the fill and contains entry
// points, shared by the shape files. Each throws surge::Error with a message naming the
// problem and the offending value.

#include <string>
#include <vector>

#include "surge/math.h"
#include "surge/shapes.h"

namespace surge::detail {

/// A value for a message, with 9 significant digits (enough to tell floats apart).
std::string fmt(double v);
std::string fmt(Vec2 v);

[[noreturn]] void failShape(const std::string& message);  ///< Error(kInvalidShape).
[[noreturn]] void failArg(const std::string& message);    ///< Error(kInvalidArgument).

void checkTransform(const Transform& xf);
void checkStride(float stride);

/// Validates a polygon outline; returns +1 if counter-clockwise, -1 if clockwise.
/// `what` prefixes messages ("polygon", "box").
int checkPolygon(const std::vector<Vec2>& v, const std::string& what);
void checkCircle(const Shape& shape);
void checkEdge(const Shape& shape);
void checkChain(const Shape& shape);

}  // namespace surge::detail
