#pragma once
// Internal to the scene loader: messages with JSON paths, expressions (muparser), typed
// readers of JSON values, and shapes (particle groups and Box2D fixtures).
//
// The resolved form (resolveScene, docs/scene-format.md) is written by these same readers:
// when the Context has a resolved document, every reader stores the value it returns at
// its JSON path there (numbers after evaluation, defaults of absent fields included), so
// the field names and defaults live in one place, the reading code.

#include <box2d/b2_body.h>
#include <box2d/b2_fixture.h>
#include <box2d/b2_world.h>

#include <cstdint>
#include <initializer_list>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "motion.h"
#include "surge/math.h"
#include "surge/particle_defs.h"
#include "surge/shapes.h"

namespace mu {
class Parser;
}

namespace surge::scenes::detail {

using Json = nlohmann::ordered_json;

/// "a.b" from path "a" and key "b" ("b" at the top level).
std::string member(const std::string& path, std::string_view key);
/// "a[3]" from path "a" and index 3.
std::string element(const std::string& path, std::size_t index);

/// Named values and expressions over them (muparser syntax).
class Expressions {
 public:
  Expressions();
  ~Expressions();
  Expressions(const Expressions&) = delete;
  Expressions& operator=(const Expressions&) = delete;

  /// Why `name` cannot be defined ("" if it can): not an identifier, a built-in function or
  /// constant, or already defined.
  std::string nameProblem(const std::string& name) const;
  void define(const std::string& name, double value);
  /// The value of `expression`; throws std::runtime_error with the problem (muparser's
  /// message, an assignment, several results, a non-finite result unless `requireFinite`
  /// is false).
  double evaluate(const std::string& expression, bool requireFinite = true) const;
  /// Whether `expression` (a valid one) uses the name `name`.
  bool uses(const std::string& expression, const std::string& name) const;
  const std::map<std::string, double>& values() const { return values_; }

 private:
  std::unique_ptr<mu::Parser> parser_;
  std::map<std::string, double> values_;  // Node-stable: the parser holds pointers into it.
};

/// Where messages come from, the expressions of the file, and (when resolving) the
/// resolved document the readers write into.
class Context {
 public:
  /// `resolved`: the document that record() writes into (nullptr: a plain load). It is
  /// output, not state of the reading: record() writes it through a const Context.
  explicit Context(std::string source, Json* resolved = nullptr) : source_(std::move(source)), resolved_(resolved) {}
  /// Throws SceneError "SOURCE: PATH: problem" ("SOURCE: problem" for an empty path).
  [[noreturn]] void fail(const std::string& path, const std::string& problem) const;
  const std::string& source() const { return source_; }
  Expressions expressions;

  /// When resolving: stores `value` at `path` ("a.b[2].c"; "" is the top level) of the
  /// resolved document, creating the objects and arrays on the way. Otherwise nothing.
  void record(const std::string& path, Json value) const;
  /// When resolving: makes the node at `path` an empty object or array if nothing is there
  /// yet (so an empty one is written out too, in the order it was read). Otherwise nothing.
  void recordObject(const std::string& path) const;
  void recordArray(const std::string& path) const;
  /// When resolving: puts the members of the object at `path` in the order of `keys`.
  void orderRecorded(const std::string& path, const std::vector<std::string_view>& keys) const;

 private:
  Json* node(const std::string& path) const;  // nullptr unless resolving.
  std::string source_;
  Json* resolved_ = nullptr;
};

/// The JSON number written to the resolved form for a value read as a double: an integer
/// when it is one (below 2^53, not -0), else the double (nlohmann writes a text that reads
/// back to the same bits).
Json resolvedNumber(double value);
/// The same for a value read as a float: the decimal of fewest significant digits that
/// reads back (as a double, then narrowed, as the loader does) to exactly `value`. (For a
/// few very large or small values nlohmann's text of that double is longer, still exact.)
Json resolvedFloat(float value);

/// "an object", "a string", ... for messages.
std::string typeName(const Json& json);

// Typed readers: each throws a SceneError at `path` for a wrong type or range, and records
// the value it returns at `path` when resolving.
/// A JSON number or an expression string; finite.
double readNumber(const Context& ctx, const Json& json, const std::string& path);
/// readNumber, representable as a finite float.
float readFloat(const Context& ctx, const Json& json, const std::string& path);
/// readNumber, integral and within [lo, hi].
std::int64_t readInteger(const Context& ctx, const Json& json, const std::string& path, std::int64_t lo,
                         std::int64_t hi);
bool readBool(const Context& ctx, const Json& json, const std::string& path);
std::string readString(const Context& ctx, const Json& json, const std::string& path);
/// [x, y] of numbers.
Vec2 readVec2(const Context& ctx, const Json& json, const std::string& path);
/// [r, g, b, a], integers in [0, 255].
Color readColor(const Context& ctx, const Json& json, const std::string& path);
/// Checks that `json` is an array (records an empty array, filled by the element readers).
const Json& requireArray(const Context& ctx, const Json& json, const std::string& path);

/// A flag name and its bit.
using FlagTable = std::vector<std::pair<std::string_view, std::uint32_t>>;
const FlagTable& particleFlagTable();
const FlagTable& groupFlagTable();
/// An array of names from `table`; returns the OR of their bits (records the names).
std::uint32_t readFlags(const Context& ctx, const Json& json, const std::string& path, const FlagTable& table,
                        std::string_view what);

enum class Sign { kAny, kPositive, kNonNegative };
/// Fails at `path` unless `value` has the sign.
void checkSign(const Context& ctx, double value, const std::string& path, Sign sign);

/// One JSON object of the file, checked on construction to be an object with no field
/// outside `fields` (recorded as an object when resolving). The get* readers of optional
/// fields record the default they return for an absent field.
class ObjectReader {
 public:
  ObjectReader(const Context& ctx, const Json& json, std::string path, std::initializer_list<std::string_view> fields);

  const Json* find(std::string_view key) const;
  /// Fails "PATH.key: missing required field" when absent.
  const Json& require(std::string_view key) const;
  std::string path(std::string_view key) const { return member(path_, key); }
  const std::string& path() const { return path_; }
  const Context& context() const { return ctx_; }

  // Optional fields with their defaults.
  float getFloat(std::string_view key, float fallback, Sign sign = Sign::kAny) const;
  double getDouble(std::string_view key, double fallback, Sign sign = Sign::kAny) const;
  std::int64_t getInteger(std::string_view key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) const;
  bool getBool(std::string_view key, bool fallback) const;
  std::string getString(std::string_view key, const std::string& fallback) const;
  Vec2 getVec2(std::string_view key, Vec2 fallback) const;
  Color getColor(std::string_view key, Color fallback) const;
  std::uint32_t getFlags(std::string_view key, const FlagTable& table, std::string_view what) const;
  /// An optional array (default empty), checked to be an array.
  const Json& getArray(std::string_view key) const;

  /// When resolving: orders the recorded members as `fields` lists them (they are recorded
  /// in the order they are read).
  void orderRecorded() const { ctx_.orderRecorded(path_, fields_); }

 private:
  const Context& ctx_;
  const Json& json_;
  std::string path_;
  std::vector<std::string_view> fields_;
};

/// An empty JSON object, for absent optional sections.
const Json& emptyObject();
/// An empty JSON array, for absent optional lists.
const Json& emptyArray();

/// A SHAPE of the file (same schema for particle groups and body fixtures).
struct ShapeSpec {
  enum class Type { kBox, kCircle, kPolygon, kEdge, kChain };
  Type type = Type::kBox;
  std::string path;  // Of the shape object, for messages.
  float halfWidth = 0, halfHeight = 0, angle = 0, radius = 0;
  Vec2 center;
  std::vector<Vec2> vertices;
  bool loop = false;
};

/// Reads and checks a SHAPE (field types, counts, positive sizes).
ShapeSpec readShape(const Context& ctx, const Json& json, const std::string& path);
/// The surge::Shape of a particle group; surge::Error becomes a SceneError at the shape.
Shape toParticleShape(const Context& ctx, const ShapeSpec& spec);
/// Checks `spec` against what Box2D asserts on, then creates the fixture on `body`.
void createFixture(const Context& ctx, b2Body& body, const ShapeSpec& spec, b2FixtureDef fixture);

/// Creates the top level's "bodies" (with their fixtures) in `world`; returns the motions
/// of the kinematic bodies that have one, in body order.
std::vector<BodyMotion> createBodies(const Context& ctx, const ObjectReader& top, b2World& world);

}  // namespace surge::scenes::detail
