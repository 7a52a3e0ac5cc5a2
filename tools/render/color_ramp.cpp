#include "color_ramp.h"

#include <array>
#include <cmath>
#include <cstddef>

namespace surge::render {
namespace {

/// Equally spaced stops from 0 to 1; the ramp interpolates linearly between them.
constexpr std::array<Rgba, 5> kStops = {{
    {25, 35, 110, 255},
    {30, 100, 200, 255},
    {40, 185, 190, 255},
    {245, 200, 50, 255},
    {215, 45, 35, 255},
}};

std::uint8_t mix(std::uint8_t a, std::uint8_t b, double t) {
  return static_cast<std::uint8_t>(std::lround(a + (double(b) - a) * t));
}

}  // namespace

Rgba rampColor(double fraction) {
  if (!(fraction > 0.0)) return kStops.front();
  if (fraction >= 1.0) return kStops.back();
  const double position = fraction * (kStops.size() - 1);
  const auto k = static_cast<std::size_t>(position);
  const double t = position - k;
  const Rgba a = kStops[k], b = kStops[k + 1];
  return {mix(a.r, b.r, t), mix(a.g, b.g, t), mix(a.b, b.b, t), 255};
}

}  // namespace surge::render
