#include "run_command.h"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "assignments.h"
#include "body_outlines.h"
#include "particle_picture.h"
#include "progress.h"
#include "scene_file.h"
#include "scene_metrics.h"
#include "state_hash.h"
#include "step_stats.h"

namespace surge::cli {
namespace {

double tidy(double value) { return std::round(value * 1e6) / 1e6; }

std::string hex(std::uint64_t value) {
  char text[19];
  std::snprintf(text, sizeof text, "0x%016llx", static_cast<unsigned long long>(value));
  return text;
}

}  // namespace

// Summary: scene, file, particles, bodies, steps, dt, threads, simd, ms_per_step {median,
// p10, p90} (wall time of Bridge::step over the steps after the first 10 %),
// particle_substeps_per_s, stages {name: median ms}, simulated_time_s, state_hash (particles
// and bodies, see state_hash.h), escaped (outside the scene's bounds), nan_count, max_speed,
// kinetic_energy, observables {name: value} (docs/scene-format.md).
nlohmann::ordered_json runScene(const RunOptions& o) {
  if (!o.frames.empty() && !std::filesystem::is_directory(o.frames))
    throw std::runtime_error("frames directory '" + o.frames + "' does not exist");
  scenes::LoadedScene scene = scenes::loadScene(o.scene, o.set, o.threads);
  if (o.scalar) scene.particles->setSimdEnabled(false);
  const double seconds = o.seconds > 0.0 ? o.seconds : scene.duration;
  const long steps = o.steps > 0 ? o.steps : std::max(1L, std::lround(seconds / scene.dt));
  std::ofstream metrics;
  if (!o.metrics.empty()) {
    metrics.open(o.metrics);
    if (!metrics) throw std::runtime_error("cannot write metrics file '" + o.metrics + "'");
  }
  const double initialSurface = surfaceHeight(*scene.particles);

  const long warmup = steps / 10;
  std::vector<double> stepMs;
  std::array<std::vector<double>, kStageCount> stageMs;
  Progress progress("run " + scene.name, steps);
  for (long k = 0; k < steps; ++k) {
    const auto start = std::chrono::steady_clock::now();
    scene.step();
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (k >= warmup) {
      stepMs.push_back(ms);
      for (std::size_t s = 0; s < kStageCount; ++s)
        stageMs[s].push_back(scene.particles->profile().stageMilliseconds[s]);
    }
    if (metrics.is_open()) {
      nlohmann::ordered_json line = {{"step", k + 1}, {"time", tidy(scene.particles->time())}, {"ms", tidy(ms)}};
      for (const std::string& name : scene.observables) line[name] = observe(scene, name, initialSurface);
      metrics << line.dump() << '\n';
    }
    if (!o.frames.empty() && (k + 1) % std::max(1L, o.every) == 0) {
      char file[32];
      std::snprintf(file, sizeof file, "frame_%06ld.png", k + 1);
      render::PictureOptions picture;
      picture.outlines = bodyOutlines(*scene.world);
      render::writeParticlePicture((std::filesystem::path(o.frames) / file).string(), *scene.particles, picture);
    }
    char detail[64];
    std::snprintf(detail, sizeof detail, "%.2f ms/step", ms);
    progress.update(k + 1, detail);
  }
  progress.finish();

  const ParticleSystem& p = *scene.particles;
  const Spread perStep = spreadOf(stepMs);
  const SceneHealth health = measureHealth(scene);
  nlohmann::ordered_json stages = nlohmann::ordered_json::object();
  for (std::size_t s = 0; s < kStageCount; ++s) {
    if (p.profile().stageRuns[s] == 0) continue;
    stages[std::string(stageName(static_cast<Stage>(s)))] = tidy(quantile(stageMs[s], 0.5));
  }
  nlohmann::ordered_json observables = nlohmann::ordered_json::object();
  for (const std::string& name : scene.observables) observables[name] = observe(scene, name, initialSurface);
  const double substepsPerSecond =
      perStep.median > 0.0 ? double(p.particleCount()) * p.profile().substeps / (perStep.median * 1e-3) : 0.0;
  return {
      {"scene", scene.name},
      {"file", o.scene},
      {"particles", p.particleCount()},
      {"bodies", scene.world->GetBodyCount()},
      {"steps", steps},
      {"dt", scene.dt},
      {"threads", p.threadCount()},
      {"simd", p.simdEnabled()},
      {"ms_per_step", {{"median", tidy(perStep.median)}, {"p10", tidy(perStep.p10)}, {"p90", tidy(perStep.p90)}}},
      {"particle_substeps_per_s", std::round(substepsPerSecond)},
      {"stages", stages},
      {"simulated_time_s", tidy(p.time())},
      {"state_hash", hex(scenes::sceneStateHash(p, *scene.world))},
      {"escaped", health.escaped},
      {"nan_count", health.nanCount},
      {"max_speed", tidy(health.maxSpeed)},
      {"kinetic_energy", tidy(health.kineticEnergy)},
      {"observables", observables},
  };
}

Command addRunCommand(CLI::App& app) {
  auto options = std::make_shared<RunOptions>();
  auto assignments = std::make_shared<std::vector<std::string>>();
  CLI::App* run = app.add_subcommand("run", "Run a scene file; print a JSON summary on stdout");
  run->add_option("scene", options->scene, "Scene file (JSON, docs/scene-format.md)")->required();
  run->add_option("--set", *assignments, "Set a scene parameter, NAME=VALUE (repeatable)")
      ->check(assignmentValidator());
  auto* steps = run->add_option("--steps", options->steps, "Steps to run")->check(CLI::Range(1L, 1000000000L));
  run->add_option("--seconds", options->seconds, "Simulated seconds to run (default: the scene's duration)")
      ->check(CLI::PositiveNumber)
      ->excludes(steps);
  run->add_option("--threads", options->threads, "Worker threads (default: the scene's)")->check(CLI::Range(1, 1024));
  run->add_flag("--scalar", options->scalar, "Run the scalar kernels instead of SIMD");
  run->add_option("--metrics", options->metrics, "Write one JSON line per step to this file");
  auto* frames = run->add_option("--frames", options->frames, "Write PNG frames into this directory");
  run->add_option("--every", options->every, "A frame every this many steps")
      ->check(CLI::Range(1L, 1000000000L))
      ->needs(frames)
      ->capture_default_str();
  return {run, [options, assignments] {
            options->set = parseAssignments(*assignments);
            std::cout << runScene(*options).dump(2) << '\n';
            return 0;
          }};
}

}  // namespace surge::cli
