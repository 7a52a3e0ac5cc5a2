// The bundled scene files and `surge run`: every scene in tools/scenes loads and runs finite
// and inside its bounds; the summary agrees with the engine's API; thread counts give the
// same state hash; frames are PNGs of the picture size.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "png_read.h"
#include "run_command.h"
#include "scene_file.h"
#include "scene_metrics.h"
#include "state_hash.h"

namespace surge {
namespace {

const std::filesystem::path kSceneDir = SURGE_SCENE_DIR;

std::vector<std::filesystem::path> bundledScenes() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(kSceneDir))
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

// Small sizes, so every scene runs in the suite's time: the scenes' own N are 10k-30k.
std::map<std::string, double> smallSize(const std::filesystem::path& file) {
  const scenes::LoadedScene probe = scenes::loadScene(file);
  if (probe.parameters.count("N") != 0) return {{"N", 2000.0}};
  return {};
}

TEST(BundledScenes, TheAnchorScenesAreThere) {
  const auto files = bundledScenes();
  for (const char* name : {"dam_break.json", "bodies.json"})
    EXPECT_NE(std::find(files.begin(), files.end(), kSceneDir / name), files.end()) << name;
}

TEST(BundledScenes, EachRunsTenStepsFiniteAndInsideItsBounds) {
  for (const auto& file : bundledScenes()) {
    SCOPED_TRACE(file.filename().string());
    scenes::LoadedScene scene = scenes::loadScene(file, smallSize(file));
    ASSERT_GT(scene.particles->particleCount(), 0u);
    EXPECT_TRUE(scene.hasBounds) << "a bundled scene declares its bounds";
    for (int k = 0; k < 10; ++k) scene.step();
    const cli::SceneHealth health = cli::measureHealth(scene);
    EXPECT_EQ(health.nanCount, 0u);
    EXPECT_EQ(health.escaped, 0u);
    EXPECT_GT(health.kineticEnergy, 0.0) << "gravity moved something";
  }
}

TEST(BundledScenes, AnchorSizesMatchLiquidFunsCounts) {
  // ../shared/anchors/liquidfun_scenes.md: dam_break N=10k -> 10,082; bodies -> 30,380 + 40 bodies.
  EXPECT_EQ(scenes::loadScene(kSceneDir / "dam_break.json").particles->particleCount(), 10082u);
  const scenes::LoadedScene bodies = scenes::loadScene(kSceneDir / "bodies.json");
  EXPECT_EQ(bodies.particles->particleCount(), 30380u);
  EXPECT_EQ(bodies.world->GetBodyCount(), 41);  // 40 dynamic + the container.
}

cli::RunOptions smallRun(const std::string& scene, int threads) {
  cli::RunOptions o;
  o.scene = (kSceneDir / scene).string();
  o.set = {{"N", 2000.0}};
  o.steps = 20;
  o.threads = threads;
  return o;
}

TEST(RunCommand, SummaryAgreesWithTheEngine) {
  const cli::RunOptions o = smallRun("bodies.json", 1);
  const nlohmann::ordered_json summary = cli::runScene(o);
  // The same run by hand.
  scenes::LoadedScene scene = scenes::loadScene(o.scene, o.set, o.threads);
  for (int k = 0; k < 20; ++k) scene.step();
  EXPECT_EQ(summary["scene"], "bodies");
  EXPECT_EQ(summary["particles"], scene.particles->particleCount());
  EXPECT_EQ(summary["bodies"], scene.world->GetBodyCount());
  EXPECT_EQ(summary["steps"], 20);
  EXPECT_NEAR(summary["simulated_time_s"].get<double>(), scene.particles->time(), 1e-6);
  char hash[19];
  std::snprintf(hash, sizeof hash, "0x%016llx",
                static_cast<unsigned long long>(scenes::sceneStateHash(*scene.particles, *scene.world)));
  EXPECT_EQ(summary["state_hash"], hash);
  EXPECT_NEAR(summary["kinetic_energy"].get<double>(), cli::measureHealth(scene).kineticEnergy, 1e-5);
  EXPECT_NEAR(summary["observables"]["surfaceHeight"].get<double>(), cli::surfaceHeight(*scene.particles), 1e-9);
  EXPECT_EQ(summary["observables"]["bodyPositions"].size(), 40u);
  EXPECT_GT(summary["ms_per_step"]["median"].get<double>(), 0.0);
}

TEST(RunCommand, OneAndTwoThreadsPrintTheSameStateHash) {
  for (const char* scene : {"dam_break.json", "bodies.json"}) {
    SCOPED_TRACE(scene);
    EXPECT_EQ(cli::runScene(smallRun(scene, 1))["state_hash"], cli::runScene(smallRun(scene, 2))["state_hash"]);
  }
}

TEST(RunCommand, FramesArePngsOfThePictureSize) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "surge_run_frames";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  cli::RunOptions o = smallRun("dam_break.json", 1);
  o.steps = 10;
  o.frames = dir.string();
  o.every = 5;
  cli::runScene(o);
  for (const char* frame : {"frame_000005.png", "frame_000010.png"}) {
    const test_support::PngPixels png = test_support::readPng((dir / frame).string());
    EXPECT_EQ(png.width, 1200) << frame;  // render::PictureOptions' default width.
    EXPECT_GT(png.height, 0) << frame;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "frame_000001.png"));
}

TEST(RunCommand, RefusesAMissingFramesDirectory) {
  cli::RunOptions o = smallRun("dam_break.json", 1);
  o.frames = "/nonexistent/frames";
  EXPECT_THROW(cli::runScene(o), std::runtime_error);
}

}  // namespace
}  // namespace surge
