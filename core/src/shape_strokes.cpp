// Stroking of edges and chains: evenly spaced points along each segment, each shared
// vertex once.

#include "shape_strokes.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "shape_checks.h"
#include "shape_frame.h"

namespace surge::detail {

bool strokeShape(const Shape& shape, const Transform& xf, float stride, std::size_t maxPoints, std::vector<Vec2>& out) {
  const auto& v = shape.vertices;
  const std::size_t n = v.size();
  const bool loop = shape.type == ShapeType::kChain && shape.loop;
  const std::size_t segments = loop ? n : n - 1;
  const Frame frame(xf);
  std::vector<double> wx(n), wy(n);
  for (std::size_t k = 0; k < n; ++k) {
    frame.toWorld(v[k].x, v[k].y, wx[k], wy[k]);
    if (!(std::abs(wx[k]) <= double{FLT_MAX}) || !(std::abs(wy[k]) <= double{FLT_MAX})) {
      failArg("fillShape: transformed vertex " + std::to_string(k) + " is outside the float range");
    }
  }
  // Intervals per segment: ceil(L / stride), minus a 1e-4 slack so a length that is a
  // multiple of the stride up to rounding does not get a spurious extra interval.
  std::vector<double> intervals(segments);
  double total = loop ? 0.0 : 1.0;
  for (std::size_t k = 0; k < segments; ++k) {
    const Vec2 a = v[k], b = v[(k + 1) % n];
    const double len = std::hypot(double{b.x} - a.x, double{b.y} - a.y);
    intervals[k] = std::max(1.0, std::ceil(len / stride - double{kFillToleranceFactor}));
    total += intervals[k];
  }
  if (total > static_cast<double>(maxPoints)) return false;
  out.reserve(out.size() + static_cast<std::size_t>(total));
  for (std::size_t k = 0; k < segments; ++k) {
    const std::size_t b = (k + 1) % n;
    const double dx = wx[b] - wx[k], dy = wy[b] - wy[k];
    const auto m = static_cast<std::int64_t>(intervals[k]);
    // The segment's end is the next segment's start: emit [0, m) only.
    for (std::int64_t q = 0; q < m; ++q) {
      const double t = static_cast<double>(q) / static_cast<double>(m);
      out.push_back({static_cast<float>(wx[k] + dx * t), static_cast<float>(wy[k] + dy * t)});
    }
  }
  if (!loop) out.push_back({static_cast<float>(wx[n - 1]), static_cast<float>(wy[n - 1])});
  return true;
}

}  // namespace surge::detail
