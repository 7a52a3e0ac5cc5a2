// Sleep (ParticleSystemDef::enableSleep): a settled tank falls asleep and its steps then run
// no stage and change nothing; every kind of change wakes it (API calls, a force, a body
// that moves, turns or is moved, a pour), and what happens next matches the same scene
// without sleep; what keeps a system awake (lifetimes, a body it holds up); the bits do
// not depend on the thread count or the kernel width.
#include <box2d/box2d.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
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
constexpr float kDiameter = 2.0f * kRadius;
constexpr double kStride = 0.075;
constexpr float kTankWidth = 3.0f;
constexpr float kBodySize = 0.4f;

void report(const std::string& key, double value) {
  std::printf("[ MEASURED ] %s = %.6g\n", key.c_str(), value);
  ::testing::Test::RecordProperty(key, std::to_string(value));
}

// A 0.6 m layer of water in an open box of Box2D edges, 3 m wide; with sleep or without.
LoadedScene tank(bool sleep, int threads = 2, const std::string& extraBodies = "") {
  const std::string json = scenes::testing::scene(R"(
    "parameters": {"W": )" + std::to_string(kTankWidth) + R"(, "H": 0.6},
    "world": {"gravity": [0, -10], "dt": "1/60", "particleIterations": 3, "threads": )" +
                                                  std::to_string(threads) + R"(},
    "particleSystem": {"radius": 0.05, "enableSleep": )" + (sleep ? "true" : "false") + R"(},
    "groups": [{"shape": {"type": "box", "halfWidth": "W / 2 - 0.0375", "halfHeight": "H / 2",
                          "center": ["W / 2", "H / 2"]}, "flags": ["water"]}],
    "bodies": [{"type": "static", "fixtures": [
      {"shape": {"type": "edge", "vertices": [["W", 0], [0, 0]]}},
      {"shape": {"type": "edge", "vertices": [[0, 0], [0, "4 * H"]]}},
      {"shape": {"type": "edge", "vertices": [["W", "4 * H"], ["W", 0]]}}]})" +
                                              extraBodies + "]");
  return scenes::parseScene(json, "tank.json");
}

int stepsOf(const LoadedScene& scene, double seconds) { return static_cast<int>(std::lround(seconds / scene.dt)); }

void run(LoadedScene& scene, double seconds) {
  for (int k = 0; k < stepsOf(scene, seconds); ++k) scene.step();
}

// Steps until the particles sleep; the seconds that took, or infinity after `limit`.
double runUntilAsleep(LoadedScene& scene, double limit = 20.0) {
  for (int k = 0; k < stepsOf(scene, limit); ++k) {
    scene.step();
    if (scene.particles->asleep()) return (k + 1) * scene.dt;
  }
  return INFINITY;
}

std::uint32_t stageRuns(const ParticleSystem& s) {
  std::uint32_t runs = 0;
  for (const StageFigures& stage : s.profile().stages) runs += stage.runs;
  return runs;
}

double surface(const ParticleSystem& s) { return validation::waterLevel(s, 0.0, kTankWidth, kStride); }

ParticleDef particleAt(Vec2 position) {
  ParticleDef def;
  def.position = position;
  return def;
}

b2Body* dropBox(b2World& world, b2Vec2 position) {
  b2BodyDef bd;
  bd.type = b2_dynamicBody, bd.position = position;
  b2Body* body = world.CreateBody(&bd);
  b2PolygonShape box;
  box.SetAsBox(0.5f * kBodySize, 0.5f * kBodySize);
  body->CreateFixture(&box, 0.5f);
  return body;
}

TEST(Sleep, ASettledTankFallsAsleepAndItsStepsRunNoStageAndChangeNothing) {
  LoadedScene scene = tank(true);
  ParticleSystem& s = *scene.particles;
  const double fellAsleep = runUntilAsleep(scene);
  report("sleep_tank_seconds_to_sleep", fellAsleep);
  ASSERT_LT(fellAsleep, 20.0) << "the settled tank never fell asleep";
  EXPECT_EQ(s.profile().sleepingParticles, s.particleCount());
  EXPECT_EQ(s.profile().awakeParticles, 0u);
  for (std::uint32_t i = 0; i < s.particleCount(); ++i) {
    ASSERT_EQ(s.velocityX()[i], 0.0f);
    ASSERT_EQ(s.velocityY()[i], 0.0f);
  }
  const std::uint64_t hash = scenes::sceneStateHash(s, *scene.world);
  const double time = s.time();
  run(scene, 2.0);
  EXPECT_TRUE(s.asleep());
  EXPECT_EQ(stageRuns(s), 0u) << "a sleeping system's step runs no stage";
  EXPECT_EQ(s.profile().sleepingParticles, s.particleCount());
  EXPECT_EQ(scenes::sceneStateHash(s, *scene.world), hash) << "nothing moved";
  EXPECT_NEAR(s.time() - time, 2.0, 1e-4) << "its time goes on";

  // The same scene without sleep never sleeps, and its steps run the stages.
  LoadedScene awake = tank(false);
  run(awake, fellAsleep + 1.0);
  EXPECT_FALSE(awake.particles->asleep());
  EXPECT_GT(stageRuns(*awake.particles), 0u);
  EXPECT_EQ(awake.particles->profile().awakeParticles, awake.particles->particleCount());
  EXPECT_EQ(awake.particles->profile().sleepingParticles, 0u);
}

TEST(Sleep, EveryChangeThroughTheApiWakesIt) {
  LoadedScene scene = tank(true);
  ParticleSystem& s = *scene.particles;
  // Two small groups on the water, for joining and splitting.
  const Shape small = Shape::box(0.1f, 0.1f);
  ParticleGroupDef springs;
  springs.shape = &small, springs.flags = kSpringParticle, springs.position = {0.5f, 0.8f};
  const GroupHandle left = s.createGroup(springs);
  springs.position = {2.5f, 0.8f};
  const GroupHandle right = s.createGroup(springs);
  ASSERT_LT(runUntilAsleep(scene), 20.0);
  const ParticleHandle one = s.handleAt(s.particleCount() / 2);
  const Vec2 at = s.position(one);
  const Vec2 far[] = {{1.5f, 1.6f}, {1.6f, 1.6f}};
  const Shape corner = Shape::box(0.05f, 0.05f);
  const std::vector<std::pair<const char*, std::function<void()>>> changes = {
      {"setVelocity", [&] { s.setVelocity(one, {0.5f, 0.0f}); }},
      {"setPosition", [&] { s.setPosition(one, {at.x, at.y + 0.001f}); }},
      {"applyLinearImpulse", [&] { s.applyLinearImpulse(one, {0.0f, 1e-4f}); }},
      {"applyForce", [&] { s.applyForce(one, {0.0f, 1e-3f}); }},
      {"setGravity", [&] { s.setGravity({0.0f, -10.5f}); }},
      {"setGravityScale", [&] { s.setGravityScale(0.95f); }},
      {"setDamping", [&] { s.setDamping(0.9f); }},
      {"setRadius", [&] { s.setRadius(0.0501f); }},
      {"setDensity", [&] { s.setDensity(1.01f); }},
      {"setDestroyByAge", [&] { s.setDestroyByAge(false); }},
      {"setStaticPressureIterations", [&] { s.setStaticPressureIterations(4); }},
      {"setDef", [&] { s.setDef(s.def()); }},
      {"setFlags", [&] { s.setFlags(one, kViscousParticle); }},
      {"setStuckThreshold", [&] { s.setStuckThreshold(2); }},
      {"createParticle", [&] { s.createParticle(particleAt({1.5f, 1.5f})); }},
      {"createParticles", [&] {
         ParticleBatchDef batch;
         batch.positions = far;
         s.createParticles(batch);
       }},
      {"createGroup", [&] {
         ParticleGroupDef g;
         g.shape = &small, g.position = {1.0f, 1.5f};
         s.createGroup(g);
       }},
      {"destroyParticle", [&] { s.destroyParticle(s.handleAt(0)); }},
      {"destroyParticlesInShape", [&] { s.destroyParticlesInShape(corner, Transform{{0.05f, 0.05f}, 0.0f}); }},
      {"joinGroups", [&] { s.joinGroups(left, right); }},
      {"splitGroup", [&] { s.splitGroup(left); }},
      {"destroyGroup", [&] { s.destroyGroup(left); }},
      {"setParticleContactFilter", [&] { s.setParticleContactFilter({}); }},
      {"setBodyCoupling", [&] { s.setBodyCoupling(scene.bridge.get()); }},
      {"wake", [&] { s.wake(); }},
  };
  for (const auto& [name, change] : changes) {
    ASSERT_LT(runUntilAsleep(scene), 20.0) << "after " << name;
    change();
    EXPECT_FALSE(s.asleep()) << name;
    scene.step();
    EXPECT_GT(stageRuns(s), 0u) << name << ": the next step is an ordinary one";
  }
}

TEST(Sleep, ABodyMovedTurnedOrChangedWithoutAVelocityWakesTheParticles) {
  // A bar above the water, touching none of it: Box2D edits that give it no velocity.
  LoadedScene scene = tank(true, 2, R"(, {"type": "static", "position": [1.5, 2.0],
      "fixtures": [{"shape": {"type": "box", "halfWidth": 0.3, "halfHeight": 0.02}}]})");
  b2Body* bar = nullptr;
  for (b2Body* b = scene.world->GetBodyList(); b != nullptr; b = b->GetNext())
    if (b->GetPosition().y > 1.9f) bar = b;
  ASSERT_NE(bar, nullptr);
  b2Fixture* made = nullptr;
  const std::vector<std::pair<const char*, std::function<void()>>> edits = {
      {"moved", [&] { bar->SetTransform(bar->GetPosition() + b2Vec2(0.01f, 0.0f), bar->GetAngle()); }},
      {"turned in place", [&] { bar->SetTransform(bar->GetPosition(), bar->GetAngle() + 0.3f); }},
      {"fixture made", [&] {
         b2CircleShape disc;
         disc.m_radius = 0.05f;
         made = bar->CreateFixture(&disc, 0.0f);
       }},
      {"filter changed", [&] {
         b2Filter filter = made->GetFilterData();
         filter.groupIndex = -3;
         made->SetFilterData(filter);
       }},
      {"fixture destroyed", [&] { bar->DestroyFixture(made); }},
  };
  for (const auto& [name, edit] : edits) {
    ASSERT_LT(runUntilAsleep(scene), 20.0) << "before " << name;
    scene.step();
    ASSERT_EQ(stageRuns(*scene.particles), 0u) << "still asleep before " << name;
    edit();
    scene.step();
    EXPECT_GT(stageRuns(*scene.particles), 0u) << name << " wakes the particles";
  }
}

// The worst distance, over 2 s, between a box dropped into a tank the moment it fell asleep
// and the same drop into the same tank without sleep (the tank's own motion then).
double boxDropSeparation(float linearSleepTolerance, bool& wokeOnTheFirstStep, bool& floats) {
  LoadedScene sleeping = tank(true), awake = tank(false);
  ParticleSystemDef def = sleeping.particles->def();
  def.linearSleepTolerance = linearSleepTolerance;
  sleeping.particles->setDef(def);
  const double fellAsleep = runUntilAsleep(sleeping, 30.0);
  EXPECT_LT(fellAsleep, 30.0);
  run(awake, fellAsleep);
  const b2Vec2 from(0.3f * kTankWidth, 1.2f);
  b2Body* intoSleeping = dropBox(*sleeping.world, from);
  b2Body* intoAwake = dropBox(*awake.world, from);
  double worst = 0.0;
  for (int k = 0; k < stepsOf(sleeping, 2.0); ++k) {
    sleeping.step(), awake.step();
    if (k == 0) wokeOnTheFirstStep = stageRuns(*sleeping.particles) > 0;
    worst = std::max(worst, double{(intoSleeping->GetPosition() - intoAwake->GetPosition()).Length()});
  }
  floats = !sleeping.particles->asleep() && intoSleeping->GetPosition().y < from.y - kBodySize &&
           intoSleeping->GetPosition().y > 0.5f * kBodySize;
  return worst / kBodySize;
}

TEST(Sleep, ABoxDroppedIntoASleepingTankFallsAsIntoAnAwakeOne) {
  // Falling asleep stops the water's residual motion (below linearSleepTolerance), and the
  // splash and the floating box's drift magnify any difference: at the default tolerance
  // the paths part by about a tenth of the box, as a 1 mm/s nudge to one particle of the
  // awake tank does by half that. With the tolerance 0.002 m/s the tank is nearer rest.
  bool woke = false, floats = false;
  const double atDefault = boxDropSeparation(ParticleSystemDef{}.linearSleepTolerance, woke, floats);
  report("sleep_box_drop_separation_body_sizes_default_tolerance", atDefault);
  EXPECT_TRUE(woke) << "a falling body wakes the particles before it reaches them";
  EXPECT_TRUE(floats) << "the box fell into the water and floats, and the water stays awake";
  EXPECT_LT(atDefault, 0.25);
  const double atStrict = boxDropSeparation(0.002f, woke, floats);
  report("sleep_box_drop_separation_body_sizes_tolerance_0.002", atStrict);
  EXPECT_TRUE(woke && floats);
  EXPECT_LT(atStrict, 0.1);
}

TEST(Sleep, AKinematicPaddleWakesTheTankAndPushesWaterFromItsFirstStep) {
  // A paddle standing in the water, still while the tank falls asleep, then driven.
  LoadedScene scene = tank(true, 2, R"(, {"type": "kinematic", "position": [1.5, 0.4],
      "fixtures": [{"shape": {"type": "box", "halfWidth": 0.05, "halfHeight": 0.4}}]})");
  ParticleSystem& s = *scene.particles;
  ASSERT_LT(runUntilAsleep(scene), 20.0);
  b2Body* paddle = nullptr;
  for (b2Body* b = scene.world->GetBodyList(); b != nullptr; b = b->GetNext())
    if (b->GetType() == b2_kinematicBody) paddle = b;
  ASSERT_NE(paddle, nullptr);
  paddle->SetLinearVelocity({1.0f, 0.0f});
  scene.step();
  EXPECT_FALSE(s.asleep());
  double pushed = 0.0;  // Rightward velocity of the water just right of the paddle.
  int inside = 0;
  for (std::uint32_t i = 0; i < s.particleCount(); ++i) {
    const float x = s.positionX()[i], y = s.positionY()[i];
    const float px = paddle->GetPosition().x;
    if (x > px + 0.05f && x < px + 0.05f + 2.0f * kDiameter && y < 0.5f) pushed += s.velocityX()[i];
    if (std::fabs(x - px) < 0.05f - 0.01f && y < 0.8f) ++inside;
  }
  EXPECT_GT(pushed, 0.0) << "the water ahead of the paddle moves with it";
  for (int k = 0; k < 30; ++k) {
    scene.step();
    const float px = paddle->GetPosition().x;
    for (std::uint32_t i = 0; i < s.particleCount(); ++i)
      if (std::fabs(s.positionX()[i] - px) < 0.05f - 0.01f && s.positionY()[i] < 0.8f) ++inside;
  }
  EXPECT_EQ(inside, 0) << "no particle inside the paddle";
}

TEST(Sleep, ABodyTurningFasterThanTheToleranceWakesTheParticles) {
  // A kinematic bar turning slowly above the water, touching none of it.
  const std::string bar = R"(, {"type": "kinematic", "position": [1.5, 2.0], "motion": {"angularVelocity": 0.1},
      "fixtures": [{"shape": {"type": "box", "halfWidth": 0.3, "halfHeight": 0.02}}]})";
  LoadedScene scene = tank(true, 2, bar);
  EXPECT_EQ(runUntilAsleep(scene, 6.0), INFINITY) << "0.1 rad/s is above the default 2 degrees per second";
  ParticleSystemDef def = scene.particles->def();
  def.angularSleepTolerance = 0.2f;
  scene.particles->setDef(def);
  EXPECT_LT(runUntilAsleep(scene), 20.0) << "below a tolerance of 0.2 rad/s it sleeps";
}

TEST(Sleep, LifetimesAndABodyHeldUpKeepTheParticlesAwake) {
  {
    LoadedScene scene = tank(true);
    ParticleDef mortal = particleAt({1.5f, 0.2f});
    mortal.lifetime = 100.0f;
    scene.particles->createParticle(mortal);
    EXPECT_EQ(runUntilAsleep(scene, 8.0), INFINITY) << "a lifetime runs out on time only if the system steps";
  }
  {
    LoadedScene scene = tank(true);
    dropBox(*scene.world, {0.5f * kTankWidth, 0.8f});
    EXPECT_EQ(runUntilAsleep(scene, 8.0), INFINITY) << "asleep, the water would let the floating box sink";
  }
}

TEST(Sleep, WaterPouredOntoSleepingWaterStaysOnIt) {
  LoadedScene scene = tank(true);
  ParticleSystem& s = *scene.particles;
  ASSERT_LT(runUntilAsleep(scene), 20.0);
  const double before = surface(s);
  const std::uint32_t settled = s.particleCount();
  const Shape block = Shape::box(0.3f, 0.3f);
  ParticleGroupDef pour;
  pour.shape = &block, pour.position = {1.5f, 1.4f};
  s.createGroup(pour);
  EXPECT_FALSE(s.asleep());
  run(scene, 3.0);
  int below = 0;
  for (std::uint32_t i = 0; i < s.particleCount(); ++i) below += s.positionY()[i] < 0.0f;
  EXPECT_EQ(below, 0);
  const double added = (s.particleCount() - settled) * kStride * kStride / kTankWidth;
  report("sleep_pour_surface_rise_m", surface(s) - before);
  EXPECT_GT(surface(s) - before, 0.5 * added) << "the poured water lies on top";
}

TEST(Sleep, ASleepingTankKeepsTheAwakeTanksSurfaceOverAMinute) {
  LoadedScene sleeping = tank(true), awake = tank(false);
  double worst = 0.0;
  for (int k = 0; k < stepsOf(sleeping, 60.0); ++k) {
    sleeping.step(), awake.step();
    if (k % 60 == 59 && k > 600) worst = std::max(worst, std::fabs(surface(*sleeping.particles) - surface(*awake.particles)));
  }
  report("sleep_tank_surface_difference_d", worst / kDiameter);
  EXPECT_TRUE(sleeping.particles->asleep());
  EXPECT_LT(worst, 0.5 * kDiameter);
  EXPECT_EQ(sleeping.particles->particleCount(), awake.particles->particleCount()) << "nothing escapes";
}

TEST(Sleep, ASymmetricColumnSettlesAndSleepsOnItsCentreLine) {
  LoadedScene scene = tank(true);
  ParticleSystem& s = *scene.particles;
  ASSERT_LT(runUntilAsleep(scene), 20.0);
  const Shape column = Shape::box(0.2f, 0.5f);
  ParticleGroupDef pour;
  pour.shape = &column, pour.position = {0.5f * kTankWidth, 1.6f};
  const GroupHandle g = s.createGroup(pour);
  ASSERT_LT(runUntilAsleep(scene), 30.0);
  double sum = 0.0;
  for (std::uint32_t i = 0; i < s.particleCount(); ++i) sum += s.positionX()[i];
  const double centre = sum / s.particleCount();
  report("sleep_column_centre_offset_d", (centre - 0.5 * kTankWidth) / kDiameter);
  EXPECT_NEAR(centre, 0.5 * kTankWidth, 0.5 * kDiameter);
  EXPECT_TRUE(s.isValid(g));
}

TEST(Sleep, SameBitsOnAnyThreadCountAndKernelWidth) {
  std::uint64_t reference = 0;
  double reference_time = 0.0;
  for (const int threads : {1, 2, 3}) {
    for (const bool simd : {true, false}) {
      LoadedScene scene = tank(true, threads);
      scene.particles->setSimdEnabled(simd);
      const double slept = runUntilAsleep(scene);
      ASSERT_LT(slept, 20.0);
      const std::uint64_t hash = scenes::sceneStateHash(*scene.particles, *scene.world);
      if (reference == 0) {
        reference = hash, reference_time = slept;
      } else {
        EXPECT_EQ(hash, reference) << threads << " threads, simd " << simd;
        EXPECT_EQ(slept, reference_time) << threads << " threads, simd " << simd;
      }
    }
  }
}

TEST(Sleep, ThresholdsAreValidated) {
  for (const auto& [name, edit] : std::vector<std::pair<std::string, std::function<void(ParticleSystemDef&)>>>{
           {"linearSleepTolerance", [](ParticleSystemDef& d) { d.linearSleepTolerance = 0.0f; }},
           {"maxSleepSpeed", [](ParticleSystemDef& d) { d.maxSleepSpeed = NAN; }},
           {"angularSleepTolerance", [](ParticleSystemDef& d) { d.angularSleepTolerance = -1.0f; }},
           {"timeToSleep", [](ParticleSystemDef& d) { d.timeToSleep = INFINITY; }},
       }) {
    ParticleSystemDef def;
    edit(def);
    try {
      validate(def);
      ADD_FAILURE() << name << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}


}  // namespace
}  // namespace surge
