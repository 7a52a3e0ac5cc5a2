// The accurate-water preset (ParticleSystemDef, applyPreset): what it sets, that water
// under it keeps its volume at rest with pressure linear in depth, that bodies float at
// Archimedes' depth (boxes and circles, three densities, alone and side by side), sink when
// denser and hover when as dense, and that it gives the same bits on every thread count and
// kernel width. Each case also runs LiquidFun's model where that shows the test can fail.
#include <box2d/box2d.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "buoyancy.h"
#include "scene_file.h"
#include "scene_text.h"
#include "state_hash.h"
#include "surge/error.h"
#include "surge/particle_system.h"

namespace surge {
namespace {

using scenes::LoadedScene;

constexpr float kRadius = 0.05f;
constexpr double kStride = 0.075;  // The lattice pitch water is filled at (0.75 D).
constexpr float kTankWidth = 8.0f;
constexpr float kBodySize = 0.8f;

void report(const std::string& key, double value) {
  std::printf("[ MEASURED ] %s = %.6g\n", key.c_str(), value);
  ::testing::Test::RecordProperty(key, std::to_string(value));
}

// Water [0, W] x [0, depth] in an open box of Box2D edges, under the named preset.
LoadedScene tank(const char* preset, double depth, int threads = 2, float width = kTankWidth) {
  const std::string json = scenes::testing::scene(R"(
    "parameters": {"W": )" + std::to_string(width) + R"(, "H": )" + std::to_string(depth) + R"(},
    "world": {"gravity": [0, -10], "dt": "1/60", "particleIterations": 3, "threads": )" +
                                                  std::to_string(threads) + R"(},
    "particleSystem": {"radius": 0.05, "preset": ")" + preset + R"("},
    "groups": [{"shape": {"type": "box", "halfWidth": "W / 2 - 0.0375", "halfHeight": "H / 2",
                          "center": ["W / 2", "H / 2"]}, "flags": ["water"]}],
    "bodies": [{"type": "static", "fixtures": [
      {"shape": {"type": "edge", "vertices": [["W", 0], [0, 0]]}},
      {"shape": {"type": "edge", "vertices": [[0, 0], [0, "3 * H"]]}},
      {"shape": {"type": "edge", "vertices": [["W", "3 * H"], ["W", 0]]}}]}])");
  return scenes::parseScene(json, "tank.json");
}

void run(LoadedScene& scene, double seconds) {
  for (int k = 0; k < static_cast<int>(std::lround(seconds / scene.dt)); ++k) scene.step();
}

double waterLevel(const ParticleSystem& particles, double lo, double hi) {
  return validation::waterLevel(particles, lo, hi, kStride);
}

// The surface over the whole tank over its height at the lattice packing (N s^2 / W): 1 for
// water that kept the volume it was filled with.
double volumeKept(const ParticleSystem& particles) {
  const double lattice = particles.particleCount() * kStride * kStride / kTankWidth;  // Of tank()'s default width.
  return waterLevel(particles, 0.0, kTankWidth) / lattice;
}

b2Body* addBody(b2World& world, bool circle, b2Vec2 position, float density) {
  b2BodyDef bd;
  bd.type = b2_dynamicBody;
  bd.position = position;
  b2Body* body = world.CreateBody(&bd);
  b2PolygonShape box;
  box.SetAsBox(0.5f * kBodySize, 0.5f * kBodySize);
  b2CircleShape disc;
  disc.m_radius = 0.5f * kBodySize;
  b2FixtureDef fd;
  fd.shape = circle ? static_cast<const b2Shape*>(&disc) : static_cast<const b2Shape*>(&box);
  fd.density = density;
  body->CreateFixture(&fd);
  return body;
}

TEST(AccurateWater, PresetSetsItsTwoValuesAndLeavesTheRest) {
  ParticleSystemDef def;
  def.radius = 0.02f, def.viscousStrength = 0.4f;
  applyPreset(def, ModelPreset::kAccurateWater);
  EXPECT_EQ(def.pressureStrength, kAccurateWaterPressureStrength);
  EXPECT_EQ(def.bodyContactOffset, kAccurateWaterBodyContactOffset);
  EXPECT_EQ(def.radius, 0.02f);
  EXPECT_EQ(def.viscousStrength, 0.4f);
  applyPreset(def, ModelPreset::kLiquidFun);
  EXPECT_EQ(def.pressureStrength, ParticleSystemDef{}.pressureStrength);
  EXPECT_EQ(def.bodyContactOffset, 0.0f);
  EXPECT_THROW(applyPreset(def, static_cast<ModelPreset>(7)), Error);
  for (float bad : {-0.1f, 1.0f, NAN}) {
    ParticleSystemDef wrong;
    wrong.bodyContactOffset = bad;
    EXPECT_THROW(validate(wrong), Error) << bad;
  }
}

TEST(AccurateWater, SceneKeywordAppliesThePresetAndLaterKeysOverrideIt) {
  using scenes::testing::scene;
  const auto load = [](const std::string& particleSystem) {
    return scenes::parseScene(scene(R"("particleSystem": )" + particleSystem), "t.json").particles->def();
  };
  const ParticleSystemDef accurate = load(R"({"preset": "accurateWater"})");
  EXPECT_EQ(accurate.pressureStrength, kAccurateWaterPressureStrength);
  EXPECT_EQ(accurate.bodyContactOffset, kAccurateWaterBodyContactOffset);
  const ParticleSystemDef overridden = load(R"({"pressureStrength": 0.2, "preset": "accurateWater"})");
  EXPECT_EQ(overridden.pressureStrength, 0.2f);  // Wherever the key stands.
  EXPECT_EQ(overridden.bodyContactOffset, kAccurateWaterBodyContactOffset);
  EXPECT_EQ(load(R"({"preset": "liquidFun"})").pressureStrength, ParticleSystemDef{}.pressureStrength);
  const std::string refused = scenes::testing::errorOf(scene(R"("particleSystem": {"preset": "exact"})"));
  EXPECT_NE(refused.find("particleSystem.preset"), std::string::npos) << refused;
  EXPECT_NE(refused.find("accurateWater"), std::string::npos) << refused;
}

TEST(AccurateWater, SubmergedFractionOfSquaresAndCirclesAtAnyAngle) {
  b2World world({0.0f, 0.0f});
  for (const bool circle : {false, true}) {
    for (const float angle : {0.0f, 0.3f, 0.7853982f}) {
      b2Body* body = addBody(world, circle, {1.0f, 2.0f}, 1.0f);
      body->SetTransform(body->GetPosition(), angle);
      EXPECT_NEAR(validation::submergedFraction(*body, 2.0), 0.5, 1e-6);  // Through the centre.
      EXPECT_EQ(validation::submergedFraction(*body, 1.0), 0.0);          // Below it.
      EXPECT_NEAR(validation::submergedFraction(*body, 3.0), 1.0, 1e-6);  // Above it.
      world.DestroyBody(body);
    }
  }
  // An upright square a quarter under; a diamond (45 degrees) to a quarter of its height
  // holds 2 (h/2)^2 / 2 of its (h^2 / 2) area, h its diagonal: 1/8.
  b2Body* square = addBody(world, false, {0.0f, 0.0f}, 1.0f);
  EXPECT_NEAR(validation::submergedFraction(*square, -0.25 * kBodySize), 0.25, 1e-6);
  square->SetTransform({0.0f, 0.0f}, 0.7853982f);
  const double diagonal = std::sqrt(2.0) * kBodySize;
  EXPECT_NEAR(validation::submergedFraction(*square, -0.25 * diagonal), 0.125, 1e-5);
  // A circle to 1 - cos(60 degrees) of its radius: (pi/3 - sin(120 degrees)/2) / pi.
  b2Body* disc = addBody(world, true, {0.0f, 0.0f}, 1.0f);
  EXPECT_NEAR(validation::submergedFraction(*disc, -0.25 * kBodySize),
              (std::numbers::pi / 3.0 - 0.5 * std::sin(2.0 * std::numbers::pi / 3.0)) / std::numbers::pi, 1e-6);
}

// A 3 m layer settled 12 s: the preset keeps its volume within 3% (0.973, a narrow margin:
// the bits are fixed, the figure is in bench/README.md) and its surface still; LiquidFun's
// model loses about 30%.
TEST(AccurateWater, SettledLayerKeepsItsVolumeAndItsSurfaceStill) {
  for (const char* preset : {"accurateWater", "liquidFun"}) {
    SCOPED_TRACE(preset);
    LoadedScene scene = tank(preset, 3.0);
    run(scene, 10.0);
    double lowest = 1e9, highest = -1e9;
    for (int k = 0; k < 120; ++k) {  // The last 2 s.
      scene.step();
      const double level = waterLevel(*scene.particles, 0.0, kTankWidth);
      lowest = std::min(lowest, level), highest = std::max(highest, level);
    }
    const double kept = volumeKept(*scene.particles);
    report(std::string(preset) + ": settled surface over lattice height", kept);
    report(std::string(preset) + ": surface range over 2 s (m)", highest - lowest);
    if (std::string(preset) == "accurateWater") {
      EXPECT_GT(kept, 0.97);
      EXPECT_LT(kept, 1.03);
      EXPECT_LT(highest - lowest, 0.5 * 2.0 * kRadius);
    } else {
      EXPECT_LT(kept, 0.8);
    }
  }
}

// Pressure = pressureStrength p_c (w - 1): mean contact weight linear in depth means the
// pressure is hydrostatic. Layers 0.2 m thick from 0.3 m below the surface to 0.3 m above
// the floor.
TEST(AccurateWater, ContactWeightGrowsLinearlyWithDepth) {
  LoadedScene scene = tank("accurateWater", 3.0);
  run(scene, 10.0);
  const ParticleSystem& particles = *scene.particles;
  const double surface = waterLevel(particles, 0.0, kTankWidth);
  constexpr double kLayer = 0.2;
  const int layers = static_cast<int>((surface - 0.6) / kLayer);
  std::vector<double> sum(static_cast<std::size_t>(layers)), count(static_cast<std::size_t>(layers));
  const auto x = particles.positionX(), y = particles.positionY();
  const auto w = particles.weights();
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (x[i] < 0.5f || x[i] > kTankWidth - 0.5f) continue;  // Away from the side walls.
    const int layer = static_cast<int>((surface - 0.3 - y[i]) / kLayer);
    if (surface - 0.3 - y[i] < 0 || layer >= layers) continue;
    sum[static_cast<std::size_t>(layer)] += w[i], count[static_cast<std::size_t>(layer)] += 1;
  }
  // Least squares of mean weight against depth, and its R^2.
  double sd = 0, sw = 0, sdd = 0, sdw = 0;
  std::vector<double> depth, weight;
  for (int k = 0; k < layers; ++k) {
    ASSERT_GT(count[static_cast<std::size_t>(k)], 10) << "layer " << k;
    depth.push_back(0.3 + (k + 0.5) * kLayer);
    weight.push_back(sum[static_cast<std::size_t>(k)] / count[static_cast<std::size_t>(k)]);
  }
  const double n = static_cast<double>(layers);
  for (int k = 0; k < layers; ++k) sd += depth[k], sw += weight[k], sdd += depth[k] * depth[k], sdw += depth[k] * weight[k];
  const double slope = (n * sdw - sd * sw) / (n * sdd - sd * sd), intercept = (sw - slope * sd) / n;
  double residual = 0, total = 0;
  for (int k = 0; k < layers; ++k) {
    residual += std::pow(weight[k] - (intercept + slope * depth[k]), 2);
    total += std::pow(weight[k] - sw / n, 2);
  }
  const double r2 = 1.0 - residual / total;
  report("mean contact weight per metre of depth", slope);
  report("R^2 of mean contact weight against depth", r2);
  EXPECT_GT(slope, 0.0);
  EXPECT_GE(r2, 0.99);
  EXPECT_GE(layers, 8);
}

struct Floating {
  double fraction = 0;       // Mean submerged fraction of the bodies over the last 4 s.
  double highestBottom = 0;  // Highest bottom of a body over those 4 s (m).
};

double bottomOf(const b2Body* body) {
  b2AABB box;
  body->GetFixtureList()->GetShape()->ComputeAABB(&box, body->GetTransform(), 0);
  return box.lowerBound.y;
}

// `count` bodies side by side (1.2 body sizes apart) let down onto a 2 m layer settled 4 s,
// then 8 s of floating, the last 4 measured; density as a fraction of the water's. The tank
// is 8 m wide, or wider for a crowd.
Floating floatBodies(const char* preset, bool circle, double densityRatio, int count = 1) {
  const float width = std::max(kTankWidth, 1.2f * kBodySize * static_cast<float>(count) + 4.0f);
  LoadedScene scene = tank(preset, 2.0, 2, width);
  run(scene, 4.0);
  const double surface = waterLevel(*scene.particles, 0.0, width);
  std::vector<b2Body*> bodies;
  const float pitch = 1.2f * kBodySize;
  for (int k = 0; k < count; ++k) {
    const float x = 0.5f * width + (static_cast<float>(k) - 0.5f * static_cast<float>(count - 1)) * pitch;
    const float density = static_cast<float>(densityRatio) * scene.particles->def().density;
    bodies.push_back(addBody(*scene.world, circle, {x, static_cast<float>(surface) + 0.5f * kBodySize}, density));
  }
  run(scene, 4.0);
  Floating result;
  result.highestBottom = -1e9;
  const int steps = 240;
  for (int k = 0; k < steps; ++k) {
    scene.step();
    // The open water beside the bodies (a crowd's gaps hold water pushed up), a body size
    // wide, a few diameters clear of the outermost bodies.
    const double off = 0.5 * kBodySize + 0.2;
    const double left = bodies.front()->GetPosition().x - off, right = bodies.back()->GetPosition().x + off;
    const double level = 0.5 * (waterLevel(*scene.particles, left - kBodySize, left) +
                                waterLevel(*scene.particles, right, right + kBodySize));
    for (const b2Body* body : bodies) {
      result.fraction += validation::submergedFraction(*body, level) / (steps * static_cast<double>(bodies.size()));
      result.highestBottom = std::max(result.highestBottom, bottomOf(body));
    }
  }
  return result;
}

TEST(AccurateWater, BodiesFloatAtArchimedesDepth) {
  for (const bool circle : {false, true}) {
    for (const double ratio : {0.25, 0.5, 0.75}) {
      const std::string name = std::string(circle ? "circle" : "box") + " of density " + std::to_string(ratio);
      SCOPED_TRACE(name);
      const Floating f = floatBodies("accurateWater", circle, ratio);
      report(name + ": submerged fraction", f.fraction);
      EXPECT_NEAR(f.fraction, ratio, 0.05);
    }
  }
  // LiquidFun's model floats a half-density box far higher.
  const Floating liquidFun = floatBodies("liquidFun", false, 0.5);
  report("LiquidFun's model, box of density 0.5: submerged fraction", liquidFun.fraction);
  EXPECT_LT(liquidFun.fraction, 0.42);
}

TEST(AccurateWater, TenBodiesSideBySideFloatAtArchimedesDepth) {
  for (const bool circle : {false, true}) {
    SCOPED_TRACE(circle ? "circles" : "boxes");
    const Floating f = floatBodies("accurateWater", circle, 0.5, 10);
    report(std::string(circle ? "circles" : "boxes") + " side by side: mean submerged fraction", f.fraction);
    EXPECT_NEAR(f.fraction, 0.5, 0.05);
  }
}

TEST(AccurateWater, DenseBodySinksAndStaysOnTheFloor) {
  const Floating heavy = floatBodies("accurateWater", false, 1.5);
  report("density 1.5: highest bottom over the last 4 s (m)", heavy.highestBottom);
  EXPECT_LT(heavy.highestBottom, 0.1);  // On the floor (within a diameter) all along.
}

// A body as dense as the water, put in it half-way down, stays within 0.1 body sizes of
// where it is put for 5 s. It is held still for 2 s while the water closes the hole cut for
// it (released at once, it would ride that inflow 0.1-0.2 body sizes down in its first
// second and a half; bench/README.md, "Accurate water"). LiquidFun's model, whose water is
// denser, lifts it more than half a body size.
TEST(AccurateWater, BodyAsDenseAsTheWaterHoversWhereItIsPut) {
  for (const char* preset : {"accurateWater", "liquidFun"}) {
    for (const bool circle : {false, true}) {
      SCOPED_TRACE(std::string(preset) + (circle ? " circle" : " box"));
      LoadedScene scene = tank(preset, 2.0);
      run(scene, 4.0);
      const double surface = waterLevel(*scene.particles, 0.0, kTankWidth);
      const b2Vec2 start(0.5f * kTankWidth, static_cast<float>(0.5 * surface));
      // Into a hole a radius wider than the body (particles inside would be thrown out).
      const float hole = 0.5f * kBodySize + kRadius;
      const Shape room = circle ? Shape::circle({}, hole) : Shape::box(hole, hole);
      scene.particles->destroyParticlesInShape(room, Transform{{start.x, start.y}, 0.0f});
      b2Body* body = addBody(*scene.world, circle, start, scene.particles->def().density);
      body->SetType(b2_staticBody);  // Held while the water settles around it.
      run(scene, 2.0);
      body->SetType(b2_dynamicBody);
      double travel = 0;
      for (int k = 0; k < 300; ++k) {
        scene.step();
        travel = std::max(travel, double{(body->GetPosition() - start).Length()} / kBodySize);
      }
      report(std::string(preset) + (circle ? ", circle" : ", box") + " of the water's density: travel in 5 s (body sizes)",
             travel);
      if (std::string(preset) == "accurateWater") {
        EXPECT_LT(travel, 0.1);
      } else {
        EXPECT_GT(travel, 0.5);
      }
    }
  }
}

// Momentum exchange with a moving body: a circle of 7.8 times the water's density, 0.4 m
// across, shot at 8 m/s (below the speed cap, 18 m/s at these substeps) into a still block of
// water in zero gravity. Estimate: every slice of water it sweeps (mass density x diameter
// per metre) leaves at the body's speed, M dv = -v density B dx, so v = v0 exp(-density B x / M)
// after x metres. After a metre in the water the loss is within 30% of that estimate's.
TEST(AccurateWater, DenseBodyShotThroughWaterLosesSpeedAsItsSweptWaterPredicts) {
  const std::string json = scenes::testing::scene(R"(
    "world": {"gravity": [0, 0], "dt": "1/60", "particleIterations": 3, "threads": 2},
    "particleSystem": {"radius": 0.05, "preset": "accurateWater"},
    "groups": [{"shape": {"type": "box", "halfWidth": 4, "halfHeight": 1.5, "center": [4, 0]}, "flags": ["water"]}],
    "bodies": [{"type": "dynamic", "position": [-0.5, 0], "linearVelocity": [8, 0],
                "fixtures": [{"shape": {"type": "circle", "radius": 0.2}, "density": 7.8}]}])");
  LoadedScene scene = scenes::parseScene(json, "shot.json");
  const b2Body* body = scene.world->GetBodyList();
  while (body != nullptr && body->GetType() != b2_dynamicBody) body = body->GetNext();
  ASSERT_NE(body, nullptr);
  const double v0 = 8.0, diameter = 0.4, density = scene.particles->def().density;
  const double mass = body->GetMass(), entry = -0.5 * diameter;  // Its front reaches the water.
  for (int k = 0; k < 120 && body->GetPosition().x - entry < 1.0; ++k) scene.step();
  const double travelled = body->GetPosition().x - entry;
  ASSERT_GE(travelled, 1.0) << "the body stopped";
  const double predicted = v0 - v0 * std::exp(-density * diameter * travelled / mass);
  const double lost = v0 - body->GetLinearVelocity().x;
  report("speed lost over the first metre (m/s)", lost);
  report("swept-water estimate (m/s)", predicted);
  EXPECT_NEAR(lost, predicted, 0.3 * predicted);
}

TEST(AccurateWater, SameBitsOnEveryThreadCountAndKernelWidth) {
  std::vector<std::uint64_t> hashes;
  for (const int threads : {1, 2, 3}) {
    for (const bool simd : {true, false}) {
      if (threads == 3 && !simd) continue;
      LoadedScene scene = tank("accurateWater", 2.0, threads);
      scene.particles->setSimdEnabled(simd);
      addBody(*scene.world, false, {0.5f * kTankWidth, 2.6f}, 0.5f);
      run(scene, 1.0);
      hashes.push_back(scenes::sceneStateHash(*scene.particles, *scene.world));
    }
  }
  for (std::size_t k = 1; k < hashes.size(); ++k) EXPECT_EQ(hashes[k], hashes[0]) << "run " << k;
}

}  // namespace
}  // namespace surge
