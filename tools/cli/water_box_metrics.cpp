#include "water_box_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace surge::cli {

WaterBoxMetrics measureWaterBox(const ParticleSystem& system, const scenes::WaterBoxOptions& options) {
  constexpr float kMargin = 0.5f;
  WaterBoxMetrics m;
  const auto x = system.positionX(), y = system.positionY();
  const auto vx = system.velocityX(), vy = system.velocityY();
  const auto flags = system.flags();
  for (std::size_t i = 0; i < x.size(); ++i) {
    const bool finite = std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(vx[i]) && std::isfinite(vy[i]);
    if (!finite) ++m.nanCount;
    if (flags[i] & kWallParticle) continue;
    ++m.water;
    if (x[i] < -kMargin || x[i] > options.boxWidth + kMargin || y[i] < -kMargin) ++m.escaped;
    if (finite) m.maxSpeed = std::max(m.maxSpeed, std::hypot(vx[i], vy[i]));
  }
  return m;
}

}  // namespace surge::cli
