// The "surge-scene-1" loader: JSON (nlohmann, in file order) -> a runnable LoadedScene.
// The format is documented field by field in docs/scene-format.md.
#include "scene_file.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <set>
#include <sstream>

#include "scene_reader.h"
#include "surge/error.h"

namespace surge::scenes {
namespace {

using detail::Context;
using detail::element;
using detail::emptyObject;
using detail::Json;
using detail::member;
using detail::ObjectReader;
using detail::Sign;

constexpr std::string_view kFormat = "surge-scene-1";
constexpr std::int64_t kInt32Max = std::numeric_limits<std::int32_t>::max();
constexpr double kMaxEmitterRate = 1e9;  // Particles per second.
// An emitter may create at most this many particles in one step (rate x dt): beyond it a
// step's cost and memory would be the emitter's, not the scene's.
constexpr double kMaxEmittedPerStep = 1e5;
// Deeper nesting than any scene needs (the format nests 6 levels) is refused: tracking the
// path of every level would cost time and memory growing with the square of the depth.
constexpr std::size_t kMaxNesting = 32;

std::string sizeProblem(std::uintmax_t bytes) {
  return std::to_string(bytes) + " bytes, over the limit of " + std::to_string(kMaxSceneFileBytes) +
         " bytes (64 MiB) for a scene file";
}

const std::vector<std::string_view>& observableNames() {
  static const std::vector<std::string_view> names = {
      "front",    "surfaceHeight",   "compression",  "meanContactWeight", "kineticEnergy",
      "momentum", "angularMomentum", "centerOfMass", "bodyPositions",     "submergedFraction"};
  return names;
}

// A first pass over the text, without building it: refuses duplicate keys (nlohmann would
// silently keep one of them) and nesting deeper than kMaxNesting, and names the path of a
// number that overflows. Then the text is parsed without a callback: nlohmann's callback
// parser rescans the parent of every object it ends, quadratic in an array of objects.
class SceneTextChecker {
 public:
  explicit SceneTextChecker(const Context& ctx) : ctx_(ctx) {}

  bool null() { return value(); }
  bool boolean(bool) { return value(); }
  bool number_integer(Json::number_integer_t) { return value(); }
  bool number_unsigned(Json::number_unsigned_t) { return value(); }
  bool number_float(Json::number_float_t, const Json::string_t&) { return value(); }
  bool string(Json::string_t&) { return value(); }
  bool binary(Json::binary_t&) { return value(); }
  bool start_object(std::size_t) { return open(false); }
  bool start_array(std::size_t) { return open(true); }
  bool key(Json::string_t& key) {
    Frame& frame = frames_.back();
    frame.key = key;
    if (!frame.keys.insert(key).second) ctx_.fail(member(frame.path, frame.key), "duplicate field");
    return true;
  }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  // The exception is what the parser would have thrown: parseJson turns it into the message.
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& error) {
    if (const auto* syntax = dynamic_cast<const Json::parse_error*>(&error)) throw *syntax;
    if (const auto* range = dynamic_cast<const Json::out_of_range*>(&error)) throw *range;
    throw Json::other_error::create(501, error.what(), nullptr);
  }

  /// Path of the value being read now ("" at the top level).
  std::string currentPath() const {
    if (frames_.empty()) return "";
    const Frame& f = frames_.back();
    return f.array ? element(f.path, f.index) : member(f.path, f.key);
  }

 private:
  struct Frame {
    bool array = false;
    std::size_t index = 0;  // Elements of an array read so far.
    std::string key;        // Latest key of an object.
    std::set<std::string> keys;
    std::string path;
  };
  bool open(bool array) {
    if (frames_.size() >= kMaxNesting) {
      const std::string path = currentPath();
      ctx_.fail(path.empty() ? "(top level)" : path,
                "nested deeper than " + std::to_string(kMaxNesting) + " levels, the limit of a scene file");
    }
    frames_.push_back({array, 0, "", {}, currentPath()});
    return true;
  }
  bool close() {
    frames_.pop_back();
    return value();
  }
  bool value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }

  const Context& ctx_;
  std::vector<Frame> frames_;
};

Json parseJson(const Context& ctx, std::string_view text) {
  SceneTextChecker checker(ctx);
  try {
    Json::sax_parse(text.begin(), text.end(), &checker, nlohmann::detail::input_format_t::json, /*strict=*/true,
                    /*ignore_comments=*/false);
    return Json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const Json::parse_error& e) {
    // "[json.exception.parse_error.101] parse error at line 3, column 7: syntax error ..."
    const std::string message = e.what();
    const std::string marker = "parse error at ";
    const auto at = message.find(marker);
    const auto colon = at == std::string::npos ? std::string::npos : message.find(": ", at);
    if (colon == std::string::npos) ctx.fail("", "invalid JSON: " + message);
    ctx.fail(message.substr(at + marker.size(), colon - at - marker.size()),
             "invalid JSON: " + message.substr(colon + 2));
  } catch (const Json::exception& e) {
    // E.g. "[json.exception.out_of_range.406] number overflow parsing '1e400'" (no position).
    std::string message = e.what();
    const auto bracket = message.find("] ");
    if (message.rfind("[json.exception.", 0) == 0 && bracket != std::string::npos) message.erase(0, bracket + 2);
    const std::string path = checker.currentPath();
    ctx.fail(path.empty() ? "(top level)" : path, "invalid JSON: " + message);
  }
}

// Resolved: "parameters" with the final values (after overrides), "derived" with their values.
void readParameters(Context& ctx, const ObjectReader& top, const std::map<std::string, double>& overrides) {
  std::set<std::string> declared;
  ctx.recordObject("parameters");
  if (const Json* parameters = top.find("parameters")) {
    if (!parameters->is_object()) ctx.fail("parameters", "must be an object, not " + detail::typeName(*parameters));
    for (const auto& item : parameters->items()) {
      const std::string path = member("parameters", item.key());
      const std::string problem = ctx.expressions.nameProblem(item.key());
      if (!problem.empty()) ctx.fail(path, problem);
      if (!item.value().is_number())
        ctx.fail(path, "must be a number (expressions go in \"derived\"), not " + detail::typeName(item.value()));
      ctx.expressions.define(item.key(), detail::readNumber(ctx, item.value(), path));
      declared.insert(item.key());
    }
  }
  for (const auto& [name, value] : overrides) {
    if (declared.count(name) == 0) {
      std::string names;
      for (const std::string& d : declared) names += (names.empty() ? "" : ", ") + d;
      ctx.fail("parameters", "override of undeclared parameter \"" + name +
                                 "\" (declared: " + (names.empty() ? "none" : names) + ")");
    }
    if (!std::isfinite(value)) ctx.fail("parameters", "override of \"" + name + "\" is not finite");
    ctx.expressions.define(name, value);
    ctx.record(member("parameters", name), detail::resolvedNumber(value));
  }
  ctx.recordObject("derived");
  if (const Json* derived = top.find("derived")) {
    if (!derived->is_object()) ctx.fail("derived", "must be an object, not " + detail::typeName(*derived));
    for (const auto& item : derived->items()) {
      const std::string path = member("derived", item.key());
      const std::string problem = ctx.expressions.nameProblem(item.key());
      if (!problem.empty()) ctx.fail(path, problem);
      ctx.expressions.define(item.key(), detail::readNumber(ctx, item.value(), path));
    }
  }
}

const Json& section(const ObjectReader& top, std::string_view key) {
  const Json* json = top.find(key);
  return json == nullptr ? emptyObject() : *json;
}

// "strictContactCheck" sits in "particleSystem", where LiquidFun's b2ParticleSystemDef has it,
// but it is an option of the bridge: it goes to `bridgeOptions`.
ParticleSystemDef readParticleSystemDef(const Context& ctx, const ObjectReader& top,
                                        box2d::BridgeOptions& bridgeOptions) {
  const ObjectReader ps(ctx, section(top, "particleSystem"), "particleSystem",
                        {"preset",
                         "radius",
                         "density",
                         "gravityScale",
                         "maxCount",
                         "strictContactCheck",
                         "destroyByAge",
                         "lifetimeGranularity",
                         "pressureStrength",
                         "dampingStrength",
                         "elasticStrength",
                         "springStrength",
                         "viscousStrength",
                         "surfaceTensionPressureStrength",
                         "surfaceTensionNormalStrength",
                         "repulsiveStrength",
                         "powderStrength",
                         "ejectionStrength",
                         "staticPressureStrength",
                         "staticPressureRelaxation",
                         "staticPressureIterations",
                         "colorMixingStrength",
                         "bodyContactOffset",
                         "enableSleep",
                         "linearSleepTolerance",
                         "maxSleepSpeed",
                         "angularSleepTolerance",
                         "timeToSleep"});
  ParticleSystemDef def;
  // First, so the keys below override its values.
  const std::string preset = ps.getString("preset", "liquidFun");
  if (preset == "accurateWater") {
    applyPreset(def, ModelPreset::kAccurateWater);
  } else if (preset != "liquidFun") {
    ctx.fail(member("particleSystem", "preset"), "must be \"liquidFun\" or \"accurateWater\", not \"" + preset + "\"");
  }
  def.radius = ps.getFloat("radius", def.radius);
  def.density = ps.getFloat("density", def.density);
  def.gravityScale = ps.getFloat("gravityScale", def.gravityScale);
  def.maxCount =
      static_cast<std::uint32_t>(ps.getInteger("maxCount", def.maxCount, 0, kMaxParticleCount));
  // Without a maxCount of its own a scene gets the loader's budget, so a mistyped size is
  // refused before it takes the memory of billions of particles.
  if (def.maxCount == 0) def.maxCount = kSceneParticleBudget;
  bridgeOptions.strictContactCheck = ps.getBool("strictContactCheck", bridgeOptions.strictContactCheck);
  def.destroyByAge = ps.getBool("destroyByAge", def.destroyByAge);
  def.lifetimeGranularity = ps.getFloat("lifetimeGranularity", def.lifetimeGranularity);
  def.pressureStrength = ps.getFloat("pressureStrength", def.pressureStrength);
  def.dampingStrength = ps.getFloat("dampingStrength", def.dampingStrength);
  def.elasticStrength = ps.getFloat("elasticStrength", def.elasticStrength);
  def.springStrength = ps.getFloat("springStrength", def.springStrength);
  def.viscousStrength = ps.getFloat("viscousStrength", def.viscousStrength);
  def.surfaceTensionPressureStrength =
      ps.getFloat("surfaceTensionPressureStrength", def.surfaceTensionPressureStrength);
  def.surfaceTensionNormalStrength = ps.getFloat("surfaceTensionNormalStrength", def.surfaceTensionNormalStrength);
  def.repulsiveStrength = ps.getFloat("repulsiveStrength", def.repulsiveStrength);
  def.powderStrength = ps.getFloat("powderStrength", def.powderStrength);
  def.ejectionStrength = ps.getFloat("ejectionStrength", def.ejectionStrength);
  def.staticPressureStrength = ps.getFloat("staticPressureStrength", def.staticPressureStrength);
  def.staticPressureRelaxation = ps.getFloat("staticPressureRelaxation", def.staticPressureRelaxation);
  def.staticPressureIterations =
      static_cast<std::int32_t>(ps.getInteger("staticPressureIterations", def.staticPressureIterations, 0, kInt32Max));
  def.colorMixingStrength = ps.getFloat("colorMixingStrength", def.colorMixingStrength);
  def.bodyContactOffset = ps.getFloat("bodyContactOffset", def.bodyContactOffset);
  def.enableSleep = ps.getBool("enableSleep", def.enableSleep);
  def.linearSleepTolerance = ps.getFloat("linearSleepTolerance", def.linearSleepTolerance);
  def.maxSleepSpeed = ps.getFloat("maxSleepSpeed", def.maxSleepSpeed);
  def.angularSleepTolerance = ps.getFloat("angularSleepTolerance", def.angularSleepTolerance);
  def.timeToSleep = ps.getFloat("timeToSleep", def.timeToSleep);
  return def;
}

// The engine validates the def: its "ParticleSystemDef.FIELD: rule" becomes a message at
// the field's place in the file.
std::unique_ptr<ParticleSystem> createParticleSystem(const Context& ctx, const ParticleSystemDef& def,
                                                     bool threadsOverridden) {
  try {
    return std::make_unique<ParticleSystem>(def);
  } catch (const Error& e) {
    const std::string message = e.what();
    const std::string prefix = "ParticleSystemDef.";
    const auto colon = message.find(": ");
    if (message.rfind(prefix, 0) != 0 || colon == std::string::npos) ctx.fail("particleSystem", message);
    const std::string field = message.substr(prefix.size(), colon - prefix.size());
    const std::string rule = message.substr(colon + 2);
    if (field == "gravity") ctx.fail("world.gravity", rule);
    if (field == "threadCount") ctx.fail(threadsOverridden ? "threads override" : "world.threads", rule);
    ctx.fail(member("particleSystem", field), rule);
  }
}

void createGroups(const Context& ctx, const ObjectReader& top, ParticleSystem& particles) {
  const Json* groups = &top.getArray("groups");
  for (std::size_t i = 0; i < groups->size(); ++i) {
    const std::string path = element("groups", i);
    const ObjectReader g(ctx, (*groups)[i], path,
                         {"shape", "position", "angle", "linearVelocity", "angularVelocity", "flags", "groupFlags",
                          "color", "stride", "strength", "lifetime"});
    const detail::ShapeSpec spec = detail::readShape(ctx, g.require("shape"), g.path("shape"));
    const Shape shape = detail::toParticleShape(ctx, spec);
    ParticleGroupDef def;
    def.shape = &shape;
    def.position = g.getVec2("position", {});
    def.angle = g.getFloat("angle", 0.0f);
    def.linearVelocity = g.getVec2("linearVelocity", {});
    def.angularVelocity = g.getFloat("angularVelocity", 0.0f);
    def.flags = g.getFlags("flags", detail::particleFlagTable(), "particle flag");
    def.groupFlags = g.getFlags("groupFlags", detail::groupFlagTable(), "group flag");
    def.color = g.getColor("color", {});
    def.stride = g.getFloat("stride", 0.0f, Sign::kNonNegative);
    def.strength = g.getFloat("strength", 1.0f, Sign::kNonNegative);
    def.lifetime = g.getFloat("lifetime", 0.0f, Sign::kNonNegative);
    try {
      particles.createGroup(def);
    } catch (const Error& e) {
      const bool budget = e.code() == ErrorCode::kCapacityExceeded && particles.def().maxCount == kSceneParticleBudget;
      ctx.fail(path, std::string(e.what()) +
                         (budget ? " (the budget of a scene file without particleSystem.maxCount; set it for more)" : ""));
    }
  }
}

void createParticles(const Context& ctx, const ObjectReader& top, ParticleSystem& particles) {
  const Json* list = &top.getArray("particles");
  for (std::size_t i = 0; i < list->size(); ++i) {
    const std::string path = element("particles", i);
    const ObjectReader p(ctx, (*list)[i], path, {"position", "velocity", "flags", "color", "lifetime"});
    ParticleDef def;
    def.position = detail::readVec2(ctx, p.require("position"), p.path("position"));
    def.velocity = p.getVec2("velocity", {});
    def.flags = p.getFlags("flags", detail::particleFlagTable(), "particle flag");
    def.color = p.getColor("color", {});
    def.lifetime = p.getFloat("lifetime", 0.0f, Sign::kNonNegative);
    try {
      particles.createParticle(def);
    } catch (const Error& e) {
      ctx.fail(path, e.what());
    }
  }
}

// "emitters": checked now, run by LoadedScene::step().
std::vector<Emitter> readEmitters(const Context& ctx, const ObjectReader& top, float dt) {
  std::vector<Emitter> emitters;
  const Json* list = &top.getArray("emitters");
  for (std::size_t i = 0; i < list->size(); ++i) {
    const std::string path = element("emitters", i);
    const ObjectReader e(ctx, (*list)[i], path,
                         {"position", "shape", "velocity", "rate", "flags", "color", "lifetime", "start", "stop"});
    EmitterDef def;
    def.position = detail::readVec2(ctx, e.require("position"), e.path("position"));

    // The area: a SHAPE of type box or circle (its other types are refused by name).
    const Json& shapeJson = e.require("shape");
    const std::string shapePath = e.path("shape");
    if (shapeJson.is_object()) {
      const auto type = shapeJson.find("type");
      if (type != shapeJson.end() && type->is_string() && *type != "box" && *type != "circle")
        ctx.fail(member(shapePath, "type"), "an emitter's area is a box or a circle, not \"" +
                                                type->get<std::string>() + "\"");
    }
    const detail::ShapeSpec shape = detail::readShape(ctx, shapeJson, shapePath);
    def.area = shape.type == detail::ShapeSpec::Type::kCircle ? EmitterDef::Area::kCircle : EmitterDef::Area::kBox;
    def.center = shape.center;
    def.halfWidth = shape.halfWidth;
    def.halfHeight = shape.halfHeight;
    def.angle = shape.angle;
    def.radius = shape.radius;

    def.velocity = e.getVec2("velocity", {});
    def.rate = detail::readNumber(ctx, e.require("rate"), e.path("rate"));
    detail::checkSign(ctx, def.rate, e.path("rate"), Sign::kPositive);
    if (def.rate > kMaxEmitterRate) {
      char value[32];
      std::snprintf(value, sizeof value, "%.9g", def.rate);
      ctx.fail(e.path("rate"), std::string("must be at most 1e9 particles per second, not ") + value);
    }
    if (def.rate * dt > kMaxEmittedPerStep) {
      char value[96];
      std::snprintf(value, sizeof value, "%.9g particles per second is %.0f per step of %.6g s", def.rate,
                    def.rate * dt, double{dt});
      ctx.fail(e.path("rate"), std::string(value) + ", over the limit of 100000 per step");
    }
    def.flags = e.getFlags("flags", detail::particleFlagTable(), "particle flag");
    def.color = e.getColor("color", {});
    def.lifetime = e.getFloat("lifetime", 0.0f, Sign::kNonNegative);
    def.start = e.getDouble("start", 0.0, Sign::kNonNegative);
    if (const Json* stop = e.find("stop")) {
      def.stop = detail::readNumber(ctx, *stop, e.path("stop"));
      if (!(def.stop > def.start)) ctx.fail(e.path("stop"), "must be later than start");
    }
    emitters.emplace_back(def);
  }
  return emitters;
}

void readObservables(const Context& ctx, const ObjectReader& top, LoadedScene& scene) {
  const Json* list = &top.getArray("observables");
  std::string valid;
  for (std::string_view name : observableNames()) valid += (valid.empty() ? "" : ", ") + std::string(name);
  for (std::size_t i = 0; i < list->size(); ++i) {
    const std::string path = element("observables", i);
    const std::string name = detail::readString(ctx, (*list)[i], path);
    bool known = false;
    for (std::string_view n : observableNames()) known = known || n == name;
    if (!known) ctx.fail(path, "unknown observable \"" + name + "\" (valid: " + valid + ")");
    for (const std::string& earlier : scene.observables)
      if (earlier == name) ctx.fail(path, "\"" + name + "\" is listed twice");
    scene.observables.push_back(name);
  }
}

}  // namespace

LoadedScene& LoadedScene::operator=(LoadedScene&& other) noexcept {
  if (this == &other) return *this;
  bridge.reset();
  name = std::move(other.name);
  description = std::move(other.description);
  world = std::move(other.world);
  particles = std::move(other.particles);
  bridge = std::move(other.bridge);
  dt = other.dt;
  velocityIterations = other.velocityIterations;
  positionIterations = other.positionIterations;
  particleIterations = other.particleIterations;
  duration = other.duration;
  hasBounds = other.hasBounds;
  boundsLower = other.boundsLower;
  boundsUpper = other.boundsUpper;
  observables = std::move(other.observables);
  parameters = std::move(other.parameters);
  emitters = std::move(other.emitters);
  motions = std::move(other.motions);
  return *this;
}

void LoadedScene::step() {
  const double t0 = particles->time();
  // Every expression first: a failing one leaves the scene as it was.
  std::vector<MotionVelocity> velocities;
  velocities.reserve(motions.size());
  for (const BodyMotion& motion : motions) velocities.push_back(evaluateMotion(motion, t0));
  for (std::size_t i = 0; i < motions.size(); ++i) applyMotion(motions[i], velocities[i]);
  const double t1 = t0 + double{dt};  // The particle system's clock after this step.
  for (Emitter& emitter : emitters) emitter.emit(*particles, t0, t1);
  bridge->step(dt, velocityIterations, positionIterations, particleIterations);
}

namespace {

// parseScene, and when `resolved` is given the resolved form written into it by the readers.
LoadedScene buildScene(std::string_view json, std::string_view sourceName,
                       const std::map<std::string, double>& overrides, int threads, Json* resolved) {
  if (json.size() > kMaxSceneFileBytes) throw SceneError(std::string(sourceName) + ": " + sizeProblem(json.size()));
  Context ctx{std::string(sourceName), resolved};
  const Json doc = parseJson(ctx, json);
  if (!doc.is_object()) ctx.fail("(top level)", "must be an object, not " + detail::typeName(doc));

  // The format first: a file of another version gets that message, not "unknown field".
  const auto format = doc.find("format");
  if (format == doc.end()) ctx.fail("format", "missing required field");
  const std::string formatName = detail::readString(ctx, *format, "format");
  if (formatName != kFormat)
    ctx.fail("format",
             "unsupported format \"" + formatName + "\" (this loader reads \"" + std::string(kFormat) + "\")");

  const ObjectReader top(ctx, doc, "",
                         {"format", "name", "description", "parameters", "derived", "world", "particleSystem", "groups",
                          "particles", "bodies", "emitters", "duration", "bounds", "observables"});
  LoadedScene scene;
  scene.name = detail::readString(ctx, top.require("name"), "name");
  if (scene.name.empty()) ctx.fail("name", "must not be empty");
  scene.description = top.getString("description", "");

  readParameters(ctx, top, overrides);

  const ObjectReader world(
      ctx, section(top, "world"), "world",
      {"gravity", "dt", "velocityIterations", "positionIterations", "particleIterations", "threads"});
  const Vec2 gravity = world.getVec2("gravity", {0.0f, -10.0f});
  scene.dt = world.getFloat("dt", 1.0f / 60.0f, Sign::kPositive);
  scene.velocityIterations = static_cast<int>(world.getInteger("velocityIterations", 8, 1, kInt32Max));
  scene.positionIterations = static_cast<int>(world.getInteger("positionIterations", 3, 0, kInt32Max));
  scene.particleIterations = static_cast<int>(world.getInteger("particleIterations", 0, 0, 1024));
  int threadCount = static_cast<int>(world.getInteger("threads", 1, 1, 256));
  if (threads > 0) threadCount = threads;

  box2d::BridgeOptions bridgeOptions;
  ParticleSystemDef def = readParticleSystemDef(ctx, top, bridgeOptions);
  def.gravity = gravity;
  def.threadCount = threadCount;

  scene.world = std::make_unique<b2World>(b2Vec2(gravity.x, gravity.y));
  scene.motions = detail::createBodies(ctx, top, *scene.world);
  scene.particles = createParticleSystem(ctx, def, threads > 0);
  createGroups(ctx, top, *scene.particles);
  createParticles(ctx, top, *scene.particles);
  scene.emitters = readEmitters(ctx, top, scene.dt);

  scene.duration = top.getDouble("duration", 10.0, Sign::kPositive);
  if (const Json* bounds = top.find("bounds")) {
    const ObjectReader b(ctx, *bounds, "bounds", {"lower", "upper"});
    scene.boundsLower = detail::readVec2(ctx, b.require("lower"), b.path("lower"));
    scene.boundsUpper = detail::readVec2(ctx, b.require("upper"), b.path("upper"));
    if (!(scene.boundsLower.x < scene.boundsUpper.x && scene.boundsLower.y < scene.boundsUpper.y))
      ctx.fail("bounds", "lower must be below upper in x and in y");
    scene.hasBounds = true;
  }
  readObservables(ctx, top, scene);

  top.orderRecorded();  // "bodies" were read before "groups" (the world is built first).
  scene.parameters = ctx.expressions.values();
  scene.bridge = std::make_unique<box2d::Bridge>(*scene.particles, *scene.world, bridgeOptions);
  return scene;
}


std::string readFile(const std::filesystem::path& file) {
  const std::string name = file.filename().string();
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SceneError(name + ": cannot open " + file.string());
  std::error_code error;
  const std::uintmax_t bytes = std::filesystem::file_size(file, error);
  if (!error && bytes > kMaxSceneFileBytes) throw SceneError(name + ": " + sizeProblem(bytes));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw SceneError(name + ": cannot read " + file.string());
  return text.str();
}

}  // namespace

LoadedScene parseScene(std::string_view json, std::string_view sourceName,
                       const std::map<std::string, double>& overrides, int threads) {
  return buildScene(json, sourceName, overrides, threads, nullptr);
}

LoadedScene loadScene(const std::filesystem::path& file, const std::map<std::string, double>& overrides, int threads) {
  return parseScene(readFile(file), file.filename().string(), overrides, threads);
}

std::string resolveSceneText(std::string_view json, std::string_view sourceName,
                             const std::map<std::string, double>& overrides) {
  Json resolved = Json::object();
  (void)buildScene(json, sourceName, overrides, 0, &resolved);  // Built in full: every check runs.
  return resolved.dump(2) + "\n";
}

std::string resolveScene(const std::filesystem::path& file, const std::map<std::string, double>& overrides) {
  return resolveSceneText(readFile(file), file.filename().string(), overrides);
}

}  // namespace surge::scenes
