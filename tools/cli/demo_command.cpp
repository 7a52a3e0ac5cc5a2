#include "demo_command.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "png_writer.h"
#include "progress.h"
#include "snapshot.h"
#include "step_stats.h"
#include "strip_view.h"
#include "water_box.h"
#include "water_box_metrics.h"

namespace surge::cli {
namespace {

/// Rounds to 4 decimals so the report stays readable.
double tidy(double value) { return std::round(value * 1e4) / 1e4; }

nlohmann::ordered_json spreadJson(const Spread& s) {
  return {{"median", tidy(s.median)}, {"p10", tidy(s.p10)}, {"p90", tidy(s.p90)}};
}

CLI::Validator finitePositive() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const double value = std::stod(text);
        return std::isfinite(value) && value > 0.0 ? std::string() : "must be a finite number > 0";
      },
      "POSITIVE");
}

/// Widest panel shape (width:height) of the picture: a longer box is shown by its right end,
/// where the column collapses and the front runs, at a scale where both are readable.
constexpr double kMaxPanelAspect = 12.0;
/// Shape of the whole picture: one column of panels (x aligned from frame to frame, so the
/// front's progress reads down the page) as long as the panels are wide.
constexpr double kPictureAspect = 1.5;

std::string pictureTitle(std::uint32_t water, const Aabb& box, const Aabb& shown) {
  char text[160];
  const double boxLength = double(box.upper.x) - box.lower.x, shownLength = double(shown.upper.x) - shown.lower.x;
  if (shownLength < boxLength)
    std::snprintf(text, sizeof text,
                  "surge demo: %u water particles collapsing in a box %.0f m long (right %.0f m shown)", water,
                  boxLength, shownLength);
  else
    std::snprintf(text, sizeof text, "surge demo: %u water particles collapsing in a box", water);
  return text;
}

}  // namespace

std::vector<int> demoFrameSteps(int steps, double dt) {
  std::vector<int> at;
  for (double seconds : {0.0, 0.25, 0.5, 1.0, 2.0}) {
    const double k = std::round(seconds / dt);
    if (k <= steps) at.push_back(static_cast<int>(k));
  }
  at.push_back(steps);
  std::sort(at.begin(), at.end());
  at.erase(std::unique(at.begin(), at.end()), at.end());
  return at;
}

// Report: scene, particles {total, water}, threads, simd, steps, dt, iterations,
// substeps_per_step, warmup_steps, ms_per_step {median, p10, p90} (wall time of step() over
// the steps after the first 10 %), particle_substeps_per_s (all particles x substeps / median
// step time), stages {name: {median_ms, runs}} from ParticleSystem::profile(), contacts (last
// step), simulated_time_s, nan_count, max_speed (water, m/s), escaped (water), picture.
nlohmann::ordered_json runDemo(const DemoOptions& o, std::optional<render::FrameStrip>* pictureOut) {
  // Fail before the run, not after it, when the picture cannot go where asked.
  const std::filesystem::path pictureDir = std::filesystem::path(o.picture).parent_path();
  if (!o.picture.empty() && !pictureDir.empty() && !std::filesystem::is_directory(pictureDir))
    throw std::runtime_error("picture directory '" + pictureDir.string() + "' does not exist");
  scenes::WaterBoxOptions scene = scenes::waterBoxForCount(o.particles);
  scene.threads = o.threads;
  ParticleSystem system = scenes::makeWaterBox(scene);
  if (o.scalar) system.setSimdEnabled(false);

  // Frames are copies taken between steps, outside the timed part: the run and its figures
  // are the same with and without a picture.
  const std::vector<int> frameSteps = o.picture.empty() ? std::vector<int>{} : demoFrameSteps(o.steps, o.dt);
  std::vector<render::ParticleSnapshot> frames;
  auto nextFrame = frameSteps.begin();
  auto captureAt = [&](int stepsDone) {
    if (nextFrame == frameSteps.end() || *nextFrame != stepsDone) return;
    frames.push_back(render::takeSnapshot(system));
    ++nextFrame;
  };
  captureAt(0);

  const int warmup = o.steps / 10;
  std::vector<double> stepMs;
  std::vector<std::vector<double>> stageMs(stageNames().size());
  Progress progress("demo", o.steps);
  for (int k = 0; k < o.steps; ++k) {
    const auto start = std::chrono::steady_clock::now();
    system.step(static_cast<float>(o.dt), o.iterations);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (k >= warmup) {
      stepMs.push_back(ms);
      for (std::size_t s = 0; s < stageNames().size(); ++s) stageMs[s].push_back(system.profile().stages[s].milliseconds);
    }
    char detail[64];
    std::snprintf(detail, sizeof detail, "%.2f ms/step", ms);
    progress.update(k + 1, detail);
    captureAt(k + 1);
  }
  progress.finish();

  const StepProfile& last = system.profile();
  const Spread perStep = spreadOf(stepMs);
  const WaterBoxMetrics metrics = measureWaterBox(system, scene);
  nlohmann::ordered_json stages = nlohmann::ordered_json::object();
  for (std::size_t s = 0; s < stageNames().size(); ++s) {
    stages[std::string(stageNames()[s])] = {{"median_ms", tidy(quantile(stageMs[s], 0.5))},
                                                             {"runs", last.stages[s].runs}};
  }
  const double substepsPerSecond =
      perStep.median > 0.0 ? double(system.particleCount()) * last.substeps / (perStep.median * 1e-3) : 0.0;

  nlohmann::ordered_json picture = nullptr;
  if (!o.picture.empty()) {
    render::StripOptions look;
    const Aabb whole = render::stripView(frames, system.def().radius);
    look.view = render::keepRightEnd(whole, kMaxPanelAspect);
    look.targetAspect = kPictureAspect;
    look.title = pictureTitle(metrics.water, whole, *look.view);
    render::FrameStrip strip = render::drawFrameStrip(frames, system.def().radius, look);
    render::writePng(o.picture, strip.image);
    picture = std::filesystem::absolute(o.picture).string();
    if (pictureOut) *pictureOut = std::move(strip);
  }
  return {
      {"scene", "water_box"},
      {"particles", {{"total", system.particleCount()}, {"water", metrics.water}}},
      {"threads", system.threadCount()},
      {"simd", system.simdEnabled()},
      {"steps", o.steps},
      {"dt", o.dt},
      {"iterations", o.iterations},
      {"substeps_per_step", last.substeps},
      {"warmup_steps", warmup},
      {"ms_per_step", spreadJson(perStep)},
      {"particle_substeps_per_s", std::round(substepsPerSecond)},
      {"stages", stages},
      {"contacts", last.contactCount},
      {"simulated_time_s", tidy(system.time())},
      {"nan_count", metrics.nanCount},
      {"max_speed", tidy(metrics.maxSpeed)},
      {"escaped", metrics.escaped},
      {"picture", picture},
  };
}

Command addDemoCommand(CLI::App& app) {
  auto options = std::make_shared<DemoOptions>();
  CLI::App* demo = app.add_subcommand("demo", "Water box: run, time, report JSON on stdout, write a picture");
  demo->add_option("--particles", options->particles, "Water particles (about)")
      ->check(CLI::Range(1u, 100000000u))
      ->capture_default_str();
  demo->add_option("--steps", options->steps, "Steps to run")->check(CLI::Range(1, 100000000))->capture_default_str();
  demo->add_option("--threads", options->threads, "Worker threads")->check(CLI::Range(1, 1024))->capture_default_str();
  demo->add_option("--iterations", options->iterations, "Particle iterations per step (0: recommended)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  demo->add_option("--dt", options->dt, "Time step (s)")->check(finitePositive())->capture_default_str();
  demo->add_option("--picture", options->picture, "PNG of frames of the run coloured by speed (empty: none)")
      ->capture_default_str();
  demo->add_flag("--scalar", options->scalar, "Run the scalar kernels instead of SIMD");
  return {demo, [options] {
            std::cout << runDemo(*options).dump(2) << '\n';
            return 0;
          }};
}

}  // namespace surge::cli
