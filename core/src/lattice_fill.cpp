// Filling of circles and polygons with the world-aligned lattice, and fillShape, which
// fills a filled shape and strokes an edge or chain (shape_strokes.cpp).

#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "shape_checks.h"
#include "shape_fill.h"
#include "shape_region.h"
#include "shape_strokes.h"
#include "surge/shapes.h"

namespace surge {
namespace {

using detail::failArg;
using detail::fmt;
using detail::Region;

// Lattice coordinate i * stride, rounded once to float (as emitted), back in double.
// NaN if it does not fit in a float (contains() then rejects it).
double latticeCoord(std::int64_t i, double stride) {
  const double d = static_cast<double>(i) * stride;
  if (std::abs(d) > double{FLT_MAX}) return NAN;
  return static_cast<float>(d);
}

std::int64_t latticeIndex(double v, const char* axis) {
  if (!(std::abs(v) <= kMaxLatticeIndex)) {
    failArg(std::string("fillShape: lattice index along ") + axis + " would be " + fmt(v) + ", beyond +-" +
            fmt(kMaxLatticeIndex) + " (shape too far from the origin for this stride)");
  }
  return static_cast<std::int64_t>(v);
}

// Fills out unless the region has more than maxPoints lattice points; returns false then,
// `out` untouched.
bool fillRegion(const Shape& shape, const Transform& xf, float stride, std::size_t maxPoints, std::vector<Vec2>& out) {
  const double s = stride;
  const Region region(shape, xf, fillTolerance(stride));
  double minX, maxX, minY, maxY;
  region.worldBounds(minX, maxX, minY, maxY);
  // One step of slack each side: the exact decision is contains(), not these bounds.
  const std::int64_t iMin = latticeIndex(std::ceil(minX / s), "x") - 1;
  const std::int64_t iMax = latticeIndex(std::floor(maxX / s), "x") + 1;
  const std::int64_t jMin = latticeIndex(std::ceil(minY / s), "y") - 1;
  const std::int64_t jMax = latticeIndex(std::floor(maxY / s), "y") + 1;

  auto clampIndex = [&](double v) {
    if (!(v > static_cast<double>(iMin))) return iMin;  // also NaN
    if (v > static_cast<double>(iMax)) return iMax;
    return static_cast<std::int64_t>(v);
  };
  // Inclusive index range [lo, hi] of row j: analytic interval, then the ends are settled
  // by contains() so the result is exactly {i : contains(i * s, y)}.
  auto rowRange = [&](double y, std::int64_t& lo, std::int64_t& hi) {
    double xLo, xHi;
    region.rowInterval(y, xLo, xHi);
    lo = clampIndex(std::ceil(xLo / s));
    hi = clampIndex(std::floor(xHi / s));
    auto in = [&](std::int64_t i) { return region.contains(latticeCoord(i, s), y); };
    while (lo > iMin && in(lo - 1)) --lo;
    while (lo <= hi && !in(lo)) ++lo;
    while (hi < iMax && in(hi + 1)) ++hi;
    while (hi >= lo && !in(hi)) --hi;
  };

  // Pass 1: count (and refuse absurd outputs) before touching `out`.
  std::size_t count = 0;
  for (std::int64_t j = jMin; j <= jMax; ++j) {
    const double y = latticeCoord(j, s);
    if (std::isnan(y)) continue;
    std::int64_t lo, hi;
    rowRange(y, lo, hi);
    if (hi >= lo) count += static_cast<std::size_t>(hi - lo + 1);
    if (count > maxPoints) return false;
  }
  // Pass 2: emit, row-major (j ascending, then i ascending).
  out.reserve(out.size() + count);
  for (std::int64_t j = jMin; j <= jMax; ++j) {
    const double y = latticeCoord(j, s);
    if (std::isnan(y)) continue;
    std::int64_t lo, hi;
    rowRange(y, lo, hi);
    for (std::int64_t i = lo; i <= hi; ++i) {
      out.push_back({static_cast<float>(latticeCoord(i, s)), static_cast<float>(y)});
    }
  }
  return true;
}

}  // namespace

float fillTolerance(float stride) { return kFillToleranceFactor * stride; }

namespace detail {

bool fillShapeAtMost(const Shape& shape, const Transform& xf, float stride, std::size_t maxPoints,
                     std::vector<Vec2>& out) {
  checkStride(stride);
  checkTransform(xf);
  validateShape(shape);
  return isFilled(shape) ? fillRegion(shape, xf, stride, maxPoints, out) : strokeShape(shape, xf, stride, maxPoints, out);
}

}  // namespace detail

void fillShape(const Shape& shape, const Transform& xf, float stride, std::vector<Vec2>& out) {
  if (!detail::fillShapeAtMost(shape, xf, stride, kMaxFillPoints, out)) {
    failArg("fillShape: more than " + std::to_string(kMaxFillPoints) + (isFilled(shape) ? " lattice" : " stroke") +
            " points (stride " + fmt(stride) + " is too small for this shape)");
  }
}

}  // namespace surge
