// Messages, expressions (muparser) and typed readers of JSON values.
#include <muParser.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "scene_file.h"
#include "scene_reader.h"

namespace surge::scenes::detail {
namespace {

// Longest name muparser accepts (its MaxLenIdentifier); a longer one makes DefineVar throw.
constexpr std::size_t kMaxNameLength = 100;

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

bool isIdentifier(const std::string& name) {
  if (name.empty()) return false;
  const auto letter = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  if (!letter(name[0])) return false;
  for (char c : name)
    if (!letter(c) && !(c >= '0' && c <= '9')) return false;
  return true;
}

// An '=' that is not part of ==, !=, <= or >= assigns to a variable in muparser.
bool hasAssignment(const std::string& expression) {
  for (std::size_t i = 0; i < expression.size(); ++i) {
    if (expression[i] != '=') continue;
    if (i + 1 < expression.size() && expression[i + 1] == '=') {
      ++i;  // "==".
      continue;
    }
    if (i > 0 && (expression[i - 1] == '!' || expression[i - 1] == '<' || expression[i - 1] == '>')) continue;
    return true;
  }
  return false;
}

}  // namespace

std::string member(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string element(const std::string& path, std::size_t index) { return path + "[" + std::to_string(index) + "]"; }

// ---- Expressions ----------------------------------------------------------------------

Expressions::Expressions() : parser_(std::make_unique<mu::Parser>()) {
  // muparser built with GCC defines _pi as 3.141592653589 (muParserTemplateMagic.h: a
  // shorter pi to speed up sin); use the double closest to pi.
  parser_->DefineConst("_pi", std::numbers::pi);
}
Expressions::~Expressions() = default;

std::string Expressions::nameProblem(const std::string& name) const {
  if (!isIdentifier(name))
    return "\"" + name + "\" is not a valid name (letters, digits and _, not starting with a digit)";
  if (name.size() > kMaxNameLength)
    return "a name of " + std::to_string(name.size()) + " characters is longer than " + std::to_string(kMaxNameLength) +
           ", muparser's limit";
  if (parser_->GetFunDef().count(name) != 0) return "\"" + name + "\" is the name of a built-in function";
  if (parser_->GetConst().count(name) != 0) return "\"" + name + "\" is the name of a built-in constant";
  if (values_.count(name) != 0) return "\"" + name + "\" is already defined";
  return "";
}

void Expressions::define(const std::string& name, double value) {
  auto [it, inserted] = values_.emplace(name, value);
  if (!inserted) it->second = value;
  try {
    parser_->DefineVar(name, &it->second);
  } catch (const mu::Parser::exception_type& e) {
    // muparser's exceptions are not std::exceptions: none may leave this file.
    if (inserted) values_.erase(it);
    throw std::runtime_error(e.GetMsg());
  }
}

double Expressions::evaluate(const std::string& expression, bool requireFinite) const {
  if (hasAssignment(expression)) throw std::runtime_error("assignments are not allowed");
  double value = 0.0;
  try {
    parser_->SetExpr(expression);
    value = parser_->Eval();
    if (parser_->GetNumResults() != 1)
      throw std::runtime_error("one value expected, the expression has " + std::to_string(parser_->GetNumResults()));
  } catch (const mu::Parser::exception_type& e) {
    throw std::runtime_error(e.GetMsg());
  }
  if (requireFinite && !std::isfinite(value))
    throw std::runtime_error("the value " + number(value) + " is not finite");
  return value;
}

bool Expressions::uses(const std::string& expression, const std::string& name) const {
  try {
    parser_->SetExpr(expression);
    return parser_->GetUsedVar().count(name) != 0;
  } catch (const mu::Parser::exception_type&) {
    return true;  // Not a valid expression: nothing is known about it.
  }
}

// ---- Messages -------------------------------------------------------------------------

void Context::fail(const std::string& path, const std::string& problem) const {
  std::string message = path.empty() ? source_ + ": " + problem : source_ + ": " + path + ": " + problem;
  for (char& c : message)
    if (c == '\n' || c == '\r') c = ' ';  // One line, even for keys or expressions with line breaks.
  throw SceneError(message);
}

// ---- The resolved document ------------------------------------------------------------

Json* Context::node(const std::string& path) const {
  if (resolved_ == nullptr) return nullptr;
  Json* at = resolved_;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '[') {  // "[INDEX]": an array element.
      const std::size_t close = path.find(']', i);
      const std::size_t index = std::stoul(path.substr(i + 1, close - i - 1));
      if (!at->is_array()) *at = Json::array();
      while (at->size() <= index) at->push_back(nullptr);
      at = &(*at)[index];
      i = close + 1;
    } else {  // "KEY" or ".KEY": a member (keys are field names or identifiers: no '.', no '[').
      if (path[i] == '.') ++i;
      const std::size_t end = std::min(path.find_first_of(".[", i), path.size());
      if (!at->is_object()) *at = Json::object();
      at = &(*at)[path.substr(i, end - i)];
      i = end;
    }
  }
  return at;
}

void Context::record(const std::string& path, Json value) const {
  if (Json* at = node(path)) *at = std::move(value);
}

void Context::recordObject(const std::string& path) const {
  Json* at = node(path);
  if (at != nullptr && at->is_null()) *at = Json::object();
}

void Context::recordArray(const std::string& path) const {
  Json* at = node(path);
  if (at != nullptr && at->is_null()) *at = Json::array();
}

void Context::orderRecorded(const std::string& path, const std::vector<std::string_view>& keys) const {
  Json* at = node(path);
  if (at == nullptr || !at->is_object()) return;
  Json ordered = Json::object();
  for (std::string_view key : keys) {
    const auto it = at->find(key);
    if (it != at->end()) ordered[std::string(key)] = *it;
  }
  for (const auto& item : at->items())
    if (!ordered.contains(item.key())) ordered[item.key()] = item.value();  // None expected.
  *at = std::move(ordered);
}

Json resolvedNumber(double value) {
  constexpr double kExactIntegers = 9007199254740992.0;  // 2^53.
  if (value == std::floor(value) && std::abs(value) < kExactIntegers && !(value == 0.0 && std::signbit(value)))
    return static_cast<std::int64_t>(value);
  return value;
}

Json resolvedFloat(float value) {
  // Fewest significant digits first; each candidate is checked the way the loader reads
  // it back (text -> double -> float), so the check, not a digit-count argument, is the proof.
  for (int digits = 1; digits <= std::numeric_limits<float>::max_digits10; ++digits) {
    char text[32];
    std::snprintf(text, sizeof text, "%.*g", digits, double{value});
    const double candidate = std::strtod(text, nullptr);
    if (static_cast<float>(candidate) == value && std::signbit(candidate) == std::signbit(value))
      return resolvedNumber(candidate);
  }
  return resolvedNumber(double{value});  // Exact: every float is a double.
}

std::string typeName(const Json& json) {
  switch (json.type()) {
    case Json::value_t::object:
      return "an object";
    case Json::value_t::array:
      return "an array";
    case Json::value_t::string:
      return "a string";
    case Json::value_t::boolean:
      return "a boolean";
    case Json::value_t::null:
      return "null";
    default:
      return "a number";
  }
}

// ---- Readers --------------------------------------------------------------------------

namespace {

// readNumber without recording (its callers record the value of their own type).
double numberAt(const Context& ctx, const Json& json, const std::string& path) {
  if (json.is_number()) {
    const double value = json.get<double>();
    if (!std::isfinite(value)) ctx.fail(path, "must be finite");
    return value;
  }
  if (!json.is_string()) ctx.fail(path, "must be a number or an expression string, not " + typeName(json));
  const std::string& text = json.get_ref<const std::string&>();
  try {
    return ctx.expressions.evaluate(text);
  } catch (const std::runtime_error& e) {
    ctx.fail(path, "bad expression \"" + text + "\": " + e.what());
  }
}

}  // namespace

double readNumber(const Context& ctx, const Json& json, const std::string& path) {
  const double value = numberAt(ctx, json, path);
  ctx.record(path, resolvedNumber(value));
  return value;
}

float readFloat(const Context& ctx, const Json& json, const std::string& path) {
  const double value = numberAt(ctx, json, path);
  if (std::abs(value) > static_cast<double>(std::numeric_limits<float>::max()))
    ctx.fail(path, number(value) + " is out of the float range");
  ctx.record(path, resolvedFloat(static_cast<float>(value)));
  return static_cast<float>(value);
}

std::int64_t readInteger(const Context& ctx, const Json& json, const std::string& path, std::int64_t lo,
                         std::int64_t hi) {
  const double value = numberAt(ctx, json, path);
  if (value != std::floor(value)) ctx.fail(path, "must be an integer, not " + number(value));
  if (value < static_cast<double>(lo) || value > static_cast<double>(hi))
    ctx.fail(path, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], not " + number(value));
  const auto result = static_cast<std::int64_t>(value);
  ctx.record(path, result);
  return result;
}

bool readBool(const Context& ctx, const Json& json, const std::string& path) {
  if (!json.is_boolean()) ctx.fail(path, "must be true or false, not " + typeName(json));
  ctx.record(path, json.get<bool>());
  return json.get<bool>();
}

std::string readString(const Context& ctx, const Json& json, const std::string& path) {
  if (!json.is_string()) ctx.fail(path, "must be a string, not " + typeName(json));
  ctx.record(path, json);
  return json.get<std::string>();
}

const Json& requireArray(const Context& ctx, const Json& json, const std::string& path) {
  if (!json.is_array()) ctx.fail(path, "must be an array, not " + typeName(json));
  ctx.recordArray(path);
  return json;
}

Vec2 readVec2(const Context& ctx, const Json& json, const std::string& path) {
  if (!json.is_array()) ctx.fail(path, "must be an array [x, y], not " + typeName(json));
  if (json.size() != 2) ctx.fail(path, "must have 2 elements [x, y], not " + std::to_string(json.size()));
  return {readFloat(ctx, json[0], element(path, 0)), readFloat(ctx, json[1], element(path, 1))};
}

Color readColor(const Context& ctx, const Json& json, const std::string& path) {
  if (!json.is_array()) ctx.fail(path, "must be an array [r, g, b, a], not " + typeName(json));
  if (json.size() != 4) ctx.fail(path, "must have 4 elements [r, g, b, a], not " + std::to_string(json.size()));
  std::uint8_t c[4];
  for (std::size_t i = 0; i < 4; ++i)
    c[i] = static_cast<std::uint8_t>(readInteger(ctx, json[i], element(path, i), 0, 255));
  return {c[0], c[1], c[2], c[3]};
}

const FlagTable& particleFlagTable() {
  static const FlagTable table = {
      {"water", kWaterParticle},
      {"zombie", kZombieParticle},
      {"wall", kWallParticle},
      {"spring", kSpringParticle},
      {"elastic", kElasticParticle},
      {"viscous", kViscousParticle},
      {"powder", kPowderParticle},
      {"tensile", kTensileParticle},
      {"colorMixing", kColorMixingParticle},
      {"destructionListener", kDestructionListenerParticle},
      {"barrier", kBarrierParticle},
      {"staticPressure", kStaticPressureParticle},
      {"reactive", kReactiveParticle},
      {"repulsive", kRepulsiveParticle},
      {"fixtureContactListener", kFixtureContactListenerParticle},
      {"particleContactListener", kParticleContactListenerParticle},
      {"fixtureContactFilter", kFixtureContactFilterParticle},
      {"particleContactFilter", kParticleContactFilterParticle},
  };
  return table;
}

const FlagTable& groupFlagTable() {
  static const FlagTable table = {
      {"solid", kSolidParticleGroup},
      {"rigid", kRigidParticleGroup},
      {"canBeEmpty", kParticleGroupCanBeEmpty},
  };
  return table;
}

std::uint32_t readFlags(const Context& ctx, const Json& json, const std::string& path, const FlagTable& table,
                        std::string_view what) {
  if (!json.is_array()) ctx.fail(path, "must be an array of " + std::string(what) + " names, not " + typeName(json));
  ctx.recordArray(path);
  std::uint32_t bits = 0;
  for (std::size_t i = 0; i < json.size(); ++i) {
    const std::string name = readString(ctx, json[i], element(path, i));
    bool found = false;
    for (const auto& [flagName, bit] : table) {
      if (flagName == name) {
        bits |= bit;
        found = true;
        break;
      }
    }
    if (!found) {
      std::string valid;
      for (const auto& entry : table) valid += (valid.empty() ? "" : ", ") + std::string(entry.first);
      ctx.fail(element(path, i), "unknown " + std::string(what) + " \"" + name + "\" (valid: " + valid + ")");
    }
  }
  return bits;
}

void checkSign(const Context& ctx, double value, const std::string& path, Sign sign) {
  if (sign == Sign::kPositive && !(value > 0.0)) ctx.fail(path, "must be > 0");
  if (sign == Sign::kNonNegative && !(value >= 0.0)) ctx.fail(path, "must be >= 0");
}

const Json& emptyObject() {
  static const Json empty = Json::object();
  return empty;
}

const Json& emptyArray() {
  static const Json empty = Json::array();
  return empty;
}

// ---- ObjectReader ---------------------------------------------------------------------

ObjectReader::ObjectReader(const Context& ctx, const Json& json, std::string path,
                           std::initializer_list<std::string_view> fields)
    : ctx_(ctx), json_(json), path_(std::move(path)), fields_(fields) {
  if (!json_.is_object()) ctx_.fail(path_.empty() ? "(top level)" : path_, "must be an object, not " + typeName(json_));
  for (const auto& item : json_.items()) {
    bool known = false;
    for (std::string_view field : fields) known = known || field == item.key();
    if (!known) ctx_.fail(member(path_, item.key()), "unknown field");
  }
  ctx_.recordObject(path_);
}

const Json* ObjectReader::find(std::string_view key) const {
  const auto it = json_.find(key);
  return it == json_.end() ? nullptr : &*it;
}

const Json& ObjectReader::require(std::string_view key) const {
  const Json* value = find(key);
  if (value == nullptr) ctx_.fail(path(key), "missing required field");
  return *value;
}

// An absent optional field: its default is recorded as if it had been read.

float ObjectReader::getFloat(std::string_view key, float fallback, Sign sign) const {
  const Json* value = find(key);
  if (value == nullptr) {
    ctx_.record(path(key), resolvedFloat(fallback));
    return fallback;
  }
  const float result = readFloat(ctx_, *value, path(key));
  checkSign(ctx_, result, path(key), sign);
  return result;
}

double ObjectReader::getDouble(std::string_view key, double fallback, Sign sign) const {
  const Json* value = find(key);
  if (value == nullptr) {
    ctx_.record(path(key), resolvedNumber(fallback));
    return fallback;
  }
  const double result = readNumber(ctx_, *value, path(key));
  checkSign(ctx_, result, path(key), sign);
  return result;
}

std::int64_t ObjectReader::getInteger(std::string_view key, std::int64_t fallback, std::int64_t lo,
                                      std::int64_t hi) const {
  const Json* value = find(key);
  if (value != nullptr) return readInteger(ctx_, *value, path(key), lo, hi);
  ctx_.record(path(key), fallback);
  return fallback;
}

bool ObjectReader::getBool(std::string_view key, bool fallback) const {
  const Json* value = find(key);
  if (value != nullptr) return readBool(ctx_, *value, path(key));
  ctx_.record(path(key), fallback);
  return fallback;
}

std::string ObjectReader::getString(std::string_view key, const std::string& fallback) const {
  const Json* value = find(key);
  if (value != nullptr) return readString(ctx_, *value, path(key));
  ctx_.record(path(key), fallback);
  return fallback;
}

Vec2 ObjectReader::getVec2(std::string_view key, Vec2 fallback) const {
  const Json* value = find(key);
  if (value != nullptr) return readVec2(ctx_, *value, path(key));
  ctx_.record(path(key), Json::array({resolvedFloat(fallback.x), resolvedFloat(fallback.y)}));
  return fallback;
}

Color ObjectReader::getColor(std::string_view key, Color fallback) const {
  const Json* value = find(key);
  if (value != nullptr) return readColor(ctx_, *value, path(key));
  ctx_.record(path(key), Json::array({fallback.r, fallback.g, fallback.b, fallback.a}));
  return fallback;
}

std::uint32_t ObjectReader::getFlags(std::string_view key, const FlagTable& table, std::string_view what) const {
  const Json* value = find(key);
  if (value != nullptr) return readFlags(ctx_, *value, path(key), table, what);
  ctx_.record(path(key), Json::array());  // No flags: water.
  return 0u;
}

const Json& ObjectReader::getArray(std::string_view key) const {
  const Json* value = find(key);
  return requireArray(ctx_, value == nullptr ? emptyArray() : *value, path(key));
}

}  // namespace surge::scenes::detail
