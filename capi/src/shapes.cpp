#include "shapes.h"

#include <box2d/b2_fixture.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "checks.h"
#include "errors.h"

namespace surge::capi {
namespace {

[[noreturn]] void refuseShape(const std::string& message) { refuse(SURGE_ERROR_INVALID_SHAPE, message); }

std::vector<Vec2> readVertices(const surge_shape& shape, const std::string& argument) {
  if (shape.vertex_count > 0 && shape.vertices == nullptr)
    refuse(SURGE_ERROR_INVALID_ARGUMENT,
           argument + ".vertices: NULL with vertex_count " + std::to_string(shape.vertex_count));
  std::vector<Vec2> vertices(shape.vertex_count);
  for (std::uint32_t k = 0; k < shape.vertex_count; ++k) {
    vertices[k] = toSurge(shape.vertices[k]);
    if (!isFinite(vertices[k]))
      refuseShape(argument + ".vertices[" + std::to_string(k) + "]: must be finite, not " +
                  describe(shape.vertices[k]));
  }
  return vertices;
}

// Non-finite shape input is a bad shape (INVALID_SHAPE), as surge::Shape's factories rule.
void requireFiniteShape(surge_vec2 v, const std::string& argument) {
  if (!std::isfinite(v.x) || !std::isfinite(v.y)) refuseShape(argument + ": must be finite, not " + describe(v));
}

const surge_shape& requireShape(const surge_shape* shape, const std::string& argument) {
  requirePointer(shape, argument.c_str());
  const long long type = rawEnum(shape->type);
  if (type < SURGE_SHAPE_CIRCLE || type > SURGE_SHAPE_CHAIN)
    refuse(SURGE_ERROR_INVALID_ARGUMENT, argument + ".type: " + std::to_string(type) + " is not a surge_shape_type");
  return *shape;
}

void requireCount(const surge_shape& shape, std::uint32_t least, const std::string& argument, const char* what) {
  if (shape.vertex_count < least)
    refuseShape(argument + ".vertex_count: " + what + " needs at least " + std::to_string(least) + " vertices, not " +
                std::to_string(shape.vertex_count));
}

// ---- Box2D fixture checks --------------------------------------------------------------

const std::string kSlop = "b2_linearSlop (0.005 m)";

// Box2D's own float expression (b2DistanceSquared), so the comparison is the one it asserts.
float box2dDistanceSquared(b2Vec2 a, b2Vec2 b) { return b2DistanceSquared(a, b); }

// Consecutive chain vertices more than b2_linearSlop apart (b2ChainShape::CreateChain and
// CreateLoop assert it); edges are held to the same rule.
void requireSegments(const std::vector<Vec2>& v, bool closing, const std::string& argument) {
  const float least = b2_linearSlop * b2_linearSlop;
  for (std::size_t i = 1; i < v.size(); ++i)
    if (!(box2dDistanceSquared({v[i - 1].x, v[i - 1].y}, {v[i].x, v[i].y}) > least))
      refuseShape(argument + ".vertices[" + std::to_string(i) + "]: is not more than " + kSlop + " from vertices[" +
                  std::to_string(i - 1) + "]");
  if (closing && !(box2dDistanceSquared({v.back().x, v.back().y}, {v[0].x, v[0].y}) > least))
    refuseShape(argument + ".vertices[" + std::to_string(v.size() - 1) + "]: is not more than " + kSlop +
                " from vertices[0] (closing the loop)");
}

// The area b2PolygonShape::ComputeMass computes and asserts > b2_epsilon on, in its own
// float operations and order (about the mean of the vertices).
float box2dMassArea(const b2PolygonShape& polygon) {
  b2Vec2 s(0.0f, 0.0f);
  for (int32 i = 0; i < polygon.m_count; ++i) s += polygon.m_vertices[i];
  s *= 1.0f / static_cast<float>(polygon.m_count);
  float area = 0.0f;
  for (int32 i = 0; i < polygon.m_count; ++i) {
    const b2Vec2 e1 = polygon.m_vertices[i] - s;
    const b2Vec2 e2 = i + 1 < polygon.m_count ? polygon.m_vertices[i + 1] - s : polygon.m_vertices[0] - s;
    area += 0.5f * b2Cross(e1, e2);
  }
  return area;
}

void requireMassArea(const b2PolygonShape& polygon, const std::string& argument) {
  if (!(box2dMassArea(polygon) > b2_epsilon))
    refuseShape(argument +
                ": its area rounds to zero in Box2D's mass computation (too thin or too far from the "
                "body origin for its size)");
}

// b2PolygonShape::Set welds vertices closer than b2_linearSlop / 2, builds the convex hull
// and asserts on fewer than 3 hull points, on a hull edge of (near) zero length and on a
// centroid area (summed about the body origin, in float) <= b2_epsilon. Vertices at least
// b2_linearSlop apart, a convex outline of area >= b2_linearSlop^2 and a bound on the
// float error of that sum rule all three out.
void requireBox2DPolygon(const std::vector<Vec2>& v, const std::string& argument) {
  const std::size_t n = v.size();
  if (n > b2_maxPolygonVertices)
    refuseShape(argument + ".vertex_count: a fixture polygon has at most " + std::to_string(b2_maxPolygonVertices) +
                " vertices (b2_maxPolygonVertices), not " + std::to_string(n));
  about(argument.c_str(), [&] { (void)Shape::polygon(v); });  // Convex, simple, not collinear.
  const float least = b2_linearSlop * b2_linearSlop;
  for (std::size_t j = 1; j < n; ++j)
    for (std::size_t i = 0; i < j; ++i)
      if (!(box2dDistanceSquared({v[i].x, v[i].y}, {v[j].x, v[j].y}) >= least))
        refuseShape(argument + ".vertices[" + std::to_string(j) + "]: is closer than " + kSlop + " to vertices[" +
                    std::to_string(i) + "]");
  double twiceArea = 0.0, largestTerm = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = v[i], b = v[(i + 1) % n];
    twiceArea += double{a.x} * b.y - double{a.y} * b.x;
    for (const Vec2& c : v)
      largestTerm = std::max(largestTerm, std::abs(double{a.x} * c.y) + std::abs(double{a.y} * c.x));
  }
  const double area = 0.5 * std::abs(twiceArea);
  if (area < double{b2_linearSlop} * b2_linearSlop)
    refuseShape(argument + ": area " + describe(static_cast<float>(area)) +
                " m^2 is too small for Box2D (at least b2_linearSlop^2 = 2.5e-05 m^2)");
  // Float summation of n cross products of magnitude <= largestTerm errs by at most
  // gamma(n + 2) * n * largestTerm (gamma(k) = k u / (1 - k u), u = 2^-24); doubled for margin.
  const double u = std::ldexp(1.0, -24), k = static_cast<double>(n + 2);
  const double bound = 2.0 * (k * u / (1.0 - k * u)) * static_cast<double>(n) * largestTerm;
  if (!(area - bound > double{b2_epsilon}))
    refuseShape(argument +
                ": too far from the body origin for its size (Box2D's centroid sum about the origin "
                "would lose its area to rounding: place the body near the polygon instead)");
}

}  // namespace

Shape toParticleShape(const surge_shape* shape, const std::string& argument) {
  const surge_shape& s = requireShape(shape, argument);
  switch (s.type) {
    case SURGE_SHAPE_CIRCLE:
      return about(argument.c_str(), [&] { return Shape::circle(toSurge(s.center), s.radius); });
    case SURGE_SHAPE_BOX:
      return about(argument.c_str(),
                   [&] { return Shape::box(s.half_width, s.half_height, toSurge(s.center), s.angle); });
    case SURGE_SHAPE_POLYGON: {
      requireCount(s, 3, argument, "a polygon");
      std::vector<Vec2> vertices = readVertices(s, argument);
      return about(argument.c_str(), [&] { return Shape::polygon(std::move(vertices)); });
    }
    case SURGE_SHAPE_EDGE: {
      if (s.vertex_count != 2)
        refuseShape(argument + ".vertex_count: an edge has exactly 2 vertices, not " + std::to_string(s.vertex_count));
      const std::vector<Vec2> vertices = readVertices(s, argument);
      return about(argument.c_str(), [&] { return Shape::edge(vertices[0], vertices[1]); });
    }
    case SURGE_SHAPE_CHAIN: {
      requireCount(s, s.loop ? 3 : 2, argument, s.loop ? "a loop chain" : "a chain");
      std::vector<Vec2> vertices = readVertices(s, argument);
      return about(argument.c_str(), [&] { return Shape::chain(std::move(vertices), s.loop); });
    }
  }
  refuse(SURGE_ERROR_INVALID_ARGUMENT, argument + ".type: not a surge_shape_type");
}

FixtureShape::FixtureShape(const surge_shape* shape, const std::string& argument) {
  const surge_shape& s = requireShape(shape, argument);
  switch (s.type) {
    case SURGE_SHAPE_CIRCLE:
      requireFiniteShape(s.center, argument + ".center");
      if (!std::isfinite(s.radius) || !(s.radius > 0.0f))
        refuseShape(argument + ".radius: must be finite and > 0, not " + describe(s.radius));
      circle_.m_p = toBox2D(s.center);
      circle_.m_radius = s.radius;
      shape_ = &circle_;
      return;
    case SURGE_SHAPE_BOX: {
      requireFiniteShape(s.center, argument + ".center");
      if (!std::isfinite(s.angle)) refuseShape(argument + ".angle: must be finite, not " + describe(s.angle));
      for (const auto& [value, name] :
           {std::pair{s.half_width, ".half_width"}, std::pair{s.half_height, ".half_height"}})
        if (!std::isfinite(value) || !(2.0f * value >= b2_linearSlop))
          refuseShape(argument + name + ": must be finite and at least half of " + kSlop + ", not " + describe(value));
      polygon_.SetAsBox(s.half_width, s.half_height, toBox2D(s.center), s.angle);
      for (int32 i = 0; i < polygon_.m_count; ++i)
        if (!std::isfinite(polygon_.m_vertices[i].x) || !std::isfinite(polygon_.m_vertices[i].y))
          refuseShape(argument + ": its corners are not finite in float");
      requireMassArea(polygon_, argument);
      shape_ = &polygon_;
      return;
    }
    case SURGE_SHAPE_POLYGON: {
      requireCount(s, 3, argument, "a polygon");
      const std::vector<Vec2> vertices = readVertices(s, argument);
      requireBox2DPolygon(vertices, argument);
      b2Vec2 points[b2_maxPolygonVertices];
      for (std::size_t i = 0; i < vertices.size(); ++i) points[i] = {vertices[i].x, vertices[i].y};
      polygon_.Set(points, static_cast<int32>(vertices.size()));
      requireMassArea(polygon_, argument);
      shape_ = &polygon_;
      return;
    }
    case SURGE_SHAPE_EDGE: {
      if (s.vertex_count != 2)
        refuseShape(argument + ".vertex_count: an edge has exactly 2 vertices, not " + std::to_string(s.vertex_count));
      const std::vector<Vec2> vertices = readVertices(s, argument);
      requireSegments(vertices, false, argument);
      edge_.SetTwoSided({vertices[0].x, vertices[0].y}, {vertices[1].x, vertices[1].y});
      shape_ = &edge_;
      return;
    }
    case SURGE_SHAPE_CHAIN: {
      requireCount(s, s.loop ? 3 : 2, argument, s.loop ? "a loop chain" : "a chain");
      if (s.vertex_count > 0x7FFFFFFFu) refuseShape(argument + ".vertex_count: too many vertices for Box2D");
      const std::vector<Vec2> vertices = readVertices(s, argument);
      requireSegments(vertices, s.loop, argument);
      std::vector<b2Vec2> points;
      points.reserve(vertices.size());
      for (Vec2 v : vertices) points.push_back({v.x, v.y});
      const auto n = static_cast<int32>(points.size());
      if (s.loop) {
        chain_.CreateLoop(points.data(), n);
      } else {
        // Ghost vertices continue the end segments straight on.
        const b2Vec2 previous = 2.0f * points[0] - points[1];
        const b2Vec2 next = 2.0f * points[n - 1] - points[n - 2];
        if (!previous.IsValid() || !next.IsValid())
          refuseShape(argument + ": its end segments cannot be continued in float (coordinates too large)");
        chain_.CreateChain(points.data(), n, previous, next);
      }
      shape_ = &chain_;
      return;
    }
  }
  refuse(SURGE_ERROR_INVALID_ARGUMENT, argument + ".type: not a surge_shape_type");
}

void requireMassResettable(const b2Body& body, const b2Shape* added, float density, const b2Fixture* removed,
                           const std::string& argument) {
  if (body.GetType() != b2_dynamicBody) return;  // ResetMassData gives them no mass.
  // b2Body::ResetMassData, in its float operations and fixture order (a new fixture is
  // prepended to the list).
  float mass = 0.0f, inertia = 0.0f;
  b2Vec2 localCenter(0.0f, 0.0f);
  const auto accumulate = [&](const b2MassData& data) {
    mass += data.mass;
    localCenter += data.mass * data.center;
    inertia += data.I;
  };
  if (added != nullptr && density != 0.0f) {
    b2MassData data;
    added->ComputeMass(&data, density);
    accumulate(data);
  }
  for (const b2Fixture* f = body.GetFixtureList(); f != nullptr; f = f->GetNext()) {
    if (f == removed || f->GetDensity() == 0.0f) continue;
    b2MassData data;
    f->GetMassData(&data);
    accumulate(data);
  }
  if (mass > 0.0f) localCenter *= 1.0f / mass;
  if (inertia > 0.0f && !body.IsFixedRotation()) {
    inertia -= mass * b2Dot(localCenter, localCenter);
    if (!(inertia > 0.0f))
      refuseShape(argument + ": the body's rotational inertia about its centre of mass would round to " +
                  describe(inertia) + " (a shape far from the body origin for its size, or masses out of range)");
  } else if (std::isnan(inertia) || std::isnan(mass)) {
    refuseShape(argument + ": the body's mass would not be finite (density times area out of range)");
  }
}

}  // namespace surge::capi
