#include "strip_view.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "annotations.h"

namespace surge::render {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

struct Bounds {
  Aabb box{{kInf, kInf}, {-kInf, -kInf}};
  bool empty() const { return box.lower.x > box.upper.x; }
  void add(float x, float y) {
    box.lower = {std::min(box.lower.x, x), std::min(box.lower.y, y)};
    box.upper = {std::max(box.upper.x, x), std::max(box.upper.y, y)};
  }
};

/// Part of the water above the highest water left empty, so the surface does not touch the
/// panel's top edge.
constexpr float kHeadroom = 0.08f;

}  // namespace

Aabb stripView(const std::vector<ParticleSnapshot>& frames, double radius) {
  Bounds walls, water;
  for (const ParticleSnapshot& f : frames)
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (!std::isfinite(f.x[i]) || !std::isfinite(f.y[i])) continue;
      (f.wall[i] ? walls : water).add(f.x[i], f.y[i]);
    }
  Aabb view;
  if (walls.empty() && water.empty()) return {{-0.5f, -0.5f}, {0.5f, 0.5f}};
  if (walls.empty()) {
    view = water.box;
  } else if (water.empty()) {
    view = walls.box;
  } else {
    const Aabb& w = walls.box;
    const float waterBottom = std::clamp(water.box.lower.y, w.lower.y, w.upper.y);
    const float waterTop = std::clamp(water.box.upper.y, w.lower.y, w.upper.y);
    view.lower = {w.lower.x, std::min(w.lower.y, waterBottom)};
    view.upper = {w.upper.x, std::min(w.upper.y, waterTop + kHeadroom * (waterTop - view.lower.y))};
  }
  const auto r = static_cast<float>(radius);
  return {{view.lower.x - r, view.lower.y - r}, {view.upper.x + r, view.upper.y + r}};
}

Aabb keepRightEnd(Aabb view, double maxAspect) {
  const double height = double(view.upper.y) - view.lower.y;
  if (double(view.upper.x) - view.lower.x > maxAspect * height)
    view.lower.x = static_cast<float>(view.upper.x - maxAspect * height);
  return view;
}

double stripSpeedTop(const std::vector<ParticleSnapshot>& frames) {
  double fastest = 0.0;
  for (const ParticleSnapshot& f : frames)
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (f.wall[i]) continue;
      const double speed = std::hypot(double(f.vx[i]), double(f.vy[i]));
      if (std::isfinite(speed)) fastest = std::max(fastest, speed);
    }
  if (!(fastest > 0.0)) return 1.0;
  const double step = roundLength(0.25 * fastest);
  return std::ceil(fastest / step * (1.0 - 1e-12)) * step;
}

}  // namespace surge::render
