// ParticleSystem's queries: AABB, shape and ray, over the grid of query_index.h.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "query_index.h"
#include "surge/particle_system.h"
#include "system_state.h"

namespace surge {
namespace {

detail::SystemState& queryable(detail::SystemState& s, const char* what) {
  detail::requireBetweenSteps(s, what);
  return s;
}

void requireFinite(Vec2 a, Vec2 b, const char* what) {
  if (!isFinite(a) || !isFinite(b)) throw Error(ErrorCode::kInvalidArgument, std::string(what) + ": must be finite");
}

}  // namespace

Aabb ParticleSystem::computeAabb() const {
  const detail::ParticleStore& p = queryable(*state_, "computeAabb").particles;
  constexpr float inf = std::numeric_limits<float>::infinity();
  Aabb box{{inf, inf}, {-inf, -inf}};
  if (p.size() == 0) return box;
  for (std::size_t i = 0; i < p.size(); ++i) {
    box.lower.x = std::min(box.lower.x, p.positionX[i]), box.upper.x = std::max(box.upper.x, p.positionX[i]);
    box.lower.y = std::min(box.lower.y, p.positionY[i]), box.upper.y = std::max(box.upper.y, p.positionY[i]);
  }
  const float diameter = 2.0f * state_->def.radius;
  box.lower.x -= diameter, box.lower.y -= diameter, box.upper.x += diameter, box.upper.y += diameter;
  return box;
}

void ParticleSystem::queryAabb(const Aabb& box, const std::function<bool(std::uint32_t index)>& visit) const {
  detail::SystemState& s = queryable(*state_, "queryAabb");
  requireFinite(box.lower, box.upper, "queryAabb: box");
  const detail::ParticleStore& p = s.particles;
  detail::forEachInBox(detail::queryIndex(s), box.lower, box.upper, [&](std::uint32_t i) {
    const float x = p.positionX[i], y = p.positionY[i];
    if (!(box.lower.x < x && x < box.upper.x && box.lower.y < y && y < box.upper.y)) return true;
    return visit(i);
  });
}

std::vector<std::uint32_t> ParticleSystem::queryAabb(const Aabb& box) const {
  std::vector<std::uint32_t> found;
  queryAabb(box, [&](std::uint32_t i) {
    found.push_back(i);
    return true;
  });
  std::sort(found.begin(), found.end());
  return found;
}

std::vector<std::uint32_t> ParticleSystem::queryShape(const Shape& shape, const Transform& xf) const {
  detail::SystemState& s = queryable(*state_, "queryShape");
  const Aabb box = shapeAabb(shape, xf);  // Validates the shape and the transform.
  const detail::ParticleStore& p = s.particles;
  std::vector<std::uint32_t> found;
  detail::forEachInBox(detail::queryIndex(s), box.lower, box.upper, [&](std::uint32_t i) {
    if (shapeContains(shape, xf, {p.positionX[i], p.positionY[i]})) found.push_back(i);
    return true;
  });
  std::sort(found.begin(), found.end());
  return found;
}

std::vector<ParticleSystem::RayHit> ParticleSystem::rayCast(Vec2 from, Vec2 to) const {
  detail::SystemState& s = queryable(*state_, "rayCast");
  requireFinite(from, to, "rayCast: end points");
  std::vector<RayHit> hits;
  const double dx = double{to.x} - from.x, dy = double{to.y} - from.y;
  const double v2 = dx * dx + dy * dy;
  if (v2 == 0.0) return hits;
  const double reach = 2.0 * s.def.radius;  // LiquidFun's: a diameter from the centre.
  const detail::QueryIndex& q = detail::queryIndex(s);
  // Per row of cells, the columns within reach of the part of the segment in that row.
  const double cellSize = 1.0 / q.grid.inverseCellSize;
  const auto columns = [&](std::int64_t row) {
    const double yLo = static_cast<double>(row) * cellSize - reach, yHi = (static_cast<double>(row) + 1.0) * cellSize + reach;
    double t0 = 0.0, t1 = 1.0;
    if (dy != 0.0) {
      const double a = (yLo - from.y) / dy, b = (yHi - from.y) / dy;
      t0 = std::max(t0, std::min(a, b)), t1 = std::min(t1, std::max(a, b));
    } else if (from.y < yLo || from.y > yHi) {
      t1 = -1.0;
    }
    if (t0 > t1) return std::pair<std::int64_t, std::int64_t>{1, 0};
    const double x0 = from.x + t0 * dx, x1 = from.x + t1 * dx;
    return std::pair{detail::queryCell(q, std::min(x0, x1) - reach), detail::queryCell(q, std::max(x0, x1) + reach)};
  };
  const double yMin = std::min(from.y, to.y) - reach, yMax = std::max(from.y, to.y) + reach;
  const detail::ParticleStore& p = s.particles;
  detail::forEachInRows(q, detail::queryCell(q, yMin), detail::queryCell(q, yMax), columns, [&](std::uint32_t i) {
    // |from + t v - c|^2 = reach^2, the smaller root in [0, 1].
    const double px = double{from.x} - p.positionX[i], py = double{from.y} - p.positionY[i];
    const double b = px * dx + py * dy, c = px * px + py * py - reach * reach;
    const double determinant = b * b - v2 * c;
    if (determinant < 0.0) return true;
    const double t = (-b - std::sqrt(determinant)) / v2;
    if (t < 0.0 || t > 1.0) return true;
    const double nx = px + t * dx, ny = py + t * dy, length = std::hypot(nx, ny);
    RayHit hit;
    hit.index = i;
    hit.point = {static_cast<float>(from.x + t * dx), static_cast<float>(from.y + t * dy)};
    hit.normal = {static_cast<float>(nx / length), static_cast<float>(ny / length)};
    hit.fraction = static_cast<float>(t);
    hits.push_back(hit);
    return true;
  });
  std::sort(hits.begin(), hits.end(), [](const RayHit& a, const RayHit& b) {
    return a.fraction != b.fraction ? a.fraction < b.fraction : a.index < b.index;
  });
  return hits;
}

double ParticleSystem::collisionEnergy() const {
  const detail::SystemState& s = queryable(*state_, "collisionEnergy");
  const detail::ParticleStore& p = s.particles;
  double sum = 0.0;
  for (std::size_t t = 0; t < s.tiles.size(); ++t) {
    const detail::ContactBuffer& c = s.tileContacts[t];
    for (std::size_t k = 0; k < c.size(); ++k) {
      const std::uint32_t a = c.a[k], b = c.b[k];
      if (detail::isPaddingContact(a, b)) continue;
      const double vn = (double{p.velocityX[b]} - p.velocityX[a]) * c.normalX[k] +
                        (double{p.velocityY[b]} - p.velocityY[a]) * c.normalY[k];
      if (vn < 0.0) sum += vn * vn;
    }
  }
  const double stride = 0.75 * 2.0 * s.def.radius;
  return 0.5 * s.def.density * stride * stride * sum;
}

std::optional<ParticleSystem::RayHit> ParticleSystem::rayCastClosest(Vec2 from, Vec2 to) const {
  const std::vector<RayHit> hits = rayCast(from, to);
  if (hits.empty()) return std::nullopt;
  return hits.front();
}

}  // namespace surge
