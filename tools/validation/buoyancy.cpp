#include "buoyancy.h"

#include <box2d/b2_circle_shape.h>
#include <box2d/b2_fixture.h>
#include <box2d/b2_polygon_shape.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <numbers>
#include <vector>

namespace surge::validation {

double waterLevel(const ParticleSystem& particles, double lo, double hi, double stride) {
  if (!(hi >= lo) || !std::isfinite(hi - lo) || !(stride > 0.0) || !std::isfinite(stride))
    throw std::invalid_argument("waterLevel: needs finite lo <= hi and stride > 0");
  std::vector<float> heights;
  const auto x = particles.positionX(), y = particles.positionY();
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i] >= lo && x[i] <= hi && std::isfinite(y[i])) heights.push_back(y[i]);
  const std::size_t row = std::max<std::size_t>(1, static_cast<std::size_t>((hi - lo) / stride));
  if (heights.size() < row) return std::numeric_limits<double>::quiet_NaN();
  const auto rowEnd = heights.begin() + static_cast<std::ptrdiff_t>(row);
  std::partial_sort(heights.begin(), rowEnd, heights.end(), std::greater<float>());
  double sum = 0.0;
  for (auto it = heights.begin(); it != rowEnd; ++it) sum += *it;
  return sum / static_cast<double>(row) + 0.5 * stride;
}

double submergedFraction(const b2Body& body, double level) {
  const b2Fixture* fixture = body.GetFixtureList();
  if (fixture == nullptr || std::isnan(level)) return std::numeric_limits<double>::quiet_NaN();
  const b2Shape* shape = fixture->GetShape();
  if (shape->GetType() == b2Shape::e_circle) {
    const auto* circle = static_cast<const b2CircleShape*>(shape);
    const double r = circle->m_radius;
    if (!(r > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    const double h = std::clamp(level - body.GetWorldPoint(circle->m_p).y, -r, r);  // Line above the centre.
    const double segmentAbove = r * r * std::acos(h / r) - h * std::sqrt(r * r - h * h);
    return 1.0 - segmentAbove / (std::numbers::pi * r * r);
  }
  if (shape->GetType() != b2Shape::e_polygon) return std::numeric_limits<double>::quiet_NaN();
  // The polygon clipped to the half-plane below the line (Sutherland-Hodgman), in doubles.
  const auto* polygon = static_cast<const b2PolygonShape*>(shape);
  struct Point {
    double x, y;
  };
  std::vector<Point> corners, below;
  for (int k = 0; k < polygon->m_count; ++k) {
    const b2Vec2 p = body.GetWorldPoint(polygon->m_vertices[k]);
    corners.push_back({p.x, p.y});
  }
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Point a = corners[i], b = corners[(i + 1) % corners.size()];
    const bool aBelow = a.y <= level, bBelow = b.y <= level;
    if (aBelow) below.push_back(a);
    if (aBelow != bBelow) {
      const double t = (level - a.y) / (b.y - a.y);
      below.push_back({a.x + t * (b.x - a.x), level});
    }
  }
  const auto area = [](const std::vector<Point>& p) {
    double twice = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) twice += p[i].x * p[(i + 1) % p.size()].y - p[(i + 1) % p.size()].x * p[i].y;
    return 0.5 * std::abs(twice);
  };
  const double whole = area(corners);
  return whole > 0.0 ? area(below) / whole : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace surge::validation
