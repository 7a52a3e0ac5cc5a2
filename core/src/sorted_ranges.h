#pragma once
// Runs of the substep's sorted particles whose cells meet a box: how a stage (or a body
// coupling) finds the particles near a point without scanning them all.

#include <vector>

#include "surge/body_coupling.h"
#include "surge/math.h"

namespace surge::detail {

struct SystemState;

/// Appends the index ranges [begin, end) of the sorted particles whose grid cells meet the
/// box [lo, hi]: a superset of the particles inside it. Valid between the substep's sort and
/// its move; nothing for an empty or NaN box.
void sortedRangesInBox(const SystemState& s, Vec2 lo, Vec2 hi, std::vector<IndexRange>& out);

}  // namespace surge::detail
