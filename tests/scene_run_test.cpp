// The bundled scene files and `surge run`: every scene in tools/scenes loads and runs finite
// and inside its bounds; the anchor scenes have LiquidFun's counts (mixed: per box); the
// summary agrees with the engine's API; thread counts give the same state hash (emitters and
// scripted bodies included); frames are PNGs of the picture size; --mp4 builds a fixed
// ffmpeg command, runs it after the run, and is refused before running without ffmpeg.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "png_read.h"
#include "run_command.h"
#include "scene_file.h"
#include "scene_metrics.h"
#include "state_hash.h"
#include "surge/particle_flags.h"
#include "system_state.h"
#include "test_access.h"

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

TEST(BundledScenes, TheAnchorAndShowcaseScenesAreThere) {
  const auto files = bundledScenes();
  for (const char* name : {"dam_break.json", "bodies.json", "mixed.json", "faucet.json", "wave_tank.json",
                           "jellies.json", "powder_heap.json", "boat.json"})
    EXPECT_NE(std::find(files.begin(), files.end(), kSceneDir / name), files.end()) << name;
}

TEST(BundledScenes, EachRunsTenStepsFiniteAndInsideItsBounds) {
  for (const auto& file : bundledScenes()) {
    SCOPED_TRACE(file.filename().string());
    scenes::LoadedScene scene = scenes::loadScene(file, smallSize(file));
    EXPECT_TRUE(scene.hasBounds) << "a bundled scene declares its bounds";
    for (int k = 0; k < 10; ++k) scene.step();
    ASSERT_GT(scene.particles->particleCount(), 0u);
    EXPECT_LE(scene.particles->particleCount(), 30000u + 12802u) << "showcase scenes stay interactive";
    const cli::SceneHealth health = cli::measureHealth(scene);
    EXPECT_EQ(health.nanCount, 0u);
    EXPECT_EQ(health.escaped, 0u);
    EXPECT_GT(health.kineticEnergy, 0.0) << "gravity moved something";
    for (const b2Body* b = scene.world->GetBodyList(); b != nullptr; b = b->GetNext()) {
      EXPECT_TRUE(std::isfinite(b->GetPosition().x) && std::isfinite(b->GetPosition().y));
      EXPECT_TRUE(b->GetPosition().x >= scene.boundsLower.x && b->GetPosition().x <= scene.boundsUpper.x &&
                  b->GetPosition().y >= scene.boundsLower.y && b->GetPosition().y <= scene.boundsUpper.y)
          << "a body left the bounds";
    }
  }
}

TEST(BundledScenes, ShowcaseScenesAtTheirOwnSizeStayUnder30kParticles) {
  // At the end of their duration the emitters have emitted everything they will (counted
  // without stepping: particlesDue at the duration, capped by maxCount).
  for (const char* name : {"faucet.json", "wave_tank.json", "jellies.json", "powder_heap.json", "boat.json"}) {
    SCOPED_TRACE(name);
    const scenes::LoadedScene scene = scenes::loadScene(kSceneDir / name);
    std::uint64_t total = scene.particles->particleCount();
    for (const scenes::Emitter& e : scene.emitters) total += scenes::particlesDue(e.def(), scene.duration);
    if (scene.particles->def().maxCount != 0) total = std::min<std::uint64_t>(total, scene.particles->def().maxCount);
    EXPECT_GT(total, 1000u);
    EXPECT_LT(total, 30000u);
  }
  // The scenes that show emitters and scripted bodies have them.
  EXPECT_EQ(scenes::loadScene(kSceneDir / "faucet.json").emitters.size(), 2u);
  EXPECT_EQ(scenes::loadScene(kSceneDir / "powder_heap.json").emitters.size(), 1u);
  EXPECT_EQ(scenes::loadScene(kSceneDir / "wave_tank.json").motions.size(), 1u);
  EXPECT_EQ(scenes::loadScene(kSceneDir / "boat.json").motions.size(), 1u);
}

TEST(BundledScenes, ShowcaseScenesHaveTheirMaterials) {
  // jellies: five elastic solid groups; boat: a rigid solid hull; powder_heap: powder only.
  const auto groupFlagsOf = [](const scenes::LoadedScene& s) {
    std::vector<std::uint32_t> flags;
    for (const auto& g : detail::TestAccess::state(*s.particles).groups) flags.push_back(g.groupFlags);
    return flags;
  };
  const scenes::LoadedScene jellies = scenes::loadScene(kSceneDir / "jellies.json");
  const auto jellyGroups = groupFlagsOf(jellies);
  EXPECT_EQ(std::count(jellyGroups.begin(), jellyGroups.end(), std::uint32_t{kSolidParticleGroup}), 5);
  std::uint32_t elastic = 0;
  for (std::uint32_t f : jellies.particles->flags()) elastic += (f & kElasticParticle) != 0;
  EXPECT_GT(elastic, 500u);
  const scenes::LoadedScene boat = scenes::loadScene(kSceneDir / "boat.json");
  const auto boatGroups = groupFlagsOf(boat);
  EXPECT_EQ(std::count(boatGroups.begin(), boatGroups.end(), std::uint32_t{kRigidParticleGroup | kSolidParticleGroup}),
            1);
  scenes::LoadedScene powder = scenes::loadScene(kSceneDir / "powder_heap.json");
  for (int k = 0; k < 10; ++k) powder.step();
  for (std::uint32_t f : powder.particles->flags()) ASSERT_EQ(f, std::uint32_t{kPowderParticle});
}

TEST(BundledScenes, AnchorSizesMatchLiquidFunsCounts) {
  // docs/liquidfun_scenes.md: dam_break N=10k -> 10,082; bodies -> 30,380 + 40
  // bodies; mixed -> 42,802.
  EXPECT_EQ(scenes::loadScene(kSceneDir / "dam_break.json").particles->particleCount(), 10082u);
  const scenes::LoadedScene bodies = scenes::loadScene(kSceneDir / "bodies.json");
  EXPECT_EQ(bodies.particles->particleCount(), 30380u);
  EXPECT_EQ(bodies.world->GetBodyCount(), 41);  // 40 dynamic + the container.
  EXPECT_EQ(scenes::loadScene(kSceneDir / "mixed.json").particles->particleCount(), 42802u);
}

TEST(BundledScenes, MixedHasItsSixMaterialBoxesAndTheRigidBox) {
  // Left to right: water, viscous, powder, tensile, elastic (solid), spring (solid); then the
  // rigid box (rigid | solid). Every box is 89 rows (y = 0 .. 6.6) tall; its columns (75 or
  // 76) depend on where x = (i + 0.1) pitch falls on the 0.075 lattice: box 0 spans
  // x = 0.7071 .. 6.3640, lattice columns 10 .. 84 (75); box 1 x = 7.7782 .. 13.4350, columns
  // 104 .. 179 (76). The rigid box is
  // 71 x 35. (The anchor's 13,363 pairs are the spring box's 76 x 89 lattice, its 13,024
  // triads the elastic box's 75 x 89.)
  const scenes::LoadedScene s = scenes::loadScene(kSceneDir / "mixed.json");
  const ParticleSystem& p = *s.particles;
  // LiquidFun's counts for this scene.
  EXPECT_EQ(p.pairs().a.size(), 13363u);
  EXPECT_EQ(p.triads().a.size(), 13024u);
  struct Box {
    std::uint32_t flags, groupFlags, count;
  };
  const Box expected[] = {
      {kWaterParticle, 0, 75 * 89},
      {kViscousParticle, 0, 76 * 89},
      {kPowderParticle, 0, 76 * 89},
      {kTensileParticle, 0, 75 * 89},
      {kElasticParticle, kSolidParticleGroup, 75 * 89},
      {kSpringParticle, kSolidParticleGroup, 76 * 89},
      {kWaterParticle, kRigidParticleGroup | kSolidParticleGroup, 71 * 35},
  };
  ASSERT_EQ(p.groupCount(), 7u);
  const auto& groups = detail::TestAccess::state(p).groups;
  ASSERT_EQ(groups.size(), 7u);
  std::vector<std::uint32_t> count(7, 0);
  std::vector<float> minX(7, 1e9f), maxX(7, -1e9f), minY(7, 1e9f), maxY(7, -1e9f);
  for (std::uint32_t i = 0; i < p.particleCount(); ++i) {
    const std::int32_t g = p.groupSlots()[i];
    ASSERT_GE(g, 0) << "every particle is in a box";
    ASSERT_LT(g, 7);
    ++count[g];
    EXPECT_EQ(p.flags()[i], expected[g].flags) << "group " << g;
    minX[g] = std::min(minX[g], p.positionX()[i]), maxX[g] = std::max(maxX[g], p.positionX()[i]);
    minY[g] = std::min(minY[g], p.positionY()[i]), maxY[g] = std::max(maxY[g], p.positionY()[i]);
  }
  const double w = s.parameters.at("w"), pitch = 4.0 * w / 6.0;
  EXPECT_NEAR(w, 10.6066, 1e-4);
  for (int g = 0; g < 7; ++g) {
    SCOPED_TRACE("group " + std::to_string(g));
    EXPECT_EQ(groups[g].groupFlags, expected[g].groupFlags);
    EXPECT_EQ(count[g], expected[g].count);
    const double left = g < 6 ? (g + 0.1) * pitch : 1.75 * w, bottom = g < 6 ? 0.0 : w;
    const double width = g < 6 ? 5.6569 : 0.5 * w, height = g < 6 ? 6.6291 : 0.25 * w;
    EXPECT_GE(minX[g], left - 1e-3);
    EXPECT_LT(minX[g], left + 0.075);
    EXPECT_LE(maxX[g], left + width + 1e-3);
    EXPECT_GT(maxX[g], left + width - 0.075);
    EXPECT_GE(minY[g], bottom - 1e-3);
    EXPECT_LT(minY[g], bottom + 0.075);
    EXPECT_LE(maxY[g], bottom + height + 1e-3);
    EXPECT_GT(maxY[g], bottom + height - 0.075);
  }
  // The container and the run settings are dam_break's.
  EXPECT_EQ(s.world->GetBodyCount(), 1);
  EXPECT_EQ(s.dt, 1.0f / 60.0f);
  EXPECT_EQ(s.velocityIterations, 8);
  EXPECT_EQ(s.positionIterations, 3);
  EXPECT_EQ(s.particleIterations, 3);
  EXPECT_FLOAT_EQ(s.particles->def().radius, 0.05f);
  EXPECT_FLOAT_EQ(s.boundsUpper.x, static_cast<float>(4 * w + 0.1));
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

TEST(RunCommand, SleepFiguresSayWhenTheParticlesFellAsleepAndHowManyStepsSlept) {
  // Water at rest without gravity is still from its first step, and sleeps after 0.1 s.
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "surge_sleep_run.json";
  const auto write = [&](bool sleep) {
    std::ofstream(file) << R"({"format": "surge-scene-1", "name": "still", "world": {"gravity": [0, 0]},
      "particleSystem": {"radius": 0.05, "enableSleep": )" << (sleep ? "true" : "false") << R"(, "timeToSleep": 0.1},
      "groups": [{"shape": {"type": "box", "halfWidth": 0.5, "halfHeight": 0.5}}]})";
  };
  cli::RunOptions o;
  o.scene = file.string();
  o.steps = 30;
  write(true);
  const nlohmann::ordered_json asleep = cli::runScene(o);
  write(false);
  const nlohmann::ordered_json awake = cli::runScene(o);
  std::filesystem::remove(file);
  const nlohmann::ordered_json& sleep = asleep["sleep"];
  EXPECT_EQ(sleep["enabled"], true);
  EXPECT_NEAR(sleep["fell_asleep_at_s"].get<double>(), 0.1, 1.5 / 60.0);
  EXPECT_GE(sleep["sleeping_steps"].get<long>(), 22);
  EXPECT_LT(sleep["sleeping_steps"].get<long>(), 30);
  EXPECT_EQ(sleep["sleeping_particles"], asleep["particles"]);
  EXPECT_EQ(sleep["awake_particles"], 0);
  EXPECT_GT(asleep["run_ms_total"].get<double>(), 0.0);
  EXPECT_EQ(awake["sleep"]["enabled"], false);
  EXPECT_EQ(awake["sleep"]["fell_asleep_at_s"], -1);
  EXPECT_EQ(awake["sleep"]["sleeping_steps"], 0);
  EXPECT_EQ(awake["sleep"]["awake_particles"], awake["particles"]);
}

// worst_over_run holds the largest figure after any step, not the last; body_poses has
// every body, static ones too.
TEST(RunCommand, WorstOverTheRunAndEveryBodysPose) {
  const cli::RunOptions o = smallRun("bodies.json", 1);
  const nlohmann::ordered_json summary = cli::runScene(o);
  scenes::LoadedScene scene = scenes::loadScene(o.scene, o.set, o.threads);
  cli::SceneHealth worst;
  for (int k = 0; k < 20; ++k) {
    scene.step();
    const cli::SceneHealth now = cli::measureHealth(scene);
    worst.maxSpeed = std::max(worst.maxSpeed, now.maxSpeed);
    worst.maxBodyPenetration = std::max(worst.maxBodyPenetration, now.maxBodyPenetration);
  }
  EXPECT_NEAR(summary["worst_over_run"]["max_speed"].get<double>(), worst.maxSpeed, 1e-5);
  EXPECT_GT(summary["worst_over_run"]["max_speed"].get<double>(), summary["max_speed"].get<double>())
      << "the bodies land in the water early: the fastest moment is not the last";
  EXPECT_NEAR(summary["worst_over_run"]["body_penetration"].get<double>(), worst.maxBodyPenetration, 1e-5);
  EXPECT_EQ(summary["worst_over_run"]["nan_count"], 0);
  ASSERT_EQ(summary["body_poses"].size(), scene.world->GetBodyCount());
  std::size_t statics = 0;
  for (const auto& pose : summary["body_poses"]) statics += pose["type"] == "static";
  EXPECT_GE(statics, 1u);
}

// A particle centre inside a body's polygon is measured at its depth below the surface.
TEST(RunCommand, BodyPenetrationIsTheDepthOfTheDeepestParticleCentre) {
  const std::string text = R"({"format": "surge-scene-1", "name": "inside", "world": {"gravity": [0, 0]},
    "particleSystem": {"radius": 0.05},
    "particles": [{"position": [0.3, 0.0]}, {"position": [0.85, 0.0]}, {"position": [3, 3]}],
    "bodies": [{"type": "static", "fixtures": [{"shape": {"type": "box", "halfWidth": 1, "halfHeight": 1}}]}]})";
  const scenes::LoadedScene scene = scenes::parseScene(text, "inside.json");
  // Depths below the nearest face: 0.7 and 0.15 (less the polygon skin b2_polygonRadius).
  EXPECT_NEAR(cli::measureHealth(scene).maxBodyPenetration, 0.7 + b2_polygonRadius, 1e-5);
}

TEST(RunCommand, OneAndTwoThreadsPrintTheSameStateHash) {
  for (const char* scene : {"dam_break.json", "bodies.json", "mixed.json"}) {
    SCOPED_TRACE(scene);
    EXPECT_EQ(cli::runScene(smallRun(scene, 1))["state_hash"], cli::runScene(smallRun(scene, 2))["state_hash"]);
  }
}

TEST(RunCommand, EmittersAndScriptedBodiesAreDeterministic) {
  // faucet (emitters), wave_tank (a kinematic paddle): two runs and --threads 1 / 2 agree.
  for (const char* scene : {"faucet.json", "wave_tank.json"}) {
    SCOPED_TRACE(scene);
    cli::RunOptions o;
    o.scene = (kSceneDir / scene).string();
    o.steps = 20;
    o.threads = 1;
    const nlohmann::ordered_json first = cli::runScene(o);
    EXPECT_EQ(cli::runScene(o)["state_hash"], first["state_hash"]);
    o.threads = 2;
    EXPECT_EQ(cli::runScene(o)["state_hash"], first["state_hash"]);
  }
  cli::RunOptions o;
  o.scene = (kSceneDir / "faucet.json").string();
  o.steps = 30;  // 0.5 s: the first faucet alone, 450/s.
  const nlohmann::ordered_json summary = cli::runScene(o);
  EXPECT_NEAR(summary["emitted"].get<double>(), 450 * 0.5, 1.0);
  EXPECT_EQ(summary["dropped"], 0);
  EXPECT_FALSE(cli::runScene(smallRun("dam_break.json", 1)).contains("emitted")) << "only with emitters";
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

// ---- --mp4 -------------------------------------------------------------------------------

std::filesystem::path freshDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void writeScript(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file) << text;
  std::filesystem::permissions(file, std::filesystem::perms::owner_all);
}

std::size_t frameCount(const std::filesystem::path& dir) {
  std::size_t n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) n += entry.path().extension() == ".png";
  return n;
}

TEST(RunMp4, TheFfmpegCommandLine) {
  EXPECT_EQ(cli::mp4Command("/usr/bin/ffmpeg", "/data/frames", 30.0, "/data/run.mp4"),
            (std::vector<std::string>{"/usr/bin/ffmpeg", "-nostdin", "-hide_banner", "-loglevel", "error", "-y",
                                      "-framerate", "30", "-pattern_type", "glob", "-i", "/data/frames/frame_*.png",
                                      "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt",
                                      "yuv420p", "-movflags", "+faststart", "/data/run.mp4"}));
  // Relative paths become absolute; the directory's glob characters are escaped.
  const auto relative = cli::mp4Command("ffmpeg", "out/frames/", 6.0, "-video.mp4");
  const std::string cwd = std::filesystem::current_path().string();
  EXPECT_EQ(relative[11], cwd + "/out/frames/frame_*.png");
  EXPECT_EQ(relative.back(), cwd + "/-video.mp4");
  EXPECT_EQ(cli::mp4Command("ffmpeg", "/a[1]/b*?{c}", 6.0, "/v.mp4")[11], "/a\\[1\\]/b\\*\\?\\{c\\}/frame_*.png");
  // 1 / (every dt): frames every 2 steps of 1/60 s are 30 per second.
  EXPECT_NEAR(cli::framesPerSecond(1.0 / 60.0, 2), 30.0, 1e-9);
  EXPECT_EQ(cli::mp4Command("ffmpeg", "/f", cli::framesPerSecond(double{1.0f / 60.0f}, 10), "/v.mp4")[7], "6");
  EXPECT_EQ(cli::mp4Command("ffmpeg", "/f", cli::framesPerSecond(0.01, 3), "/v.mp4")[7], "33.3333");
}

TEST(RunMp4, FindsExecutablesOnTheSearchPath) {
  const std::filesystem::path dir = freshDir("surge_find_exe");
  std::filesystem::create_directories(dir / "a");
  std::filesystem::create_directories(dir / "b");
  std::ofstream(dir / "a" / "ffmpeg") << "not executable";
  std::filesystem::permissions(dir / "a" / "ffmpeg", std::filesystem::perms::owner_read);
  writeScript(dir / "b" / "ffmpeg", "#!/bin/sh\n");
  const std::string a = (dir / "a").string(), b = (dir / "b").string();
  EXPECT_EQ(cli::findExecutable("ffmpeg", a), "");
  EXPECT_EQ(cli::findExecutable("ffmpeg", a + ":" + b), (dir / "b" / "ffmpeg").string());
  EXPECT_EQ(cli::findExecutable("ffmpeg", ""), "");
  EXPECT_EQ(cli::findExecutable("ffmpeg", "/nonexistent:" + a), "");
  EXPECT_EQ(cli::findExecutable((dir / "b" / "ffmpeg").string(), ""), (dir / "b" / "ffmpeg").string());
}

cli::RunOptions mp4Run(const std::filesystem::path& frames) {
  cli::RunOptions o = smallRun("dam_break.json", 1);
  o.steps = 6;
  o.every = 2;
  o.frames = frames.string();
  o.mp4 = (frames.parent_path() / "run.mp4").string();
  return o;
}

TEST(RunMp4, WithoutFfmpegItIsRefusedBeforeRunning) {
  const std::filesystem::path dir = freshDir("surge_mp4_refused");
  std::filesystem::create_directories(dir / "frames");
  std::filesystem::create_directories(dir / "empty_bin");
  const cli::RunOptions o = mp4Run(dir / "frames");
  std::ostringstream out, err;
  EXPECT_EQ(cli::runCommand(o, (dir / "empty_bin").string() + ":/nonexistent", out, err), cli::kExitNoFfmpeg);
  EXPECT_EQ(cli::kExitNoFfmpeg, 4);
  EXPECT_NE(err.str().find("--mp4 needs ffmpeg, and there is no ffmpeg on PATH; nothing was run"), std::string::npos)
      << err.str();
  EXPECT_EQ(out.str(), "") << "no summary: nothing ran";
  EXPECT_EQ(frameCount(dir / "frames"), 0u) << "no frames: nothing ran";
  // The documented exit code is in `surge run --help`.
  CLI::App app;
  const cli::Command command = cli::addRunCommand(app);
  EXPECT_NE(app.get_subcommand("run")->help().find("4 --mp4 given but no ffmpeg on PATH"), std::string::npos);
}

TEST(RunMp4, NeedsFrames) {
  CLI::App app;
  const cli::Command command = cli::addRunCommand(app);  // Owns the options parse writes to.
  EXPECT_THROW(app.parse("run scene.json --mp4 a.mp4", false), CLI::RequiresError);
  std::ostringstream out, err;
  cli::RunOptions o = smallRun("dam_break.json", 1);
  o.mp4 = "a.mp4";
  EXPECT_EQ(cli::runCommand(o, "", out, err), 2);
}

TEST(RunMp4, RunsFfmpegOnTheFramesAfterTheRun) {
  // A stand-in ffmpeg records its arguments and the frames it would see, and writes the file.
  const std::filesystem::path dir = freshDir("surge_mp4_run");
  std::filesystem::create_directories(dir / "frames");
  std::filesystem::create_directories(dir / "bin");
  writeScript(dir / "bin" / "ffmpeg",
              "#!/bin/sh\n"
              "printf '%s\\n' \"$@\" > \"" + (dir / "args.txt").string() + "\"\n"
              "ls \"" + (dir / "frames").string() + "\" > \"" + (dir / "seen.txt").string() + "\"\n"
              "for last; do :; done\n"
              ": > \"$last\"\n");
  const cli::RunOptions o = mp4Run(dir / "frames");
  std::ostringstream out, err;
  ASSERT_EQ(cli::runCommand(o, (dir / "bin").string(), out, err), 0) << err.str();
  std::ifstream argsFile(dir / "args.txt");
  std::vector<std::string> args;
  for (std::string line; std::getline(argsFile, line);) args.push_back(line);
  std::vector<std::string> expected = cli::mp4Command((dir / "bin" / "ffmpeg").string(), o.frames, 30.0, o.mp4);
  expected.erase(expected.begin());  // $@ has no argv[0].
  EXPECT_EQ(args, expected);
  std::ifstream seenFile(dir / "seen.txt");
  std::string seen((std::istreambuf_iterator<char>(seenFile)), std::istreambuf_iterator<char>());
  EXPECT_EQ(seen, "frame_000002.png\nframe_000004.png\nframe_000006.png\n") << "ffmpeg runs after the frames";
  EXPECT_TRUE(std::filesystem::exists(o.mp4));
  const auto summary = nlohmann::ordered_json::parse(out.str());
  EXPECT_EQ(summary["mp4"], o.mp4);
  EXPECT_EQ(summary["steps"], 6);

  // Frames already in the directory would end up in the video: refused before running.
  std::ostringstream out2, err2;
  EXPECT_EQ(cli::runCommand(o, (dir / "bin").string(), out2, err2), 1);
  EXPECT_NE(err2.str().find("already holds frame_*.png files"), std::string::npos) << err2.str();
  EXPECT_EQ(out2.str(), "");

  // A failing ffmpeg: the summary is printed, the exit code is 1.
  std::filesystem::remove_all(dir / "frames");
  std::filesystem::create_directories(dir / "frames");
  writeScript(dir / "bin" / "ffmpeg", "#!/bin/sh\nexit 3\n");
  std::ostringstream out3, err3;
  EXPECT_EQ(cli::runCommand(o, (dir / "bin").string(), out3, err3), 1);
  EXPECT_NE(err3.str().find("ffmpeg failed (exit 3)"), std::string::npos) << err3.str();
  EXPECT_TRUE(nlohmann::ordered_json::parse(out3.str())["mp4"].is_null());
}

}  // namespace
}  // namespace surge
