// The resolved form of scene files (resolveScene, docs/scene-format.md "The resolved form"):
// for every bundled scene, load -> resolve -> load the resolved text builds the same
// particles and bodies bit for bit and runs to the same state hash; resolving is idempotent
// (text-equal); a resolved file holds no expression strings outside motion; overrides,
// expressions and defaults appear as numbers. And `surge resolve`.

#include <box2d/box2d.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "resolve_command.h"
#include "scene_file.h"
#include "scene_reader.h"
#include "state_hash.h"

namespace surge::scenes {
namespace {

using Json = nlohmann::ordered_json;
using Overrides = std::map<std::string, double>;

constexpr int kSteps = 5;

std::filesystem::path sceneFile(const std::string& name) {
  return std::filesystem::path(SURGE_SCENE_DIR) / (name + ".json");
}

// Every tools/scenes/*.json, by name, sorted.
std::vector<std::string> bundledScenes() {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(SURGE_SCENE_DIR))
    if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

// dam_break small (N = 2000) to keep the test fast; the others as they are.
Overrides overridesFor(const std::string& name) { return name == "dam_break" ? Overrides{{"N", 2000}} : Overrides{}; }

// The resolved text of a bundled scene, resolved once per test program.
const std::string& resolvedText(const std::string& name) {
  static std::map<std::string, std::string> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, resolveScene(sceneFile(name), overridesFor(name))).first;
  return it->second;
}

// Bits of floats, so that == is bit for bit (and -0 differs from 0).
template <typename Range>
std::vector<std::uint32_t> bitsOf(const Range& values) {
  std::vector<std::uint32_t> bits;
  for (float v : values) bits.push_back(std::bit_cast<std::uint32_t>(v));
  return bits;
}

// The geometry of a fixture's shape, as float bits.
std::vector<std::uint32_t> shapeBits(const b2Shape* shape) {
  std::vector<float> v = {shape->m_radius};
  const auto add = [&](b2Vec2 p) { v.push_back(p.x), v.push_back(p.y); };
  switch (shape->GetType()) {
    case b2Shape::e_circle:
      add(static_cast<const b2CircleShape*>(shape)->m_p);
      break;
    case b2Shape::e_edge: {
      const auto* e = static_cast<const b2EdgeShape*>(shape);
      add(e->m_vertex0), add(e->m_vertex1), add(e->m_vertex2), add(e->m_vertex3);
      break;
    }
    case b2Shape::e_polygon: {
      const auto* p = static_cast<const b2PolygonShape*>(shape);
      add(p->m_centroid);
      for (int i = 0; i < p->m_count; ++i) add(p->m_vertices[i]), add(p->m_normals[i]);
      break;
    }
    case b2Shape::e_chain: {
      const auto* c = static_cast<const b2ChainShape*>(shape);
      for (int i = 0; i < c->m_count; ++i) add(c->m_vertices[i]);
      add(c->m_prevVertex), add(c->m_nextVertex);
      break;
    }
    default:
      break;
  }
  return bitsOf(v);
}

// Everything the two scenes built, compared bit for bit: run settings, particles, bodies.
void expectSameScene(const LoadedScene& a, const LoadedScene& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  EXPECT_EQ(std::bit_cast<std::uint32_t>(a.dt), std::bit_cast<std::uint32_t>(b.dt));
  EXPECT_EQ(a.velocityIterations, b.velocityIterations);
  EXPECT_EQ(a.positionIterations, b.positionIterations);
  EXPECT_EQ(a.particleIterations, b.particleIterations);
  EXPECT_EQ(a.duration, b.duration);
  EXPECT_EQ(a.hasBounds, b.hasBounds);
  EXPECT_EQ(bitsOf(std::vector<float>{a.boundsLower.x, a.boundsLower.y, a.boundsUpper.x, a.boundsUpper.y}),
            bitsOf(std::vector<float>{b.boundsLower.x, b.boundsLower.y, b.boundsUpper.x, b.boundsUpper.y}));
  EXPECT_EQ(a.observables, b.observables);
  EXPECT_EQ(a.parameters, b.parameters);
  EXPECT_EQ(a.emitters.size(), b.emitters.size());
  EXPECT_EQ(a.motions.size(), b.motions.size());
  EXPECT_EQ(a.particles->threadCount(), b.particles->threadCount());

  const ParticleSystem& p = *a.particles;
  const ParticleSystem& q = *b.particles;
  ASSERT_EQ(p.particleCount(), q.particleCount());
  EXPECT_EQ(p.groupCount(), q.groupCount());
  EXPECT_EQ(bitsOf(p.positionX()), bitsOf(q.positionX()));
  EXPECT_EQ(bitsOf(p.positionY()), bitsOf(q.positionY()));
  EXPECT_EQ(bitsOf(p.velocityX()), bitsOf(q.velocityX()));
  EXPECT_EQ(bitsOf(p.velocityY()), bitsOf(q.velocityY()));
  EXPECT_TRUE(std::ranges::equal(p.flags(), q.flags()));
  EXPECT_TRUE(std::ranges::equal(p.colors(), q.colors()));
  EXPECT_TRUE(std::ranges::equal(p.groupSlots(), q.groupSlots()));
  for (std::uint32_t i = 0; i < p.particleCount(); ++i)
    ASSERT_EQ(std::bit_cast<std::uint32_t>(p.lifetime(p.handleAt(i))),
              std::bit_cast<std::uint32_t>(q.lifetime(q.handleAt(i))))
        << "particle " << i;
  const ParticleSystemDef& d = p.def();
  const ParticleSystemDef& e = q.def();
  EXPECT_EQ(bitsOf(std::vector<float>{
                d.radius, d.density, d.gravity.x, d.gravity.y, d.gravityScale, d.lifetimeGranularity,
                d.pressureStrength, d.dampingStrength, d.elasticStrength, d.springStrength, d.viscousStrength,
                d.surfaceTensionPressureStrength, d.surfaceTensionNormalStrength, d.repulsiveStrength, d.powderStrength,
                d.ejectionStrength, d.staticPressureStrength, d.staticPressureRelaxation, d.colorMixingStrength}),
            bitsOf(std::vector<float>{
                e.radius, e.density, e.gravity.x, e.gravity.y, e.gravityScale, e.lifetimeGranularity,
                e.pressureStrength, e.dampingStrength, e.elasticStrength, e.springStrength, e.viscousStrength,
                e.surfaceTensionPressureStrength, e.surfaceTensionNormalStrength, e.repulsiveStrength, e.powderStrength,
                e.ejectionStrength, e.staticPressureStrength, e.staticPressureRelaxation, e.colorMixingStrength}));
  EXPECT_EQ(d.maxCount, e.maxCount);
  EXPECT_EQ(d.staticPressureIterations, e.staticPressureIterations);
  EXPECT_EQ(a.bridge->options().strictContactCheck, b.bridge->options().strictContactCheck);
  EXPECT_EQ(d.destroyByAge, e.destroyByAge);

  ASSERT_EQ(a.world->GetBodyCount(), b.world->GetBodyCount());
  int index = 0;
  for (const b2Body *x = a.world->GetBodyList(), *y = b.world->GetBodyList(); x != nullptr && y != nullptr;
       x = x->GetNext(), y = y->GetNext(), ++index) {
    SCOPED_TRACE("body " + std::to_string(index) + " of the list (newest first)");
    EXPECT_EQ(x->GetType(), y->GetType());
    EXPECT_EQ(
        bitsOf(std::vector<float>{x->GetPosition().x, x->GetPosition().y, x->GetAngle(), x->GetLinearVelocity().x,
                                  x->GetLinearVelocity().y, x->GetAngularVelocity(), x->GetMass(), x->GetInertia()}),
        bitsOf(std::vector<float>{y->GetPosition().x, y->GetPosition().y, y->GetAngle(), y->GetLinearVelocity().x,
                                  y->GetLinearVelocity().y, y->GetAngularVelocity(), y->GetMass(), y->GetInertia()}));
    EXPECT_EQ(x->IsFixedRotation(), y->IsFixedRotation());
    EXPECT_EQ(x->IsBullet(), y->IsBullet());
    int fixtures = 0, others = 0;
    const b2Fixture* g = y->GetFixtureList();
    for (const b2Fixture* f = x->GetFixtureList(); f != nullptr; f = f->GetNext(), ++fixtures) {
      if (g == nullptr) break;
      EXPECT_EQ(f->GetType(), g->GetType());
      EXPECT_EQ(shapeBits(f->GetShape()), shapeBits(g->GetShape()));
      EXPECT_EQ(bitsOf(std::vector<float>{f->GetDensity(), f->GetFriction(), f->GetRestitution()}),
                bitsOf(std::vector<float>{g->GetDensity(), g->GetFriction(), g->GetRestitution()}));
      EXPECT_EQ(f->IsSensor(), g->IsSensor());
      EXPECT_EQ(f->GetFilterData().categoryBits, g->GetFilterData().categoryBits);
      EXPECT_EQ(f->GetFilterData().maskBits, g->GetFilterData().maskBits);
      EXPECT_EQ(f->GetFilterData().groupIndex, g->GetFilterData().groupIndex);
      g = g->GetNext();
    }
    for (const b2Fixture* f = y->GetFixtureList(); f != nullptr; f = f->GetNext()) ++others;
    EXPECT_EQ(fixtures, others);
  }
}

// Strings a scene file may hold that are not expressions: names, types, flags, observables.
bool isNameField(const std::string& key) {
  return key == "format" || key == "name" || key == "description" || key == "type" || key == "flags" ||
         key == "groupFlags" || key == "observables" || key == "preset";
}

// Every string of `json` (at `path`) outside a "motion": it must be under a name field
// (`underName`). Strings in a motion must use t. Collects what breaks the rules.
void findExpressionStrings(const Json& json, const std::string& path, bool underName, bool inMotion,
                           std::vector<std::string>& found) {
  static const std::regex usesT(R"((^|[^A-Za-z0-9_])t([^A-Za-z0-9_]|$))");
  if (json.is_object()) {
    for (const auto& item : json.items())
      findExpressionStrings(item.value(), path + "." + item.key(), isNameField(item.key()),
                            inMotion || item.key() == "motion", found);
  } else if (json.is_array()) {
    for (std::size_t i = 0; i < json.size(); ++i)
      findExpressionStrings(json[i], path + "[" + std::to_string(i) + "]", underName, inMotion, found);
  } else if (json.is_string()) {
    const std::string& text = json.get_ref<const std::string&>();
    if (inMotion ? !std::regex_search(text, usesT) : !underName) found.push_back(path + ": \"" + text + "\"");
  }
}

// ---- Every bundled scene ---------------------------------------------------------------

TEST(SceneRoundTrip, EveryBundledSceneIsCovered) {
  const std::vector<std::string> names = bundledScenes();
  for (const char* expected : {"boat", "bodies", "dam_break", "faucet", "jellies", "mixed", "powder_heap", "wave_tank"})
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
}

class BundledSceneRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(BundledSceneRoundTrip, ResolvedTextBuildsTheSameSceneAndRunsToTheSameState) {
  const std::string& name = GetParam();
  LoadedScene original = loadScene(sceneFile(name), overridesFor(name));
  LoadedScene resolved = parseScene(resolvedText(name), name + ".json");
  expectSameScene(original, resolved);
  const std::uint64_t start = sceneStateHash(*original.particles, *original.world);
  EXPECT_EQ(sceneStateHash(*resolved.particles, *resolved.world), start);
  for (int k = 0; k < kSteps; ++k) {
    original.step();
    resolved.step();
  }
  const std::uint64_t end = sceneStateHash(*original.particles, *original.world);
  EXPECT_NE(end, start) << "the steps changed nothing: the comparison would prove nothing";
  EXPECT_EQ(sceneStateHash(*resolved.particles, *resolved.world), end);
  EXPECT_EQ(resolved.particles->particleCount(), original.particles->particleCount());
  for (std::size_t i = 0; i < original.emitters.size() && i < resolved.emitters.size(); ++i) {
    EXPECT_EQ(resolved.emitters[i].emitted(), original.emitters[i].emitted());
    EXPECT_EQ(resolved.emitters[i].dropped(), original.emitters[i].dropped());
  }
}

TEST_P(BundledSceneRoundTrip, ResolvingTheResolvedTextGivesTheSameText) {
  const std::string& name = GetParam();
  const std::string& once = resolvedText(name);
  EXPECT_EQ(resolveSceneText(once, name + ".json"), once);
  EXPECT_EQ(once.back(), '\n');
}

TEST_P(BundledSceneRoundTrip, NoExpressionStringsOutsideMotion) {
  const std::string& name = GetParam();
  const Json resolved = Json::parse(resolvedText(name));
  EXPECT_EQ(resolved.at("format"), "surge-scene-1");
  std::vector<std::string> found;
  findExpressionStrings(resolved, name, false, false, found);
  EXPECT_TRUE(found.empty()) << ::testing::PrintToString(found);
  for (const char* section : {"parameters", "derived"})
    for (const auto& item : resolved.at(section).items())
      EXPECT_TRUE(item.value().is_number()) << section << "." << item.key() << " = " << item.value().dump();
  // The original has expressions to resolve (every bundled scene has derived names).
  const Json original = Json::parse(std::ifstream(sceneFile(name)));
  std::vector<std::string> inOriginal;
  findExpressionStrings(original, name, false, false, inOriginal);
  EXPECT_FALSE(inOriginal.empty()) << "the scene has no expressions to resolve: the check would prove nothing";
}

INSTANTIATE_TEST_SUITE_P(Bundled, BundledSceneRoundTrip, ::testing::ValuesIn(bundledScenes()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

// ---- What the resolved form holds ------------------------------------------------------

TEST(SceneResolve, OverridesAppearResolved) {
  const Json resolved = Json::parse(resolveScene(sceneFile("dam_break"), {{"N", 2000}}));
  EXPECT_EQ(resolved["parameters"]["N"], 2000);
  // "s": "0.75 * 2 * 0.05", "w": "sqrt(N / 2) * s", the group's "halfWidth": "w / 2".
  const double s = 0.75 * 2 * 0.05;
  const double w = std::sqrt(2000.0 / 2) * s;
  EXPECT_DOUBLE_EQ(resolved["derived"]["w"].get<double>(), w);
  const Json& shape = resolved["groups"][0]["shape"];
  ASSERT_TRUE(shape["halfWidth"].is_number());
  EXPECT_EQ(static_cast<float>(shape["halfWidth"].get<double>()), static_cast<float>(w / 2));
  EXPECT_EQ(static_cast<float>(resolved["bodies"][0]["fixtures"][0]["shape"]["vertices"][0][0].get<double>()),
            static_cast<float>(4 * w));  // [["4*w", 0], [0, 0]]

  // The resolved file builds the overridden scene, not the default one, with no overrides.
  const LoadedScene small = parseScene(resolved.dump(), "dam_break.json");
  EXPECT_EQ(small.particles->particleCount(),
            loadScene(sceneFile("dam_break"), {{"N", 2000}}).particles->particleCount());
  EXPECT_NE(small.particles->particleCount(), loadScene(sceneFile("dam_break")).particles->particleCount());
  EXPECT_EQ(small.parameters.at("N"), 2000.0);
}

// A scene that gives only what is required: the resolved form spells out every default.
constexpr const char* kMinimal = R"({
  "format": "surge-scene-1", "name": "minimal",
  "groups": [{"shape": {"type": "circle", "radius": 0.5}}],
  "particles": [{"position": [3, 3]}],
  "bodies": [{"fixtures": [{"shape": {"type": "chain", "vertices": [[-4, 0], [4, 0]]}}]},
             {"type": "kinematic", "motion": {}}],
  "emitters": [{"position": [0, 2], "shape": {"type": "box", "halfWidth": 0.2, "halfHeight": 0.05}, "rate": 10}]
})";

TEST(SceneResolve, AbsentFieldsAppearWithTheirDefaults) {
  const Json r = Json::parse(resolveSceneText(kMinimal, "minimal.json"));
  // Top level: the documented order; "bounds" (none by default) stays absent.
  std::vector<std::string> keys;
  for (const auto& item : r.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"format", "name", "description", "parameters", "derived", "world",
                                            "particleSystem", "groups", "particles", "bodies", "emitters", "duration",
                                            "observables"}));
  EXPECT_EQ(r["description"], "");
  EXPECT_EQ(r["parameters"], Json::object());
  EXPECT_EQ(r["derived"], Json::object());
  EXPECT_EQ(r["duration"], 10);
  EXPECT_EQ(r["observables"], Json::array());

  EXPECT_EQ(r["world"], Json::parse(R"({"gravity": [0, -10], "dt": 0.016666668, "velocityIterations": 8,
      "positionIterations": 3, "particleIterations": 0, "threads": 1})"));
  EXPECT_EQ(static_cast<float>(r["world"]["dt"].get<double>()), 1.0f / 60.0f);

  // particleSystem: every field of ParticleSystemDef (but gravity and threadCount), its defaults.
  const Json& ps = r["particleSystem"];
  const ParticleSystemDef def;
  EXPECT_EQ(ps.size(), 28u);
  const auto f = [&](const char* key) { return static_cast<float>(ps.at(key).get<double>()); };
  EXPECT_EQ(ps["preset"], "liquidFun");
  EXPECT_EQ(f("bodyContactOffset"), def.bodyContactOffset);
  EXPECT_EQ(f("radius"), def.radius);
  EXPECT_EQ(f("density"), def.density);
  EXPECT_EQ(f("gravityScale"), def.gravityScale);
  EXPECT_EQ(ps["maxCount"], def.maxCount);
  EXPECT_EQ(ps["strictContactCheck"], box2d::BridgeOptions{}.strictContactCheck);
  EXPECT_EQ(ps["destroyByAge"], def.destroyByAge);
  EXPECT_EQ(f("lifetimeGranularity"), def.lifetimeGranularity);
  EXPECT_EQ(f("pressureStrength"), def.pressureStrength);
  EXPECT_EQ(f("dampingStrength"), def.dampingStrength);
  EXPECT_EQ(f("elasticStrength"), def.elasticStrength);
  EXPECT_EQ(f("springStrength"), def.springStrength);
  EXPECT_EQ(f("viscousStrength"), def.viscousStrength);
  EXPECT_EQ(f("surfaceTensionPressureStrength"), def.surfaceTensionPressureStrength);
  EXPECT_EQ(f("surfaceTensionNormalStrength"), def.surfaceTensionNormalStrength);
  EXPECT_EQ(f("repulsiveStrength"), def.repulsiveStrength);
  EXPECT_EQ(f("powderStrength"), def.powderStrength);
  EXPECT_EQ(f("ejectionStrength"), def.ejectionStrength);
  EXPECT_EQ(f("staticPressureStrength"), def.staticPressureStrength);
  EXPECT_EQ(f("staticPressureRelaxation"), def.staticPressureRelaxation);
  EXPECT_EQ(ps["staticPressureIterations"], def.staticPressureIterations);
  EXPECT_EQ(f("colorMixingStrength"), def.colorMixingStrength);
  EXPECT_EQ(ps["enableSleep"], def.enableSleep);
  EXPECT_EQ(f("linearSleepTolerance"), def.linearSleepTolerance);
  EXPECT_EQ(f("maxSleepSpeed"), def.maxSleepSpeed);
  EXPECT_EQ(f("angularSleepTolerance"), def.angularSleepTolerance);
  EXPECT_EQ(f("timeToSleep"), def.timeToSleep);
  EXPECT_EQ(ps["pressureStrength"].dump(), "0.05");  // The short decimal, not 0.05000000074505806.

  EXPECT_EQ(r["groups"][0], Json::parse(R"({"shape": {"type": "circle", "radius": 0.5, "center": [0, 0]},
      "position": [0, 0], "angle": 0, "linearVelocity": [0, 0], "angularVelocity": 0, "flags": [],
      "groupFlags": [], "color": [0, 0, 0, 0], "stride": 0, "strength": 1, "lifetime": 0})"));
  EXPECT_EQ(r["particles"][0], Json::parse(R"({"position": [3, 3], "velocity": [0, 0], "flags": [],
      "color": [0, 0, 0, 0], "lifetime": 0})"));
  EXPECT_EQ(r["bodies"][0], Json::parse(R"({"type": "static", "position": [0, 0], "angle": 0,
      "linearVelocity": [0, 0], "angularVelocity": 0, "fixedRotation": false, "bullet": false,
      "fixtures": [{"shape": {"type": "chain", "vertices": [[-4, 0], [4, 0]], "loop": false},
                    "density": 0, "friction": 0.2, "restitution": 0, "isSensor": false,
                    "filter": {"categoryBits": 1, "maskBits": 65535, "groupIndex": 0}}]})"));
  // An empty motion stays (it is a motion that scripts nothing); no fixtures is [].
  EXPECT_EQ(r["bodies"][1]["motion"], Json::object());
  EXPECT_EQ(r["bodies"][1]["fixtures"], Json::array());
  // An emitter: "stop" (never, by default) stays absent.
  EXPECT_EQ(r["emitters"][0], Json::parse(R"({"position": [0, 2],
      "shape": {"type": "box", "halfWidth": 0.2, "halfHeight": 0.05, "center": [0, 0], "angle": 0},
      "velocity": [0, 0], "rate": 10, "flags": [], "color": [0, 0, 0, 0], "lifetime": 0, "start": 0})"));

  // The defaults written out are the ones the loader used.
  const LoadedScene a = parseScene(kMinimal, "minimal.json");
  const LoadedScene b = parseScene(r.dump(), "minimal.json");
  expectSameScene(a, b);
  EXPECT_EQ(b.motions.size(), 1u);
}

TEST(SceneResolve, ExpressionsBecomeNumbersButMotionInTimeStays) {
  const std::string text = R"json({
    "format": "surge-scene-1", "name": "expressions",
    "parameters": {"A": 2},
    "derived": {"k": "A * 3", "third": "1 / 3"},
    "world": {"dt": "1 / 50", "velocityIterations": "A + 4"},
    "particleSystem": {"radius": "0.1 / A", "maxCount": "1e3"},
    "bodies": [{"type": "kinematic", "position": ["third", "-third"],
                "motion": {"linearVelocity": ["A * sin(k * t)", "k / 2"], "angularVelocity": "-k"}}],
    "duration": "third",
    "bounds": {"lower": ["-k", -1], "upper": ["k", "k^2"]}
  })json";
  const Json r = Json::parse(resolveSceneText(text, "expressions.json"));
  EXPECT_EQ(r["parameters"], Json::parse(R"({"A": 2})"));
  EXPECT_EQ(r["derived"]["k"], 6);
  EXPECT_EQ(r["derived"]["third"].get<double>(), 1.0 / 3.0);
  EXPECT_EQ(r["world"]["dt"], 0.02);
  EXPECT_EQ(r["world"]["velocityIterations"], 6);
  EXPECT_EQ(r["particleSystem"]["radius"], 0.05);
  EXPECT_EQ(r["particleSystem"]["maxCount"], 1000);
  EXPECT_EQ(static_cast<float>(r["bodies"][0]["position"][0].get<double>()), static_cast<float>(1.0 / 3.0));
  EXPECT_EQ(static_cast<float>(r["bodies"][0]["position"][1].get<double>()), -static_cast<float>(1.0 / 3.0));
  EXPECT_EQ(r["bodies"][0]["motion"], Json::parse(R"json({"linearVelocity": ["A * sin(k * t)", 3],
                                                          "angularVelocity": -6})json"));
  EXPECT_EQ(r["duration"].get<double>(), 1.0 / 3.0);  // A double field keeps the double.
  EXPECT_EQ(r["bounds"], Json::parse(R"({"lower": [-6, -1], "upper": [6, 36]})"));

  LoadedScene a = parseScene(text, "expressions.json");
  LoadedScene b = parseScene(r.dump(), "expressions.json");
  expectSameScene(a, b);
  for (int k = 0; k < kSteps; ++k) a.step(), b.step();
  EXPECT_EQ(sceneStateHash(*a.particles, *a.world), sceneStateHash(*b.particles, *b.world));
  EXPECT_EQ(b.world->GetBodyList()->GetAngularVelocity(), -6.0f);
}

TEST(SceneResolve, FloatsAreWrittenShortAndReadBackExactly) {
  // Floats of every magnitude (and both zeros): the text reads back, through a double as the
  // loader reads it, to the same float bits. (nlohmann writes doubles with Grisu2, which is
  // exact but, for some large or tiny ones, not the shortest text.)
  std::vector<float> values = {0.0f,
                               -0.0f,
                               1.0f / 60.0f,
                               0.05f,
                               0.1f,
                               1e-38f,
                               1e-45f,
                               3.4e38f,
                               -2.5f,
                               0.2f + 0.1f,
                               std::numeric_limits<float>::max(),
                               std::numeric_limits<float>::denorm_min()};
  std::uint32_t state = 12345;
  for (int i = 0; i < 20000; ++i) {
    state = state * 1664525u + 1013904223u;
    const float v = std::bit_cast<float>(state);
    if (std::isfinite(v)) values.push_back(v);
  }
  for (float v : values) {
    const std::string text = detail::resolvedFloat(v).dump();
    const float back = static_cast<float>(std::strtod(text.c_str(), nullptr));
    ASSERT_EQ(std::bit_cast<std::uint32_t>(back), std::bit_cast<std::uint32_t>(v)) << text;
  }
  // Short: the fewest digits that give the float back (not the double nearest the float).
  EXPECT_EQ(detail::resolvedFloat(0.05f).dump(), "0.05");
  EXPECT_EQ(detail::resolvedFloat(static_cast<float>(0.75 * 2 * 0.05)).dump(), "0.075");
  EXPECT_EQ(detail::resolvedFloat(1.0f / 60.0f).dump(), "0.016666668");
  EXPECT_EQ(detail::resolvedFloat(static_cast<float>(std::numbers::pi)).dump(), "3.1415927");
  EXPECT_EQ(detail::resolvedFloat(1e-45f).dump(), "1e-45");
  EXPECT_EQ(detail::resolvedFloat(-10.0f).dump(), "-10");
  EXPECT_EQ(detail::resolvedFloat(-0.0f).dump(), "-0.0");
  EXPECT_EQ(detail::resolvedNumber(0.1 + 0.2).dump(), "0.30000000000000004");  // Doubles keep every bit.
}

TEST(SceneResolve, RefusedFilesGiveTheLoadersMessage) {
  const auto messageOf = [](const auto& load) -> std::string {
    try {
      load();
    } catch (const SceneError& e) {
      return e.what();
    }
    return "no error";
  };
  for (const std::string& text :
       {std::string(R"({"format": "surge-scene-1", "name": "t", "world": {"dt": "1 / q"}})"),
        std::string(R"({"format": "surge-scene-1", "name": "t", "bodies": [{"colour": 1}]})"),
        std::string(R"({"format": "surge-scene-1", "name": "t", "particleSystem": {"radius": 0.05, "maxCount": 3},
                        "groups": [{"shape": {"type": "circle", "radius": 1}}]})")}) {
    const std::string loaded = messageOf([&] { (void)parseScene(text, "t.json"); });
    EXPECT_TRUE(loaded.rfind("t.json: ", 0) == 0) << loaded;
    EXPECT_EQ(messageOf([&] { (void)resolveSceneText(text, "t.json"); }), loaded);
  }
  EXPECT_EQ(messageOf([] {
              (void)resolveScene(sceneFile("dam_break"), {{"M", 1}});
            }),
            "dam_break.json: parameters: override of undeclared parameter \"M\" (declared: N)");
}

// ---- surge resolve ---------------------------------------------------------------------

TEST(ResolveCommand, PrintsTheResolvedText) {
  std::ostringstream out;
  EXPECT_EQ(cli::resolveCommand(sceneFile("dam_break").string(), {{"N", 2000}}, out), 0);
  EXPECT_EQ(out.str(), resolvedText("dam_break"));
}

TEST(ResolveCommand, ArgumentsAreParsed) {
  const auto parse = [](std::vector<std::string> args) {
    CLI::App app;
    const cli::Command command = cli::addResolveCommand(app);
    std::reverse(args.begin(), args.end());  // CLI11 takes them last first.
    app.parse(args);
    return command.app->parsed();
  };
  EXPECT_TRUE(parse({"resolve", "scene.json", "--set", "N=2000", "--set", "r=0.1"}));
  EXPECT_THROW(parse({"resolve"}), CLI::ParseError);                                // No scene: exit 2.
  EXPECT_THROW(parse({"resolve", "scene.json", "--set", "N"}), CLI::ParseError);    // Not NAME=VALUE.
  EXPECT_THROW(parse({"resolve", "scene.json", "--steps", "3"}), CLI::ParseError);  // Not an option of resolve.
}

}  // namespace
}  // namespace surge::scenes
