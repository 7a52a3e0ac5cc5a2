// SHAPEs of a scene file: reading them, and building particle-group shapes (surge::Shape),
// Box2D fixture shapes and the bodies. The Debian libbox2d keeps its asserts: everything Box2D would
// assert on (too few or too close vertices, zero area) is refused here first.
#include <box2d/b2_chain_shape.h>
#include <box2d/b2_circle_shape.h>
#include <box2d/b2_edge_shape.h>
#include <box2d/b2_polygon_shape.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>

#include "scene_file.h"
#include "scene_reader.h"
#include "surge/error.h"

namespace surge::scenes::detail {
namespace {

std::vector<Vec2> readVertices(const Context& ctx, const ObjectReader& shape, std::size_t minCount) {
  const std::string path = shape.path("vertices");
  const Json& json = requireArray(ctx, shape.require("vertices"), path);
  if (json.size() < minCount)
    ctx.fail(path, "must have at least " + std::to_string(minCount) + " vertices, not " + std::to_string(json.size()));
  std::vector<Vec2> vertices;
  for (std::size_t i = 0; i < json.size(); ++i) vertices.push_back(readVec2(ctx, json[i], element(path, i)));
  return vertices;
}

float requiredFloat(const Context& ctx, const ObjectReader& shape, std::string_view key, Sign sign) {
  const float value = readFloat(ctx, shape.require(key), shape.path(key));
  checkSign(ctx, value, shape.path(key), sign);
  return value;
}

double distanceSquared(Vec2 a, Vec2 b) {
  const double dx = double{a.x} - b.x, dy = double{a.y} - b.y;
  return dx * dx + dy * dy;
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

const std::string kSlop = "b2_linearSlop (" + number(b2_linearSlop) + " m)";

// Box2D asserts (b2ChainShape::CreateLoop / CreateChain) that consecutive chain vertices are
// more than b2_linearSlop apart; edges are held to the same rule.
void checkSegments(const Context& ctx, const ShapeSpec& spec, bool closing) {
  const std::string path = member(spec.path, "vertices");
  const std::size_t n = spec.vertices.size();
  for (std::size_t i = 1; i < n; ++i) {
    if (!(distanceSquared(spec.vertices[i - 1], spec.vertices[i]) > double{b2_linearSlop} * b2_linearSlop))
      ctx.fail(element(path, i), "is not more than " + kSlop + " from vertices[" + std::to_string(i - 1) + "]");
  }
  if (closing && !(distanceSquared(spec.vertices[n - 1], spec.vertices[0]) > double{b2_linearSlop} * b2_linearSlop))
    ctx.fail(element(path, n - 1), "is not more than " + kSlop + " from vertices[0] (closing the loop)");
}

// b2PolygonShape::Set welds vertices closer than b2_linearSlop / 2 and asserts on fewer
// than 3 left, on a degenerate hull and on an area <= FLT_EPSILON (also in ComputeMass).
void checkBox2DPolygon(const Context& ctx, const ShapeSpec& spec) {
  const std::string path = member(spec.path, "vertices");
  const std::size_t n = spec.vertices.size();
  if (n > b2_maxPolygonVertices)
    ctx.fail(path, "a body polygon has at most " + std::to_string(b2_maxPolygonVertices) +
                       " vertices (b2_maxPolygonVertices), not " + std::to_string(n));
  try {
    (void)Shape::polygon(spec.vertices);  // Convex, not self-intersecting, not collinear.
  } catch (const Error& e) {
    ctx.fail(spec.path, e.what());
  }
  for (std::size_t j = 1; j < n; ++j)
    for (std::size_t i = 0; i < j; ++i)
      if (distanceSquared(spec.vertices[i], spec.vertices[j]) < double{b2_linearSlop} * b2_linearSlop)
        ctx.fail(element(path, j), "is closer than " + kSlop + " to vertices[" + std::to_string(i) + "]");
  double twiceArea = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double ax = double{spec.vertices[i].x} - spec.vertices[0].x;
    const double ay = double{spec.vertices[i].y} - spec.vertices[0].y;
    const double bx = double{spec.vertices[i + 1].x} - spec.vertices[0].x;
    const double by = double{spec.vertices[i + 1].y} - spec.vertices[0].y;
    twiceArea += ax * by - ay * bx;
  }
  const double minArea = double{b2_linearSlop} * b2_linearSlop;
  if (std::abs(0.5 * twiceArea) < minArea)
    ctx.fail(spec.path, "area " + number(std::abs(0.5 * twiceArea)) + " m^2 is too small for Box2D (at least " +
                            "b2_linearSlop^2 = " + number(minArea) + " m^2)");
}

b2Vec2 b2(Vec2 v) { return {v.x, v.y}; }

// A number or an expression of t (a number is kept exactly: %.17g round-trips a double).
// Resolved: an expression that uses t as it is, any other as its value.
TimeExpression readTimeExpression(const Context& ctx, const Json& json, const std::string& path) {
  std::string text;
  if (json.is_number()) {
    char digits[32];
    std::snprintf(digits, sizeof digits, "%.17g", readNumber(ctx, json, path));
    text = digits;
  } else if (json.is_string()) {
    text = json.get<std::string>();
  } else {
    ctx.fail(path, "must be a number or an expression string, not " + typeName(json));
  }
  try {
    TimeExpression expression(text, ctx.expressions.values());
    if (json.is_string()) ctx.record(path, expression.usesTime() ? Json(text) : resolvedNumber(expression(0.0)));
    return expression;
  } catch (const std::runtime_error& e) {
    ctx.fail(path, "bad expression \"" + text + "\": " + e.what());
  }
}

// A body's "motion" (the body is known to be kinematic); checked at t = 0.
BodyMotion readMotion(const Context& ctx, const Json& json, const std::string& path) {
  const ObjectReader m(ctx, json, path, {"linearVelocity", "angularVelocity"});
  if (ctx.expressions.values().count("t") != 0)
    ctx.fail(path, "\"t\" is the time in motion expressions: the scene must not define a parameter or derived "
                   "name \"t\"");
  BodyMotion motion;
  motion.where = ctx.source() + ": " + path;
  if (const Json* linear = m.find("linearVelocity")) {
    const std::string lpath = m.path("linearVelocity");
    if (!linear->is_array()) ctx.fail(lpath, "must be an array [x, y], not " + typeName(*linear));
    if (linear->size() != 2) ctx.fail(lpath, "must have 2 elements [x, y], not " + std::to_string(linear->size()));
    motion.linearX = readTimeExpression(ctx, (*linear)[0], element(lpath, 0));
    motion.linearY = readTimeExpression(ctx, (*linear)[1], element(lpath, 1));
  }
  if (const Json* angular = m.find("angularVelocity"))
    motion.angular = readTimeExpression(ctx, *angular, m.path("angularVelocity"));
  (void)evaluateMotion(motion, 0.0);  // Beyond the float range at t = 0: a SceneError at the field.
  return motion;
}

}  // namespace

ShapeSpec readShape(const Context& ctx, const Json& json, const std::string& path) {
  if (!json.is_object()) ctx.fail(path, "must be an object, not " + typeName(json));
  const auto typeField = json.find("type");
  if (typeField == json.end()) ctx.fail(member(path, "type"), "missing required field");
  const std::string type = readString(ctx, *typeField, member(path, "type"));

  ShapeSpec spec;
  spec.path = path;
  if (type == "box") {
    const ObjectReader shape(ctx, json, path, {"type", "halfWidth", "halfHeight", "center", "angle"});
    spec.type = ShapeSpec::Type::kBox;
    spec.halfWidth = requiredFloat(ctx, shape, "halfWidth", Sign::kPositive);
    spec.halfHeight = requiredFloat(ctx, shape, "halfHeight", Sign::kPositive);
    spec.center = shape.getVec2("center", {});
    spec.angle = shape.getFloat("angle", 0.0f);
  } else if (type == "circle") {
    const ObjectReader shape(ctx, json, path, {"type", "radius", "center"});
    spec.type = ShapeSpec::Type::kCircle;
    spec.radius = requiredFloat(ctx, shape, "radius", Sign::kPositive);
    spec.center = shape.getVec2("center", {});
  } else if (type == "polygon") {
    const ObjectReader shape(ctx, json, path, {"type", "vertices"});
    spec.type = ShapeSpec::Type::kPolygon;
    spec.vertices = readVertices(ctx, shape, 3);
  } else if (type == "edge") {
    const ObjectReader shape(ctx, json, path, {"type", "vertices"});
    spec.type = ShapeSpec::Type::kEdge;
    spec.vertices = readVertices(ctx, shape, 2);
    if (spec.vertices.size() != 2)
      ctx.fail(shape.path("vertices"), "an edge has exactly 2 vertices, not " + std::to_string(spec.vertices.size()));
  } else if (type == "chain") {
    const ObjectReader shape(ctx, json, path, {"type", "vertices", "loop"});
    spec.type = ShapeSpec::Type::kChain;
    spec.loop = shape.getBool("loop", false);
    spec.vertices = readVertices(ctx, shape, spec.loop ? 3 : 2);
    shape.orderRecorded();  // "loop" was read first.
  } else {
    ctx.fail(member(path, "type"), "unknown shape type \"" + type + "\" (valid: box, circle, polygon, edge, chain)");
  }
  return spec;
}

Shape toParticleShape(const Context& ctx, const ShapeSpec& spec) {
  try {
    switch (spec.type) {
      case ShapeSpec::Type::kBox:
        return Shape::box(spec.halfWidth, spec.halfHeight, spec.center, spec.angle);
      case ShapeSpec::Type::kCircle:
        return Shape::circle(spec.center, spec.radius);
      case ShapeSpec::Type::kPolygon:
        return Shape::polygon(spec.vertices);
      case ShapeSpec::Type::kEdge:
        return Shape::edge(spec.vertices[0], spec.vertices[1]);
      case ShapeSpec::Type::kChain:
        return Shape::chain(spec.vertices, spec.loop);
    }
  } catch (const Error& e) {
    ctx.fail(spec.path, e.what());
  }
  ctx.fail(spec.path, "unknown shape type");
}

void createFixture(const Context& ctx, b2Body& body, const ShapeSpec& spec, b2FixtureDef fixture) {
  b2PolygonShape polygon;
  b2CircleShape circle;
  b2EdgeShape edge;
  b2ChainShape chain;
  switch (spec.type) {
    case ShapeSpec::Type::kBox:
      if (2.0f * std::min(spec.halfWidth, spec.halfHeight) < b2_linearSlop)
        ctx.fail(spec.path, "box too small for Box2D: its sides must be at least " + kSlop);
      polygon.SetAsBox(spec.halfWidth, spec.halfHeight, b2(spec.center), spec.angle);
      fixture.shape = &polygon;
      break;
    case ShapeSpec::Type::kCircle:
      circle.m_p = b2(spec.center);
      circle.m_radius = spec.radius;
      fixture.shape = &circle;
      break;
    case ShapeSpec::Type::kPolygon: {
      checkBox2DPolygon(ctx, spec);
      b2Vec2 vertices[b2_maxPolygonVertices];
      for (std::size_t i = 0; i < spec.vertices.size(); ++i) vertices[i] = b2(spec.vertices[i]);
      polygon.Set(vertices, static_cast<int32>(spec.vertices.size()));
      fixture.shape = &polygon;
      break;
    }
    case ShapeSpec::Type::kEdge:
      checkSegments(ctx, spec, false);
      edge.SetTwoSided(b2(spec.vertices[0]), b2(spec.vertices[1]));
      fixture.shape = &edge;
      break;
    case ShapeSpec::Type::kChain: {
      checkSegments(ctx, spec, spec.loop);
      std::vector<b2Vec2> vertices;
      for (Vec2 v : spec.vertices) vertices.push_back(b2(v));
      const auto n = static_cast<int32>(vertices.size());
      if (spec.loop) {
        chain.CreateLoop(vertices.data(), n);
      } else {
        // Ghost vertices continue the end segments straight on.
        const b2Vec2 prev = 2.0f * vertices[0] - vertices[1];
        const b2Vec2 next = 2.0f * vertices[n - 1] - vertices[n - 2];
        chain.CreateChain(vertices.data(), n, prev, next);
      }
      fixture.shape = &chain;
      break;
    }
  }
  body.CreateFixture(&fixture);
}

std::vector<BodyMotion> createBodies(const Context& ctx, const ObjectReader& top, b2World& world) {
  std::vector<BodyMotion> motions;
  const Json* bodies = &top.getArray("bodies");
  for (std::size_t i = 0; i < bodies->size(); ++i) {
    const std::string path = element("bodies", i);
    const ObjectReader b(ctx, (*bodies)[i], path,
                         {"type", "position", "angle", "linearVelocity", "angularVelocity", "fixedRotation", "bullet",
                          "fixtures", "motion"});
    b2BodyDef def;
    const std::string typeName = b.getString("type", "static");
    if (typeName == "static") {
      def.type = b2_staticBody;
    } else if (typeName == "kinematic") {
      def.type = b2_kinematicBody;
    } else if (typeName == "dynamic") {
      def.type = b2_dynamicBody;
    } else {
      ctx.fail(b.path("type"), "unknown body type \"" + typeName + "\" (valid: static, kinematic, dynamic)");
    }
    def.position = b2(b.getVec2("position", {}));
    def.angle = b.getFloat("angle", 0.0f);
    def.linearVelocity = b2(b.getVec2("linearVelocity", {}));
    def.angularVelocity = b.getFloat("angularVelocity", 0.0f);
    def.fixedRotation = b.getBool("fixedRotation", false);
    def.bullet = b.getBool("bullet", false);

    // Fields of every fixture are read before the body is created; the Box2D-specific
    // shape checks run in createFixture, before each b2Shape is built.
    struct Fixture {
      ShapeSpec shape;
      b2FixtureDef def;
    };
    std::vector<Fixture> fixtures;
    const Json& list = b.getArray("fixtures");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string fpath = element(b.path("fixtures"), k);
      const ObjectReader f(ctx, list[k], fpath, {"shape", "density", "friction", "restitution", "isSensor", "filter"});
      Fixture fixture;
      fixture.shape = readShape(ctx, f.require("shape"), f.path("shape"));
      fixture.def.density = f.getFloat("density", 0.0f, Sign::kNonNegative);
      fixture.def.friction = f.getFloat("friction", 0.2f, Sign::kNonNegative);
      fixture.def.restitution = f.getFloat("restitution", 0.0f, Sign::kNonNegative);
      fixture.def.isSensor = f.getBool("isSensor", false);
      // An absent filter reads as {}: its defaults are Box2D's b2Filter defaults.
      const Json* filter = f.find("filter");
      const ObjectReader fl(ctx, filter == nullptr ? emptyObject() : *filter, f.path("filter"),
                            {"categoryBits", "maskBits", "groupIndex"});
      fixture.def.filter.categoryBits = static_cast<std::uint16_t>(fl.getInteger("categoryBits", 1, 0, 0xFFFF));
      fixture.def.filter.maskBits = static_cast<std::uint16_t>(fl.getInteger("maskBits", 0xFFFF, 0, 0xFFFF));
      fixture.def.filter.groupIndex = static_cast<std::int16_t>(fl.getInteger("groupIndex", 0, -32768, 32767));
      fixtures.push_back(std::move(fixture));
    }
    std::optional<BodyMotion> motion;
    if (const Json* json = b.find("motion")) {
      if (def.type != b2_kinematicBody)
        ctx.fail(b.path("motion"), "only a kinematic body can have a motion (this body is " + typeName + ")");
      motion = readMotion(ctx, *json, b.path("motion"));
    }
    b2Body* body = world.CreateBody(&def);
    for (const Fixture& fixture : fixtures) createFixture(ctx, *body, fixture.shape, fixture.def);
    if (motion) {
      motion->body = body;
      motions.push_back(std::move(*motion));
    }
  }
  return motions;
}

}  // namespace surge::scenes::detail
