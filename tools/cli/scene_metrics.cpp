#include "scene_metrics.h"

#include <box2d/b2_body.h>
#include <box2d/b2_fixture.h>
#include <box2d/b2_world.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "rest_compression.h"
#include "surge/box2d/shape_distance.h"

namespace surge::cli {
namespace {

double particleMass(const ParticleSystem& particles) {
  const double stride = 1.5 * static_cast<double>(particles.def().radius);  // LiquidFun: 0.75 D.
  return static_cast<double>(particles.def().density) * stride * stride;
}

bool movable(std::uint32_t flags) { return (flags & kWallParticle) == 0; }

double parameterOr(const scenes::LoadedScene& scene, const char* name, double fallback) {
  const auto found = scene.parameters.find(name);
  return found == scene.parameters.end() ? fallback : found->second;
}

// Deepest any particle with a finite state lies inside a body's circle or polygon fixture
// (m, >= 0): fixture by fixture, over the particles strictly inside its box (outside the box a
// particle is outside the shape; the box is grown by a slop so that rounding cannot leave out
// a particle barely inside), the fixtures the world's broad-phase holds (enabled bodies, no
// sensors).
double deepestBodyPenetration(const scenes::LoadedScene& scene) {
  const ParticleSystem& p = *scene.particles;
  const auto x = p.positionX(), y = p.positionY(), vx = p.velocityX(), vy = p.velocityY();
  double deepest = 0.0;
  for (const b2Body* body = scene.world->GetBodyList(); body != nullptr; body = body->GetNext()) {
    if (!body->IsEnabled()) continue;
    for (const b2Fixture* fixture = body->GetFixtureList(); fixture != nullptr; fixture = fixture->GetNext()) {
      const b2Shape::Type type = fixture->GetType();
      if (fixture->IsSensor() || (type != b2Shape::e_circle && type != b2Shape::e_polygon)) continue;
      b2AABB box;
      fixture->GetShape()->ComputeAABB(&box, body->GetTransform(), 0);
      if (!box.IsValid()) continue;  // A body blown to non-finite numbers.
      const float slop = b2_linearSlop;
      p.queryAabb(Aabb{{box.lowerBound.x - slop, box.lowerBound.y - slop}, {box.upperBound.x + slop, box.upperBound.y + slop}},
                  [&](std::uint32_t i) {
                    if (!std::isfinite(vx[i]) || !std::isfinite(vy[i])) return true;  // Counted as NaN instead.
                    const box2d::ShapeDistance d =
                        box2d::distanceToShape(*fixture->GetShape(), body->GetTransform(), 0, b2Vec2(x[i], y[i]));
                    deepest = std::max(deepest, double(-d.distance));
                    return true;
                  });
    }
  }
  return deepest;
}

}  // namespace

nlohmann::ordered_json bodyPoses(const b2World& world) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const b2Body* b = world.GetBodyList(); b != nullptr; b = b->GetNext()) {
    const char* type = b->GetType() == b2_staticBody ? "static" : b->GetType() == b2_kinematicBody ? "kinematic" : "dynamic";
    list.push_back({{"type", type},
                    {"position", {b->GetPosition().x, b->GetPosition().y}},
                    {"angle", b->GetAngle()},
                    {"linearVelocity", {b->GetLinearVelocity().x, b->GetLinearVelocity().y}},
                    {"angularVelocity", b->GetAngularVelocity()}});
  }
  return list;
}

double surfaceHeight(const ParticleSystem& particles) { return validation::surfaceHeight(particles); }

SceneHealth measureHealth(const scenes::LoadedScene& scene) {
  const ParticleSystem& p = *scene.particles;
  const double mass = particleMass(p);
  SceneHealth h;
  for (std::uint32_t i = 0; i < p.particleCount(); ++i) {
    const float x = p.positionX()[i], y = p.positionY()[i], vx = p.velocityX()[i], vy = p.velocityY()[i];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(vx) || !std::isfinite(vy)) {
      ++h.nanCount;
      continue;
    }
    if (scene.hasBounds &&
        (x < scene.boundsLower.x || y < scene.boundsLower.y || x > scene.boundsUpper.x || y > scene.boundsUpper.y))
      ++h.escaped;
    const double speedSquared = double(vx) * vx + double(vy) * vy;
    h.maxSpeed = std::max(h.maxSpeed, std::sqrt(speedSquared));
    if (movable(p.flags()[i])) h.kineticEnergy += 0.5 * mass * speedSquared;
  }
  if (scene.world->GetBodyCount() > 0) h.maxBodyPenetration = deepestBodyPenetration(scene);
  return h;
}

nlohmann::ordered_json observe(const scenes::LoadedScene& scene, const std::string& name, double initialSurface) {
  const ParticleSystem& p = *scene.particles;
  const double mass = particleMass(p);
  const std::uint32_t n = p.particleCount();
  if (name == "front") {
    // Martin & Moyce's scaling with the column width w: Z = x_front / w, T = t sqrt(2 g / w).
    double front = -1e300;
    for (std::uint32_t i = 0; i < n; ++i)
      if (movable(p.flags()[i])) front = std::max(front, double(p.positionX()[i]));
    const double w = parameterOr(scene, "w", 1.0);
    const double g = std::hypot(p.def().gravity.x, p.def().gravity.y);
    return {{"x", front}, {"Z", front / w}, {"T", p.time() * std::sqrt(2.0 * g / w)}};
  }
  if (name == "surfaceHeight") return surfaceHeight(p);
  if (name == "compression") {
    const double now = surfaceHeight(p);
    return initialSurface > 0.0 ? now / initialSurface : 0.0;
  }
  if (name == "meanContactWeight") {
    double sum = 0.0;
    std::uint32_t count = 0;
    for (std::uint32_t i = 0; i < n; ++i)
      if (movable(p.flags()[i])) sum += p.weights()[i], ++count;
    return count > 0 ? sum / count : 0.0;
  }
  if (name == "kineticEnergy") return measureHealth(scene).kineticEnergy;
  if (name == "momentum" || name == "angularMomentum" || name == "centerOfMass") {
    double px = 0.0, py = 0.0, l = 0.0, cx = 0.0, cy = 0.0, m = 0.0;
    for (std::uint32_t i = 0; i < n; ++i) {
      if (!movable(p.flags()[i])) continue;
      const double x = p.positionX()[i], y = p.positionY()[i], vx = p.velocityX()[i], vy = p.velocityY()[i];
      px += mass * vx, py += mass * vy, l += mass * (x * vy - y * vx), cx += mass * x, cy += mass * y, m += mass;
    }
    for (const b2Body* b = scene.world->GetBodyList(); b != nullptr; b = b->GetNext()) {
      if (b->GetType() != b2_dynamicBody) continue;
      const b2Vec2 c = b->GetWorldCenter(), v = b->GetLinearVelocity();
      const double bm = b->GetMass();
      const double centralInertia = b->GetInertia() - bm * b2Dot(b->GetLocalCenter(), b->GetLocalCenter());
      px += bm * v.x, py += bm * v.y;
      l += bm * (double(c.x) * v.y - double(c.y) * v.x) + centralInertia * b->GetAngularVelocity();
    }
    if (name == "momentum") return {px, py};
    if (name == "angularMomentum") return l;
    return m > 0.0 ? nlohmann::ordered_json{cx / m, cy / m} : nlohmann::ordered_json{0.0, 0.0};
  }
  if (name == "bodyPositions" || name == "submergedFraction") {
    const double surface = surfaceHeight(p);
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const b2Body* b = scene.world->GetBodyList(); b != nullptr; b = b->GetNext()) {
      if (b->GetType() != b2_dynamicBody) continue;
      if (name == "bodyPositions") {
        list.push_back({b->GetPosition().x, b->GetPosition().y, b->GetAngle()});
        continue;
      }
      // Share of the body's bounding box below the surface: the submerged fraction for an
      // upright box, an estimate for other shapes.
      float lo = 1e30f, hi = -1e30f;
      for (const b2Fixture* f = b->GetFixtureList(); f != nullptr; f = f->GetNext())
        for (int32 c = 0; c < f->GetShape()->GetChildCount(); ++c) {
          b2AABB box;  // Exact, not the broad phase's fattened one.
          f->GetShape()->ComputeAABB(&box, b->GetTransform(), c);
          lo = std::min(lo, box.lowerBound.y), hi = std::max(hi, box.upperBound.y);
        }
      list.push_back(hi > lo ? std::clamp((surface - lo) / (hi - lo), 0.0, 1.0) : 0.0);
    }
    return list;
  }
  throw std::invalid_argument("unknown observable '" + name + "'");
}

}  // namespace surge::cli
