// Scene files through the C API: every bundled scene, loaded and stepped with
// surge_world_step_scene, gives the state hash of the C++ loader (`surge run`'s) after the
// same steps; and the loader's refusals come back as statuses with its messages.
#include "scene_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "capi_world.h"
#include "state_hash.h"
#include "surge/surge.h"

namespace surge::capi_test {
namespace {

constexpr int kSteps = 30;

std::vector<std::filesystem::path> bundledScenes() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(SURGE_SCENE_DIR))
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(CApiSceneFile, EveryBundledSceneGivesTheCppHash) {
  const std::vector<std::filesystem::path> files = bundledScenes();
  ASSERT_GE(files.size(), 8u);
  for (const auto& file : files) {
    SCOPED_TRACE(file.filename().string());
    scenes::LoadedScene cpp = scenes::loadScene(file, {}, 2);
    for (int k = 0; k < kSteps; ++k) cpp.step();

    surge_scene_def def = surge_default_scene_def();
    def.thread_count = 2;
    surge_world_id world{};
    ASSERT_EQ(surge_scene_load(file.string().c_str(), &def, &world), SURGE_OK) << surge_last_error();
    surge_scene_info info;
    ASSERT_EQ(surge_world_get_scene_info(world, &info), SURGE_OK);
    EXPECT_EQ(info.name, cpp.name);
    EXPECT_EQ(info.time_step, cpp.dt);
    EXPECT_EQ(info.emitter_count, cpp.emitters.size());
    EXPECT_EQ(info.motion_count, cpp.motions.size());
    uint32_t bodies = 0;
    ASSERT_EQ(surge_world_get_body_count(world, &bodies), SURGE_OK);
    EXPECT_EQ(bodies, static_cast<uint32_t>(cpp.world->GetBodyCount()));
    for (int k = 0; k < kSteps; ++k) ASSERT_EQ(surge_world_step_scene(world), SURGE_OK) << surge_last_error();
    uint64_t hash = 0;
    ASSERT_EQ(surge_world_get_state_hash(world, &hash), SURGE_OK);
    EXPECT_EQ(hash, scenes::sceneStateHash(*cpp.particles, *cpp.world));
    EXPECT_EQ(surge_world_destroy(world), SURGE_OK);
  }
}

// The loader's bridge options (here strictContactCheck) survive into the C API world. The
// scene has water on a floor where six more edges meet, so particles there touch more than
// the 4 fixtures the strict check keeps.
TEST(CApiSceneFile, KeepsTheLoadersBridgeOptions) {
  const auto sceneText = [](bool strict) {
    std::string edges = R"({"shape": {"type": "edge", "vertices": [[-1, 0], [1, 0]]}})";
    for (const int degrees : {200, 225, 250, 290, 315, 340}) {
      const double a = degrees * 3.14159265358979 / 180.0;
      edges += R"(, {"shape": {"type": "edge", "vertices": [[0, 0], [)" + std::to_string(0.5 * std::cos(a)) + ", " +
               std::to_string(0.5 * std::sin(a)) + "]]}}";
    }
    return std::string(R"({"format": "surge-scene-1", "name": "junction", "particleSystem": {"radius": 0.05, )") +
           R"("strictContactCheck": )" + (strict ? "true" : "false") +
           R"(}, "groups": [{"shape": {"type": "box", "halfWidth": 0.3, "halfHeight": 0.2, "center": [0, 0.25]}}],)" +
           R"( "bodies": [{"type": "static", "fixtures": [)" + edges + "]}]}";
  };
  const std::string strict = sceneText(true), loose = sceneText(false);
  scenes::LoadedScene cpp = scenes::parseScene(strict, "strict.json");
  scenes::LoadedScene cppLoose = scenes::parseScene(loose, "loose.json");
  ASSERT_TRUE(cpp.bridge->options().strictContactCheck);
  const surge_scene_def def = surge_default_scene_def();
  surge_world_id world{};
  ASSERT_EQ(surge_scene_parse(strict.data(), strict.size(), "strict.json", &def, &world), SURGE_OK)
      << surge_last_error();
  for (int k = 0; k < kSteps; ++k) {
    cpp.step();
    cppLoose.step();
    ASSERT_EQ(surge_world_step_scene(world), SURGE_OK) << surge_last_error();
  }
  uint64_t hash = 0;
  ASSERT_EQ(surge_world_get_state_hash(world, &hash), SURGE_OK);
  EXPECT_EQ(hash, scenes::sceneStateHash(*cpp.particles, *cpp.world));
  // The option makes a difference in this scene, so a world that dropped it would differ.
  EXPECT_NE(hash, scenes::sceneStateHash(*cppLoose.particles, *cppLoose.world));
  EXPECT_EQ(surge_world_destroy(world), SURGE_OK);
}

TEST(CApiSceneFile, OverridesAndParsedText) {
  const std::filesystem::path file = std::filesystem::path(SURGE_SCENE_DIR) / "boat.json";
  scenes::LoadedScene cpp = scenes::loadScene(file, {{"A", 0.1}});
  for (int k = 0; k < 10; ++k) cpp.step();
  const char* names[] = {"A"};
  const double values[] = {0.1};
  surge_scene_def def = surge_default_scene_def();
  def.override_names = names;
  def.override_values = values;
  def.override_count = 1;
  surge_world_id world{};
  ASSERT_EQ(surge_scene_load(file.string().c_str(), &def, &world), SURGE_OK) << surge_last_error();
  for (int k = 0; k < 10; ++k) ASSERT_EQ(surge_world_step_scene(world), SURGE_OK) << surge_last_error();
  uint64_t hash = 0;
  ASSERT_EQ(surge_world_get_state_hash(world, &hash), SURGE_OK);
  EXPECT_EQ(hash, scenes::sceneStateHash(*cpp.particles, *cpp.world));

  // The scene's bodies have handles, in file order; destroying the scripted one drops its motion.
  uint32_t count = 0;
  ASSERT_EQ(surge_world_get_bodies(world, nullptr, 0, &count), SURGE_OK);
  std::vector<surge_body_id> bodies(count);
  ASSERT_EQ(surge_world_get_bodies(world, bodies.data(), count, &count), SURGE_OK);
  surge_scene_info info;
  ASSERT_EQ(surge_world_get_scene_info(world, &info), SURGE_OK);
  ASSERT_EQ(info.motion_count, 1u);
  for (const surge_body_id body : bodies) {
    surge_body_type type;
    ASSERT_EQ(surge_body_get_type(world, body, &type), SURGE_OK);
    if (type == SURGE_BODY_KINEMATIC) {
      ASSERT_EQ(surge_body_destroy(world, body), SURGE_OK) << surge_last_error();
    }
  }
  ASSERT_EQ(surge_world_get_scene_info(world, &info), SURGE_OK);
  EXPECT_EQ(info.motion_count, 0u);
  EXPECT_EQ(surge_world_step_scene(world), SURGE_OK) << surge_last_error();
  EXPECT_EQ(surge_world_destroy(world), SURGE_OK);

  const std::string text = R"({"format": "surge-scene-1", "name": "tiny", "particleSystem": {"radius": 0.05},
    "groups": [{"shape": {"type": "circle", "radius": 0.3, "center": [0, 1]}}]})";
  const surge_scene_def plain = surge_default_scene_def();
  ASSERT_EQ(surge_scene_parse(text.data(), text.size(), "tiny.json", &plain, &world), SURGE_OK) << surge_last_error();
  uint32_t particles = 0;
  ASSERT_EQ(surge_world_get_particle_count(world, &particles), SURGE_OK);
  EXPECT_GT(particles, 10u);
  EXPECT_EQ(surge_world_step_scene(world), SURGE_OK) << surge_last_error();
  EXPECT_EQ(surge_world_destroy(world), SURGE_OK);
}

TEST(CApiSceneFile, RefusalsCarryTheLoadersMessage) {
  const surge_scene_def def = surge_default_scene_def();
  surge_world_id world{};
  EXPECT_EQ(surge_scene_load("/no/such/scene.json", &def, &world), SURGE_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(surge_last_error()).find("scene.json"), std::string::npos) << surge_last_error();
  const std::string bad =
      R"({"format": "surge-scene-1", "name": "bad", "groups": [{"shape": {"type": "circle", "radius": -1}}]})";
  EXPECT_EQ(surge_scene_parse(bad.data(), bad.size(), "bad.json", &def, &world), SURGE_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(surge_last_error()).find("bad.json: groups[0].shape.radius"), std::string::npos)
      << surge_last_error();
  const std::string broken = "{\"format\": ";
  EXPECT_EQ(surge_scene_parse(broken.data(), broken.size(), "broken.json", &def, &world), SURGE_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(surge_last_error()).find("invalid JSON"), std::string::npos) << surge_last_error();
  const char* names[] = {"noSuchParameter"};
  const double values[] = {1.0};
  surge_scene_def overriding = surge_default_scene_def();
  overriding.override_names = names;
  overriding.override_values = values;
  overriding.override_count = 1;
  const std::string boat = std::string(SURGE_SCENE_DIR) + "/boat.json";
  EXPECT_EQ(surge_scene_load(boat.c_str(), &overriding, &world), SURGE_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(surge_last_error()).find("noSuchParameter"), std::string::npos) << surge_last_error();
  surge_scene_def threads = surge_default_scene_def();
  threads.thread_count = -1;
  EXPECT_EQ(surge_scene_load(boat.c_str(), &threads, &world), SURGE_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(surge_last_error()).find("def.thread_count"), std::string::npos) << surge_last_error();
  EXPECT_FALSE(surge_world_is_valid(world));

  // A world that was not loaded from a file has no scene to step.
  TestWorld tw;
  surge_scene_info info;
  EXPECT_EQ(surge_world_get_scene_info(tw.world, &info), SURGE_ERROR_INVALID_STATE);
  EXPECT_EQ(surge_world_step_scene(tw.world), SURGE_ERROR_INVALID_STATE);
  EXPECT_NE(std::string(surge_last_error()).find("not loaded from a scene file"), std::string::npos);
}

}  // namespace
}  // namespace surge::capi_test
