// The JSON scene loader (tools/scene_file, docs/scene-format.md): every field reaches the
// built objects, defaults, parameters with overrides and derived expressions, and the
// refusals, each with its exact "FILE: PATH: problem" message. Shapes Box2D asserts on
// (shown by the death test to really abort the process) are refused, never built.
// Expected values are the file's own numbers or the documented defaults; expected particle
// counts are lattice points counted by hand.

#include <box2d/box2d.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "scene_file.h"
#include "surge/error.h"
#include "system_state.h"
#include "test_access.h"

namespace surge::scenes {
namespace {

using Overrides = std::map<std::string, double>;

// A minimal valid scene with `fields` (JSON members, comma-separated) added.
std::string scene(const std::string& fields = "") {
  return R"({"format": "surge-scene-1", "name": "t")" + (fields.empty() ? "" : ", " + fields) + "}";
}

// The message of the SceneError that parsing `json` (as "t.json") throws, or "no error".
std::string errorOf(const std::string& json, const Overrides& overrides = {}, int threads = 0) {
  try {
    parseScene(json, "t.json", overrides, threads);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "no error";
}

bool startsWith(const std::string& text, const std::string& prefix) { return text.rfind(prefix, 0) == 0; }

// Fixtures of a body, found by shape type (Box2D lists them newest first).
std::vector<const b2Fixture*> fixturesOf(const b2Body* body, b2Shape::Type type) {
  std::vector<const b2Fixture*> found;
  for (const b2Fixture* f = body->GetFixtureList(); f != nullptr; f = f->GetNext())
    if (f->GetType() == type) found.push_back(f);
  return found;
}

constexpr const char* kEverything = R"({
  "format": "surge-scene-1",
  "name": "everything",
  "description": "every field of the format",
  "parameters": {"r": 0.05, "L": 1},
  "derived": {"s": "0.1", "hw": "0.47 * L"},
  "world": {"gravity": [0.5, -9], "dt": "1/50", "velocityIterations": 6, "positionIterations": 2,
            "particleIterations": 4, "threads": 2},
  "particleSystem": {
    "radius": "r", "density": 1.5, "gravityScale": 0.9, "maxCount": 1000, "strictContactCheck": true,
    "destroyByAge": false, "lifetimeGranularity": 0.05, "pressureStrength": 0.06, "dampingStrength": 0.9,
    "elasticStrength": 0.3, "springStrength": 0.35, "viscousStrength": 0.4,
    "surfaceTensionPressureStrength": 0.21, "surfaceTensionNormalStrength": 0.22, "repulsiveStrength": 1.1,
    "powderStrength": 0.55, "ejectionStrength": 0.45, "staticPressureStrength": 0.25,
    "staticPressureRelaxation": 0.15, "staticPressureIterations": 5, "colorMixingStrength": 0.6
  },
  "groups": [
    {"shape": {"type": "box", "halfWidth": "hw", "halfHeight": 0.22, "center": [0.5, 0.25], "angle": 0},
     "position": [1, 0], "angle": 0, "linearVelocity": [1, 2], "angularVelocity": 0,
     "flags": ["water", "viscous"], "groupFlags": ["solid", "canBeEmpty"], "color": [10, 20, 30, 40],
     "stride": "s", "strength": 0.5, "lifetime": 0}
  ],
  "particles": [
    {"position": [5, 5], "velocity": [0.5, -0.5], "flags": ["powder"], "color": [1, 2, 3, 4], "lifetime": 2},
    {"position": [6, 5]}
  ],
  "bodies": [
    {"type": "static", "fixtures": [
      {"shape": {"type": "edge", "vertices": [[-5, 0], [5, 0]]}},
      {"shape": {"type": "chain", "vertices": [[-5, -1], [5, -1], [5, 9], [-5, 9]], "loop": true}},
      {"shape": {"type": "chain", "vertices": [[-4, -2], [4, -2], [4, -3]]}}
    ]},
    {"type": "dynamic", "position": [2, 3], "angle": 0.5, "linearVelocity": [0.25, -1], "angularVelocity": 0.75,
     "fixedRotation": true, "bullet": true, "fixtures": [
      {"shape": {"type": "box", "halfWidth": 0.2, "halfHeight": 0.1, "center": [0.1, 0], "angle": 0.3},
       "density": 2, "friction": 0.4, "restitution": 0.1, "isSensor": false,
       "filter": {"categoryBits": 2, "maskBits": 5, "groupIndex": -3}},
      {"shape": {"type": "polygon", "vertices": [[0, 0], [0.3, 0], [0, 0.3]]}, "density": 1}
    ]},
    {"type": "kinematic", "position": [-2, 3],
     "fixtures": [{"shape": {"type": "circle", "radius": 0.25, "center": [0.1, 0.2]}, "isSensor": true}]}
  ],
  "duration": 3.5,
  "bounds": {"lower": [-6, -4], "upper": [6, 10]},
  "observables": ["front", "surfaceHeight", "compression", "meanContactWeight", "kineticEnergy", "momentum",
                  "angularMomentum", "centerOfMass", "bodyPositions", "submergedFraction"]
})";

// ---- Building --------------------------------------------------------------------------

TEST(SceneFileBuild, EveryFieldReachesTheBuiltObjects) {
  const LoadedScene s = parseScene(kEverything, "everything.json");
  EXPECT_EQ(s.name, "everything");
  EXPECT_EQ(s.description, "every field of the format");

  // world
  EXPECT_FLOAT_EQ(s.dt, 0.02f);
  EXPECT_EQ(s.velocityIterations, 6);
  EXPECT_EQ(s.positionIterations, 2);
  EXPECT_EQ(s.particleIterations, 4);
  EXPECT_EQ(s.world->GetGravity().x, 0.5f);
  EXPECT_EQ(s.world->GetGravity().y, -9.0f);
  EXPECT_EQ(s.particles->threadCount(), 2);

  // particleSystem: every field, and gravity from world.gravity.
  const ParticleSystemDef& d = s.particles->def();
  EXPECT_FLOAT_EQ(d.radius, 0.05f);
  EXPECT_FLOAT_EQ(d.density, 1.5f);
  EXPECT_EQ(d.gravity.x, 0.5f);
  EXPECT_EQ(d.gravity.y, -9.0f);
  EXPECT_FLOAT_EQ(d.gravityScale, 0.9f);
  EXPECT_EQ(d.maxCount, 1000u);
  EXPECT_TRUE(s.bridge->options().strictContactCheck);
  EXPECT_FALSE(d.destroyByAge);
  EXPECT_FLOAT_EQ(d.lifetimeGranularity, 0.05f);
  EXPECT_FLOAT_EQ(d.pressureStrength, 0.06f);
  EXPECT_FLOAT_EQ(d.dampingStrength, 0.9f);
  EXPECT_FLOAT_EQ(d.elasticStrength, 0.3f);
  EXPECT_FLOAT_EQ(d.springStrength, 0.35f);
  EXPECT_FLOAT_EQ(d.viscousStrength, 0.4f);
  EXPECT_FLOAT_EQ(d.surfaceTensionPressureStrength, 0.21f);
  EXPECT_FLOAT_EQ(d.surfaceTensionNormalStrength, 0.22f);
  EXPECT_FLOAT_EQ(d.repulsiveStrength, 1.1f);
  EXPECT_FLOAT_EQ(d.powderStrength, 0.55f);
  EXPECT_FLOAT_EQ(d.ejectionStrength, 0.45f);
  EXPECT_FLOAT_EQ(d.staticPressureStrength, 0.25f);
  EXPECT_FLOAT_EQ(d.staticPressureRelaxation, 0.15f);
  EXPECT_EQ(d.staticPressureIterations, 5);
  EXPECT_FLOAT_EQ(d.colorMixingStrength, 0.6f);

  // The group: box [1.03, 1.97] x [0.03, 0.47] on the 0.1 lattice holds x = 1.1 .. 1.9
  // (9 columns) by y = 0.1 .. 0.4 (4 rows): 36 particles. Plus the 2 single particles.
  const ParticleSystem& p = *s.particles;
  ASSERT_EQ(p.particleCount(), 38u);
  ASSERT_EQ(p.groupCount(), 1u);
  int inGroup = 0;
  for (std::uint32_t i = 0; i < p.particleCount(); ++i) {
    if (p.groupSlots()[i] < 0) continue;
    ++inGroup;
    EXPECT_EQ(p.flags()[i], kViscousParticle);
    EXPECT_GT(p.positionX()[i], 1.0f);
    EXPECT_LT(p.positionX()[i], 2.0f);
    EXPECT_GT(p.positionY()[i], 0.0f);
    EXPECT_LT(p.positionY()[i], 0.5f);
    EXPECT_FLOAT_EQ(p.velocityX()[i], 1.0f);
    EXPECT_FLOAT_EQ(p.velocityY()[i], 2.0f);
    EXPECT_EQ(p.colors()[i], (Color{10, 20, 30, 40}));
    EXPECT_EQ(p.lifetime(p.handleAt(i)), 0.0f);
  }
  EXPECT_EQ(inGroup, 36);
  const auto& groups = detail::TestAccess::state(p).groups;
  ASSERT_FALSE(groups.empty());
  EXPECT_EQ(groups[0].groupFlags, kSolidParticleGroup | kParticleGroupCanBeEmpty);
  EXPECT_FLOAT_EQ(groups[0].strength, 0.5f);

  // The single particles.
  int singles = 0;
  for (std::uint32_t i = 0; i < p.particleCount(); ++i) {
    if (p.groupSlots()[i] >= 0) continue;
    ++singles;
    if (p.flags()[i] == kPowderParticle) {
      EXPECT_EQ(p.positionX()[i], 5.0f);
      EXPECT_EQ(p.positionY()[i], 5.0f);
      EXPECT_EQ(p.velocityX()[i], 0.5f);
      EXPECT_EQ(p.velocityY()[i], -0.5f);
      EXPECT_EQ(p.colors()[i], (Color{1, 2, 3, 4}));
      EXPECT_NEAR(p.lifetime(p.handleAt(i)), 2.0f, 0.05f);
    } else {
      EXPECT_EQ(p.flags()[i], 0u);
      EXPECT_EQ(p.positionX()[i], 6.0f);
      EXPECT_EQ(p.velocityX()[i], 0.0f);
      EXPECT_EQ(p.colors()[i], (Color{}));
      EXPECT_EQ(p.lifetime(p.handleAt(i)), 0.0f);
    }
  }
  EXPECT_EQ(singles, 2);

  // Bodies (Box2D lists them newest first).
  ASSERT_EQ(s.world->GetBodyCount(), 3);
  const b2Body* kinematic = s.world->GetBodyList();
  const b2Body* dynamic = kinematic->GetNext();
  const b2Body* ground = dynamic->GetNext();
  EXPECT_EQ(ground->GetType(), b2_staticBody);
  EXPECT_EQ(dynamic->GetType(), b2_dynamicBody);
  EXPECT_EQ(kinematic->GetType(), b2_kinematicBody);

  ASSERT_EQ(fixturesOf(ground, b2Shape::e_edge).size(), 1u);
  const auto* edge = static_cast<const b2EdgeShape*>(fixturesOf(ground, b2Shape::e_edge)[0]->GetShape());
  EXPECT_EQ(edge->m_vertex1.x, -5.0f);
  EXPECT_EQ(edge->m_vertex2.x, 5.0f);
  const auto chains = fixturesOf(ground, b2Shape::e_chain);
  ASSERT_EQ(chains.size(), 2u);
  // Newest first: the open chain (3 vertices), then the loop (4 + the repeated first).
  EXPECT_EQ(static_cast<const b2ChainShape*>(chains[0]->GetShape())->m_count, 3);
  EXPECT_EQ(static_cast<const b2ChainShape*>(chains[1]->GetShape())->m_count, 5);
  for (const b2Fixture* f = ground->GetFixtureList(); f != nullptr; f = f->GetNext()) {
    EXPECT_FLOAT_EQ(f->GetFriction(), 0.2f);  // Defaults.
    EXPECT_EQ(f->GetDensity(), 0.0f);
    EXPECT_EQ(f->GetRestitution(), 0.0f);
    EXPECT_FALSE(f->IsSensor());
    EXPECT_EQ(f->GetFilterData().categoryBits, 1);
    EXPECT_EQ(f->GetFilterData().maskBits, 0xFFFF);
    EXPECT_EQ(f->GetFilterData().groupIndex, 0);
  }

  EXPECT_EQ(dynamic->GetPosition().x, 2.0f);
  EXPECT_EQ(dynamic->GetPosition().y, 3.0f);
  EXPECT_FLOAT_EQ(dynamic->GetAngle(), 0.5f);
  // Box2D keeps the body's centre-of-mass velocity; the file gives the origin's.
  const b2Vec2 originVelocity = dynamic->GetLinearVelocityFromLocalPoint(b2Vec2(0, 0));
  EXPECT_NEAR(originVelocity.x, 0.25f, 1e-6f);
  EXPECT_NEAR(originVelocity.y, -1.0f, 1e-6f);
  EXPECT_EQ(dynamic->GetAngularVelocity(), 0.75f);
  EXPECT_TRUE(dynamic->IsFixedRotation());
  EXPECT_TRUE(dynamic->IsBullet());
  const auto polygons = fixturesOf(dynamic, b2Shape::e_polygon);
  ASSERT_EQ(polygons.size(), 2u);
  const b2Fixture* triangle = polygons[0];
  const b2Fixture* box = polygons[1];
  EXPECT_EQ(static_cast<const b2PolygonShape*>(triangle->GetShape())->m_count, 3);
  EXPECT_EQ(triangle->GetDensity(), 1.0f);
  const auto* boxShape = static_cast<const b2PolygonShape*>(box->GetShape());
  EXPECT_EQ(boxShape->m_count, 4);
  EXPECT_FLOAT_EQ(boxShape->m_centroid.x, 0.1f);
  // Half extents 0.2 x 0.1 rotated by 0.3 about (0.1, 0): vertex 1 is (0.2, -0.1) turned.
  EXPECT_NEAR(boxShape->m_vertices[1].x, 0.1f + 0.2f * std::cos(0.3f) + 0.1f * std::sin(0.3f), 1e-6f);
  EXPECT_EQ(box->GetDensity(), 2.0f);
  EXPECT_FLOAT_EQ(box->GetFriction(), 0.4f);
  EXPECT_FLOAT_EQ(box->GetRestitution(), 0.1f);
  EXPECT_FALSE(box->IsSensor());
  EXPECT_EQ(box->GetFilterData().categoryBits, 2);
  EXPECT_EQ(box->GetFilterData().maskBits, 5);
  EXPECT_EQ(box->GetFilterData().groupIndex, -3);

  EXPECT_EQ(kinematic->GetPosition().x, -2.0f);
  ASSERT_EQ(fixturesOf(kinematic, b2Shape::e_circle).size(), 1u);
  const b2Fixture* sensor = fixturesOf(kinematic, b2Shape::e_circle)[0];
  EXPECT_TRUE(sensor->IsSensor());
  const auto* circle = static_cast<const b2CircleShape*>(sensor->GetShape());
  EXPECT_EQ(circle->m_radius, 0.25f);
  EXPECT_EQ(circle->m_p.x, 0.1f);
  EXPECT_EQ(circle->m_p.y, 0.2f);

  // The rest.
  EXPECT_EQ(s.duration, 3.5);
  EXPECT_TRUE(s.hasBounds);
  EXPECT_EQ(s.boundsLower.x, -6.0f);
  EXPECT_EQ(s.boundsLower.y, -4.0f);
  EXPECT_EQ(s.boundsUpper.x, 6.0f);
  EXPECT_EQ(s.boundsUpper.y, 10.0f);
  EXPECT_EQ(s.observables.size(), 10u);
  EXPECT_EQ(s.observables.front(), "front");
  EXPECT_EQ(s.observables.back(), "submergedFraction");
  EXPECT_EQ(s.parameters.at("r"), 0.05);
  EXPECT_EQ(s.parameters.at("hw"), 0.47);
  ASSERT_NE(s.bridge, nullptr);
  EXPECT_EQ(s.particles->bodyCoupling(), s.bridge.get());
}

TEST(SceneFileBuild, AbsentFieldsTakeTheDocumentedDefaults) {
  LoadedScene s = parseScene(scene(), "t.json");
  EXPECT_EQ(s.name, "t");
  EXPECT_EQ(s.description, "");
  EXPECT_EQ(s.dt, 1.0f / 60.0f);
  EXPECT_EQ(s.velocityIterations, 8);
  EXPECT_EQ(s.positionIterations, 3);
  EXPECT_EQ(s.particleIterations, 0);
  EXPECT_EQ(s.duration, 10.0);
  EXPECT_FALSE(s.hasBounds);
  EXPECT_TRUE(s.observables.empty());
  EXPECT_TRUE(s.parameters.empty());
  ASSERT_NE(s.world, nullptr);
  EXPECT_EQ(s.world->GetBodyCount(), 0);
  EXPECT_EQ(s.world->GetGravity().y, -10.0f);
  EXPECT_EQ(s.particles->particleCount(), 0u);
  EXPECT_EQ(s.particles->threadCount(), 1);

  const ParticleSystemDef defaults;
  const ParticleSystemDef& d = s.particles->def();
  EXPECT_EQ(d.radius, defaults.radius);
  EXPECT_EQ(d.density, defaults.density);
  EXPECT_EQ(d.gravity.x, 0.0f);
  EXPECT_EQ(d.gravity.y, -10.0f);
  EXPECT_EQ(d.gravityScale, defaults.gravityScale);
  EXPECT_EQ(d.maxCount, kSceneParticleBudget) << "a scene without maxCount has the loader's budget";
  EXPECT_EQ(s.bridge->options().strictContactCheck, box2d::BridgeOptions{}.strictContactCheck);
  EXPECT_EQ(d.destroyByAge, defaults.destroyByAge);
  EXPECT_EQ(d.lifetimeGranularity, defaults.lifetimeGranularity);
  EXPECT_EQ(d.pressureStrength, defaults.pressureStrength);
  EXPECT_EQ(d.dampingStrength, defaults.dampingStrength);
  EXPECT_EQ(d.staticPressureIterations, defaults.staticPressureIterations);
  EXPECT_EQ(d.colorMixingStrength, defaults.colorMixingStrength);

  // A body with defaults: static at the origin; a fixture with Box2D's defaults but friction 0.2.
  s = parseScene(scene(R"("bodies": [{"fixtures": [{"shape": {"type": "circle", "radius": 1}}]}])"), "t.json");
  ASSERT_EQ(s.world->GetBodyCount(), 1);
  const b2Body* body = s.world->GetBodyList();
  EXPECT_EQ(body->GetType(), b2_staticBody);
  EXPECT_EQ(body->GetPosition().x, 0.0f);
  EXPECT_FALSE(body->IsFixedRotation());
  EXPECT_FALSE(body->IsBullet());
  EXPECT_FLOAT_EQ(body->GetFixtureList()->GetFriction(), 0.2f);
  s.step();  // Runs with the bridge.
}

TEST(SceneFileBuild, ThreadsArgumentReplacesWorldThreads) {
  EXPECT_EQ(parseScene(scene(R"("world": {"threads": 2})"), "t.json").particles->threadCount(), 2);
  EXPECT_EQ(parseScene(scene(R"("world": {"threads": 2})"), "t.json", {}, 3).particles->threadCount(), 3);
}

TEST(SceneFileBuild, StepsWithBodiesCoupled) {
  // A water block over a static ground edge and a dynamic box: after a second, the water
  // rests on the ground (the bridge keeps it there) and the box has fallen onto it.
  LoadedScene s = parseScene(R"({
    "format": "surge-scene-1", "name": "steps",
    "particleSystem": {"radius": 0.05},
    "world": {"particleIterations": 3},
    "groups": [{"shape": {"type": "box", "halfWidth": 0.5, "halfHeight": 0.25, "center": [0, 0.3]}}],
    "bodies": [
      {"fixtures": [{"shape": {"type": "edge", "vertices": [[-3, 0], [3, 0]]}}]},
      {"type": "dynamic", "position": [0, 1.5],
       "fixtures": [{"shape": {"type": "box", "halfWidth": 0.1, "halfHeight": 0.1}, "density": 0.5}]}
    ]})", "steps.json");
  const b2Body* box = s.world->GetBodyList();
  ASSERT_EQ(box->GetType(), b2_dynamicBody);
  const std::uint32_t count = s.particles->particleCount();
  // x = -0.45 .. 0.45 (13 columns of 0.075) by y = 0.075 .. 0.525 (7 rows).
  ASSERT_EQ(count, 91u);
  for (int k = 0; k < 60; ++k) s.step();
  EXPECT_NEAR(s.particles->time(), 1.0, 1e-4);
  EXPECT_EQ(s.particles->particleCount(), count);
  float lowest = 1e9f;
  for (std::uint32_t i = 0; i < count; ++i) lowest = std::min(lowest, s.particles->positionY()[i]);
  EXPECT_GT(lowest, 0.0f);
  EXPECT_LT(box->GetPosition().y, 1.4f);
  EXPECT_GT(box->GetPosition().y, 0.0f);
}

TEST(SceneFileBuild, LoadSceneNamesMessagesByFileName) {
  const auto dir = std::filesystem::temp_directory_path() / "surge_scene_file_test";
  std::filesystem::create_directories(dir);
  const auto good = dir / "good.json";
  std::ofstream(good) << scene(R"("parameters": {"N": 4})");
  const LoadedScene s = loadScene(good, {{"N", 8}}, 2);
  EXPECT_EQ(s.parameters.at("N"), 8.0);
  EXPECT_EQ(s.particles->threadCount(), 2);

  const auto bad = dir / "bad.json";
  std::ofstream(bad) << scene(R"("duration": -1)");
  try {
    loadScene(bad);
    ADD_FAILURE() << "no error";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()), "bad.json: duration: must be > 0");
  }
  try {
    loadScene(dir / "missing.json");
    ADD_FAILURE() << "no error";
  } catch (const SceneError& e) {
    EXPECT_TRUE(startsWith(e.what(), "missing.json: cannot open ")) << e.what();
  }
  std::filesystem::remove_all(dir);
}

// ---- Parameters and expressions --------------------------------------------------------

constexpr const char* kParametric = R"({
  "format": "surge-scene-1", "name": "p",
  "parameters": {"N": 200, "r": 0.05},
  "derived": {"s": "0.75 * 2 * r", "w": "sqrt(N / 2) * s", "h": "2 * w"},
  "particleSystem": {"radius": "r"},
  "groups": [{"shape": {"type": "box", "halfWidth": "w / 2", "halfHeight": "h / 2", "center": ["w / 2", "h / 2"]},
              "stride": "s"}],
  "duration": "h"
})";

TEST(SceneFileExpressions, ParametersDerivedAndOverrides) {
  LoadedScene s = parseScene(kParametric, "p.json");
  EXPECT_EQ(s.parameters.size(), 5u);
  EXPECT_EQ(s.parameters.at("N"), 200.0);
  EXPECT_DOUBLE_EQ(s.parameters.at("s"), 0.075);
  EXPECT_DOUBLE_EQ(s.parameters.at("w"), 10.0 * 0.075);
  EXPECT_DOUBLE_EQ(s.parameters.at("h"), 20.0 * 0.075);
  EXPECT_DOUBLE_EQ(s.duration, 1.5);
  // Block [0, 0.75] x [0, 1.5] on the 0.075 lattice: 11 x 21 points (boundary included).
  EXPECT_EQ(s.particles->particleCount(), 11u * 21u);

  s = parseScene(kParametric, "p.json", {{"N", 800}, {"r", 0.1}});
  EXPECT_EQ(s.parameters.at("N"), 800.0);
  EXPECT_DOUBLE_EQ(s.parameters.at("s"), 0.15);
  EXPECT_DOUBLE_EQ(s.parameters.at("w"), 20.0 * 0.15);
  EXPECT_FLOAT_EQ(s.particles->def().radius, 0.1f);
  EXPECT_EQ(s.particles->particleCount(), 21u * 41u);
}

// muparser refuses names over 100 characters by throwing its own exception type (not a
// std::exception): the loader refuses them first, by name.
TEST(SceneFileExpressions, NamesLongerThanMuparsersLimitAreRefused) {
  const std::string longest(100, 'n'), tooLong(101, 'n');
  EXPECT_EQ(errorOf(scene(R"("parameters": {")" + longest + R"(": 1})")), "no error");
  EXPECT_EQ(errorOf(scene(R"("parameters": {")" + tooLong + R"(": 1})")),
            "t.json: parameters." + tooLong + ": a name of 101 characters is longer than 100, muparser's limit");
  EXPECT_EQ(errorOf(scene(R"("derived": {")" + tooLong + R"(": "1"})")),
            "t.json: derived." + tooLong + ": a name of 101 characters is longer than 100, muparser's limit");
}

TEST(SceneFileExpressions, MuparserFunctionsAndConstants) {
  const LoadedScene s = parseScene(scene(R"J("parameters": {"a": 3},
      "derived": {"p": "_pi", "q": "2^3 + sqrt(16)", "m": "min(a, 2) + max(a, 5)", "t": "sin(0) + cos(0)",
                  "n": "-(a - 1) * (a + 1) / 4"})J"), "t.json");
  EXPECT_DOUBLE_EQ(s.parameters.at("p"), 3.14159265358979323846);
  EXPECT_EQ(s.parameters.at("q"), 12.0);
  EXPECT_EQ(s.parameters.at("m"), 7.0);
  EXPECT_EQ(s.parameters.at("t"), 1.0);
  EXPECT_EQ(s.parameters.at("n"), -2.0);
}

TEST(SceneFileExpressions, BadExpressionsAreRefusedWithTheirPath) {
  // An unknown name: muparser's message follows the path and the expression.
  const std::string unknown = errorOf(scene(R"("parameters": {"N": 4}, "derived": {"w": "sqrt(N / 2) * q"})"));
  EXPECT_TRUE(startsWith(unknown, "t.json: derived.w: bad expression \"sqrt(N / 2) * q\": ")) << unknown;
  EXPECT_NE(unknown.find("\"q\""), std::string::npos) << unknown;
  const std::string syntax = errorOf(scene(R"("groups": [{"shape": {"type": "circle", "radius": "(1 +"}}])"));
  EXPECT_TRUE(startsWith(syntax, "t.json: groups[0].shape.radius: bad expression \"(1 +\": ")) << syntax;
  // A derived name is only visible after its definition.
  const std::string order = errorOf(scene(R"("derived": {"a": "b + 1", "b": "2"})"));
  EXPECT_TRUE(startsWith(order, "t.json: derived.a: bad expression \"b + 1\": ")) << order;

  EXPECT_EQ(errorOf(scene(R"("duration": "1 / 0")")), "t.json: duration: bad expression \"1 / 0\": the value inf is not finite");
  EXPECT_EQ(errorOf(scene(R"("parameters": {"N": 4}, "duration": "N = 3")")),
            "t.json: duration: bad expression \"N = 3\": assignments are not allowed");
  EXPECT_EQ(errorOf(scene(R"("duration": "1, 2")")),
            "t.json: duration: bad expression \"1, 2\": one value expected, the expression has 2");
  EXPECT_EQ(errorOf(scene(R"("parameters": {"sin": 1})")),
            "t.json: parameters.sin: \"sin\" is the name of a built-in function");
  EXPECT_EQ(errorOf(scene(R"("parameters": {"2x": 1})")),
            "t.json: parameters.2x: \"2x\" is not a valid name (letters, digits and _, not starting with a digit)");
  EXPECT_EQ(errorOf(scene(R"("parameters": {"a": 1}, "derived": {"a": "2"})")),
            "t.json: derived.a: \"a\" is already defined");
  EXPECT_EQ(errorOf(scene(R"("parameters": {"a": "1 + 1"})")),
            "t.json: parameters.a: must be a number (expressions go in \"derived\"), not a string");
}

TEST(SceneFileExpressions, OverrideOfAnUndeclaredParameterIsRefused) {
  EXPECT_EQ(errorOf(kParametric, {{"M", 1}}),
            "t.json: parameters: override of undeclared parameter \"M\" (declared: N, r)");
  // Derived values are not parameters.
  EXPECT_EQ(errorOf(kParametric, {{"w", 1}}),
            "t.json: parameters: override of undeclared parameter \"w\" (declared: N, r)");
  EXPECT_EQ(errorOf(scene(), {{"N", 1}}), "t.json: parameters: override of undeclared parameter \"N\" (declared: none)");
  EXPECT_EQ(errorOf(kParametric, {{"N", INFINITY}}), "t.json: parameters: override of \"N\" is not finite");
}

// ---- Refusals --------------------------------------------------------------------------

TEST(SceneFileErrors, UnknownFieldsAnywhere) {
  EXPECT_EQ(errorOf(scene(R"("groups": [{"shape": {"type": "circle", "radus": 1}}])")),
            "t.json: groups[0].shape.radus: unknown field");
  EXPECT_EQ(errorOf(scene(R"("colour": 1)")), "t.json: colour: unknown field");
  EXPECT_EQ(errorOf(scene(R"("a\nb": 1)")), "t.json: a b: unknown field");  // Still one line.
  EXPECT_EQ(errorOf(scene(R"("world": {"dt": 0.01, "substeps": 2})")), "t.json: world.substeps: unknown field");
  EXPECT_EQ(errorOf(scene(R"("particleSystem": {"gravity": [0, 1]})")), "t.json: particleSystem.gravity: unknown field");
  EXPECT_EQ(errorOf(scene(R"("bodies": [{}, {"fixtures": [{"shape": {"type": "circle", "radius": 1}},
                                                         {"shape": {"type": "circle", "radius": 1},
                                                          "filter": {"maskbits": 1}}]}])")),
            "t.json: bodies[1].fixtures[1].filter.maskbits: unknown field");
  // A field of another shape type is unknown for this one.
  EXPECT_EQ(errorOf(scene(R"("groups": [{"shape": {"type": "box", "halfWidth": 1, "halfHeight": 1, "radius": 1}}])")),
            "t.json: groups[0].shape.radius: unknown field");
}

TEST(SceneFileErrors, WrongTypes) {
  EXPECT_EQ(errorOf(scene(R"("world": {"dt": true})")),
            "t.json: world.dt: must be a number or an expression string, not a boolean");
  EXPECT_EQ(errorOf(scene(R"("groups": {})")), "t.json: groups: must be an array, not an object");
  EXPECT_EQ(errorOf(scene(R"("world": [])")), "t.json: world: must be an object, not an array");
  EXPECT_EQ(errorOf(scene(R"("bodies": [{"position": [1]}])")),
            "t.json: bodies[0].position: must have 2 elements [x, y], not 1");
  EXPECT_EQ(errorOf(scene(R"("bodies": [{"position": [1, null]}])")),
            "t.json: bodies[0].position[1]: must be a number or an expression string, not null");
  EXPECT_EQ(errorOf(scene(R"("bodies": [{"bullet": 1}])")), "t.json: bodies[0].bullet: must be true or false, not a number");
  EXPECT_EQ(errorOf(R"({"format": "surge-scene-1", "name": 3})"), "t.json: name: must be a string, not a number");
  EXPECT_EQ(errorOf("[]"), "t.json: (top level): must be an object, not an array");
  EXPECT_EQ(errorOf(scene(R"("particleSystem": {"maxCount": 10.5})")),
            "t.json: particleSystem.maxCount: must be an integer, not 10.5");
  EXPECT_EQ(errorOf(scene(R"("groups": [{"shape": {"type": "circle", "radius": 1}, "color": [1, 2, 3, 256]}])")),
            "t.json: groups[0].color[3]: must be in [0, 255], not 256");
  EXPECT_EQ(errorOf(scene(R"("groups": [{"shape": {"type": "circle", "radius": 1}, "color": [1, 2, 3]}])")),
            "t.json: groups[0].color: must have 4 elements [r, g, b, a], not 3");
  EXPECT_EQ(errorOf(scene(R"("bodies": [{"fixtures": [{"shape": {"type": "circle", "radius": 1},
                                                       "filter": {"categoryBits": 65536}}]}])")),
            "t.json: bodies[0].fixtures[0].filter.categoryBits: must be in [0, 65535], not 65536");
  EXPECT_EQ(errorOf(scene(R"("particleSystem": {"radius": 1e39})")),
            "t.json: particleSystem.radius: 1e+39 is out of the float range");
}

TEST(SceneFileErrors, MissingRequiredFields) {
  EXPECT_EQ(errorOf(R"({"format": "surge-scene-1"})"), "t.json: name: missing required field");
  EXPECT_EQ(errorOf(R"({"name": "t"})"), "t.json: format: missing required field");
  EXPECT_EQ(errorOf(R"({"format": "surge-scene-2", "name": "t", "new": 1})"),
            "t.json: format: unsupported format \"surge-scene-2\" (this loader reads \"surge-scene-1\")");
  EXPECT_EQ(errorOf(scene(R"("groups": [{"position": [0, 0]}])")), "t.json: groups[0].shape: missing required field");
  EXPECT_EQ(errorOf(scene(R"("groups": [{"shape": {"radius": 1}}])")),
            "t.json: groups[0].shape.type: missing required field");
  EXPECT_EQ(errorOf(scene(R"("groups": [{"shape": {"type": "box", "halfWidth": 1}}])")),
            "t.json: groups[0].shape.halfHeight: missing required field");
  EXPECT_EQ(errorOf(scene(R"("particles": [{"velocity": [0, 0]}])")),
            "t.json: particles[0].position: missing required field");
  EXPECT_EQ(errorOf(scene(R"("bounds": {"lower": [0, 0]})")), "t.json: bounds.upper: missing required field");
  EXPECT_EQ(errorOf(scene(R"("bodies": [{"fixtures": [{"density": 1}]}])")),
            "t.json: bodies[0].fixtures[0].shape: missing required field");
}

TEST(SceneFileErrors, RangesAndNames) {
  EXPECT_EQ(errorOf(scene(R"("groups": [{"shape": {"type": "circle", "radius": 1}},
                                        {"shape": {"type": "circle", "radius": -0.5}}])")),
            "t.json: groups[1].shape.radius: must be > 0");
  EXPECT_EQ(errorOf(scene(R"("groups": [{"shape": {"type": "box", "halfWidth": 0, "halfHeight": 1}}])")),
            "t.json: groups[0].shape.halfWidth: must be > 0");
  EXPECT_EQ(errorOf(scene(R"("world": {"dt": 0})")), "t.json: world.dt: must be > 0");
  EXPECT_EQ(errorOf(scene(R"("world": {"particleIterations": 2000})")),
            "t.json: world.particleIterations: must be in [0, 1024], not 2000");
  EXPECT_EQ(errorOf(scene(R"("groups": [{"shape": {"type": "circle", "radius": 1}, "stride": -1}])")),
            "t.json: groups[0].stride: must be >= 0");
  EXPECT_EQ(errorOf(scene(R"("bodies": [{"fixtures": [{"shape": {"type": "circle", "radius": 1}, "friction": -1}]}])")),
            "t.json: bodies[0].fixtures[0].friction: must be >= 0");
  // The engine validates the particle system; its message lands on the field.
  EXPECT_EQ(errorOf(scene(R"("particleSystem": {"radius": -1})")),
            "t.json: particleSystem.radius: must be within [1e-6, 1e3] m (kMinRadius, kMaxRadius)");
  EXPECT_EQ(errorOf(scene(R"("particleSystem": {"pressureStrength": -1})")),
            "t.json: particleSystem.pressureStrength: must be within [0, 1e4] (kMaxStrength)");
  EXPECT_EQ(errorOf(scene(), {}, 300), "t.json: threads override: must be in [1, 256]");
  // The engine refuses a group (here: capacity); the message names the group.
  const std::string capacity = errorOf(scene(R"("particleSystem": {"radius": 0.05, "maxCount": 10},
      "groups": [{"shape": {"type": "box", "halfWidth": 1, "halfHeight": 1}}])"));
  EXPECT_TRUE(startsWith(capacity, "t.json: groups[0]: particle capacity exceeded")) << capacity;

  EXPECT_EQ(errorOf(scene(R"("groups": [{"shape": {"type": "square"}}])")),
            "t.json: groups[0].shape.type: unknown shape type \"square\" (valid: box, circle, polygon, edge, chain)");
  EXPECT_EQ(errorOf(scene(R"("bodies": [{"type": "Dynamic"}])")),
            "t.json: bodies[0].type: unknown body type \"Dynamic\" (valid: static, kinematic, dynamic)");
  EXPECT_EQ(errorOf(scene(R"("observables": ["front", "speed"])")),
            "t.json: observables[1]: unknown observable \"speed\" (valid: front, surfaceHeight, compression, "
            "meanContactWeight, kineticEnergy, momentum, angularMomentum, centerOfMass, bodyPositions, "
            "submergedFraction)");
  EXPECT_EQ(errorOf(scene(R"("observables": ["front", "front"])")), "t.json: observables[1]: \"front\" is listed twice");
  EXPECT_EQ(errorOf(scene(R"("bounds": {"lower": [0, 0], "upper": [1, 0]})")),
            "t.json: bounds: lower must be below upper in x and in y");
  EXPECT_EQ(errorOf(R"({"format": "surge-scene-1", "name": ""})"), "t.json: name: must not be empty");
}

TEST(SceneFileErrors, UnknownFlags) {
  EXPECT_EQ(errorOf(scene(R"("groups": [{"shape": {"type": "circle", "radius": 1}, "flags": ["water", "watr"]}])")),
            "t.json: groups[0].flags[1]: unknown particle flag \"watr\" (valid: water, zombie, wall, spring, "
            "elastic, viscous, powder, tensile, colorMixing, destructionListener, barrier, staticPressure, "
            "reactive, repulsive, fixtureContactListener, particleContactListener, fixtureContactFilter, "
            "particleContactFilter)");
  EXPECT_EQ(errorOf(scene(R"("groups": [{"shape": {"type": "circle", "radius": 1}, "groupFlags": ["Rigid"]}])")),
            "t.json: groups[0].groupFlags[0]: unknown group flag \"Rigid\" (valid: solid, rigid, canBeEmpty)");
  EXPECT_EQ(errorOf(scene(R"("particles": [{"position": [0, 0], "flags": "wall"}])")),
            "t.json: particles[0].flags: must be an array of particle flag names, not a string");
}

TEST(SceneFileErrors, ShapesBox2DWouldAssertOnAreRefused) {
  const auto body = [](const std::string& shape) {
    return scene(R"("bodies": [{"type": "dynamic", "fixtures": [{"density": 1, "shape": )" + shape + "}]}]");
  };
  // All collinear (Box2D: degenerate hull).
  const std::string collinear = errorOf(body(R"({"type": "polygon", "vertices": [[0, 0], [1, 0], [2, 0]]})"));
  EXPECT_TRUE(startsWith(collinear, "t.json: bodies[0].fixtures[0].shape: polygon: ")) << collinear;
  EXPECT_NE(collinear.find("collinear"), std::string::npos) << collinear;
  // Vertices Box2D would weld together (fewer than 3 left).
  EXPECT_EQ(errorOf(body(R"({"type": "polygon", "vertices": [[0, 0], [0.002, 0], [0, 0.002]]})")),
            "t.json: bodies[0].fixtures[0].shape.vertices[1]: is closer than b2_linearSlop (0.005 m) to vertices[0]");
  // A sliver: vertices far apart, area too small for Box2D's centroid.
  EXPECT_EQ(errorOf(body(R"({"type": "polygon", "vertices": [[0, 0], [1, 0], [0.5, 0.00002]]})")),
            "t.json: bodies[0].fixtures[0].shape: area 1e-05 m^2 is too small for Box2D (at least "
            "b2_linearSlop^2 = 2.5e-05 m^2)");
  // Non-convex: Box2D would silently take the hull.
  const std::string concave =
      errorOf(body(R"({"type": "polygon", "vertices": [[0, 0], [2, 0], [2, 2], [1, 0.5], [0, 2]]})"));
  EXPECT_TRUE(startsWith(concave, "t.json: bodies[0].fixtures[0].shape: polygon: ")) << concave;
  EXPECT_NE(concave.find("convex"), std::string::npos) << concave;
  EXPECT_EQ(errorOf(body(R"({"type": "polygon", "vertices": [[1, 0], [0.77, 0.64], [0.17, 0.98], [-0.5, 0.87],
                                                             [-0.94, 0.34], [-0.94, -0.34], [-0.5, -0.87],
                                                             [0.17, -0.98], [0.77, -0.64]]})")),
            "t.json: bodies[0].fixtures[0].shape.vertices: a body polygon has at most 8 vertices "
            "(b2_maxPolygonVertices), not 9");
  EXPECT_EQ(errorOf(body(R"({"type": "polygon", "vertices": [[0, 0], [1, 0]]})")),
            "t.json: bodies[0].fixtures[0].shape.vertices: must have at least 3 vertices, not 2");
  EXPECT_EQ(errorOf(body(R"({"type": "box", "halfWidth": 1, "halfHeight": 0.001})")),
            "t.json: bodies[0].fixtures[0].shape: box too small for Box2D: its sides must be at least "
            "b2_linearSlop (0.005 m)");
  EXPECT_EQ(errorOf(body(R"({"type": "chain", "vertices": [[0, 0], [1, 0], [1.001, 0], [2, 1]]})")),
            "t.json: bodies[0].fixtures[0].shape.vertices[2]: is not more than b2_linearSlop (0.005 m) from "
            "vertices[1]");
  EXPECT_EQ(errorOf(body(R"({"type": "chain", "loop": true, "vertices": [[0, 0], [1, 0], [1, 1], [0.001, 0]]})")),
            "t.json: bodies[0].fixtures[0].shape.vertices[3]: is not more than b2_linearSlop (0.005 m) from "
            "vertices[0] (closing the loop)");
  EXPECT_EQ(errorOf(body(R"({"type": "chain", "loop": true, "vertices": [[0, 0], [1, 0]]})")),
            "t.json: bodies[0].fixtures[0].shape.vertices: must have at least 3 vertices, not 2");
  EXPECT_EQ(errorOf(body(R"({"type": "edge", "vertices": [[0, 0], [0, 0.001]]})")),
            "t.json: bodies[0].fixtures[0].shape.vertices[1]: is not more than b2_linearSlop (0.005 m) from "
            "vertices[0]");
  EXPECT_EQ(errorOf(body(R"({"type": "edge", "vertices": [[0, 0], [1, 0], [2, 0]]})")),
            "t.json: bodies[0].fixtures[0].shape.vertices: an edge has exactly 2 vertices, not 3");
  // The same schema for particle groups: a polygon of more than 8 vertices is fine there.
  const LoadedScene s = parseScene(
      scene(R"("particleSystem": {"radius": 0.05}, "groups": [{"shape": {"type": "polygon", "vertices":
        [[1, 0], [0.77, 0.64], [0.17, 0.98], [-0.5, 0.87], [-0.94, 0.34], [-0.94, -0.34], [-0.5, -0.87],
         [0.17, -0.98], [0.77, -0.64]]}}])"),
      "t.json");
  EXPECT_GT(s.particles->particleCount(), 100u);
}

// Why the loader checks shapes itself: the Debian libbox2d keeps its asserts, and these
// inputs abort the process inside Box2D.
void setCollinearPolygon() {
  const b2Vec2 collinear[3] = {b2Vec2(0, 0), b2Vec2(1, 0), b2Vec2(2, 0)};
  b2PolygonShape polygon;
  polygon.Set(collinear, 3);
}

void createChainOfCloseVertices() {
  const b2Vec2 close[3] = {b2Vec2(0, 0), b2Vec2(1, 0), b2Vec2(1.001f, 0)};
  b2ChainShape chain;
  chain.CreateChain(close, 3, b2Vec2(-1, 0), b2Vec2(2, 0));
}

TEST(SceneFileDeathTest, Box2DAbortsOnTheShapesTheLoaderRefuses) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(setCollinearPolygon(), "");
  EXPECT_DEATH(createChainOfCloseVertices(), "");
}

TEST(SceneFileErrors, InvalidJsonNamesLineAndColumn) {
  const std::string text = "{\n  \"format\": \"surge-scene-1\",\n  \"name\": oops\n}\n";
  const std::string message = errorOf(text);
  EXPECT_TRUE(startsWith(message, "t.json: line 3, column 11: invalid JSON: syntax error while parsing value"))
      << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  const std::string truncated = errorOf("{\"format\": \"surge-scene-1\",\n\"name\": \"t\"");
  EXPECT_TRUE(startsWith(truncated, "t.json: line 2, column 12: invalid JSON: ")) << truncated;
  const std::string empty = errorOf("");
  EXPECT_TRUE(startsWith(empty, "t.json: line 1, column 1: invalid JSON: ")) << empty;
  // nlohmann gives no position for an overflowing number; the path is tracked instead.
  EXPECT_EQ(errorOf(scene(R"("bodies": [{}, {"position": [0, 1e400]}])")),
            "t.json: bodies[1].position[1]: invalid JSON: number overflow parsing '1e400'");
  EXPECT_EQ(errorOf(scene(R"("world": {"dt": 0.1, "dt": 0.2})")), "t.json: world.dt: duplicate field");
  EXPECT_EQ(errorOf(scene(R"("bodies": [{}, {"fixtures": [{}, {"density": 1, "density": 2}]}])")),
            "t.json: bodies[1].fixtures[1].density: duplicate field");
}

// The loader's limits (docs/scene-format.md, "Limits"), each refused up front by name.
TEST(SceneFileErrors, LimitsAreRefusedByName) {
  // Nesting: 32 levels are allowed (the file itself is one), 33 are not.
  auto nested = [](int levels) { return scene(R"("description": )" + std::string(levels, '[') + std::string(levels, ']')); };
  EXPECT_NE(errorOf(nested(31)).find("description: must be a string"), std::string::npos) << errorOf(nested(31));
  const std::string deep = errorOf(nested(32));
  EXPECT_NE(deep.find("nested deeper than 32 levels, the limit of a scene file"), std::string::npos) << deep;
  EXPECT_TRUE(startsWith(deep, "t.json: description[0][0]")) << deep;
  // A million levels are refused as fast, without building them.
  EXPECT_NE(errorOf(nested(1000000)).find("nested deeper than 32 levels"), std::string::npos);
  // Size: one byte over the limit.
  const std::string big = scene(R"("description": ")" + std::string(kMaxSceneFileBytes, 'a') + "\"");
  EXPECT_EQ(errorOf(big), "t.json: " + std::to_string(big.size()) +
                              " bytes, over the limit of 67108864 bytes (64 MiB) for a scene file");
  // An emitter's particles per step.
  const std::string emitter = R"("emitters": [{"position": [0, 0], "shape": {"type": "box", "halfWidth": 0.1,
      "halfHeight": 0.1}, "rate": RATE}])";
  auto withRate = [&](const std::string& rate) {
    std::string fields = emitter;
    fields.replace(fields.find("RATE"), 4, rate);
    return scene(R"("world": {"dt": 0.01}, )" + fields);
  };
  EXPECT_EQ(errorOf(withRate("1e7")), "no error");
  // Particles: a file without maxCount has the loader's budget, refused by name before the
  // group's 28 million points exist; with a maxCount of its own, that is the limit.
  const std::string huge = R"("groups": [{"shape": {"type": "box", "halfWidth": 200, "halfHeight": 200}}])";
  EXPECT_EQ(errorOf(scene(R"("particleSystem": {"radius": 0.05}, )" + huge)),
            "t.json: groups[0]: particle capacity exceeded: 0 + the group's points > 4194304 (the budget of a scene "
            "file without particleSystem.maxCount; set it for more)");
  EXPECT_EQ(errorOf(scene(R"("particleSystem": {"radius": 0.05, "maxCount": 5000000}, )" + huge)),
            "t.json: groups[0]: particle capacity exceeded: 0 + the group's points > 5000000");
  EXPECT_EQ(errorOf(withRate("2e7")), "t.json: emitters[0].rate: 20000000 particles per second is 200000 per step of "
                                      "0.01 s, over the limit of 100000 per step");
}

}  // namespace
}  // namespace surge::scenes
