#include "run_command.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "assignments.h"
#include "body_outlines.h"
#include "particle_dump.h"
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

constexpr const char* kFramePrefix = "frame_";

bool isFrameFile(const std::filesystem::path& file) {
  const std::string name = file.filename().string();
  return name.rfind(kFramePrefix, 0) == 0 && file.extension() == ".png";
}

// Runs argv (argv[0] the full path) with its stdout sent to our stderr (ours carries the
// JSON summary); returns its exit status, or -1 if it could not be started or was killed.
int runProgram(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::string findExecutable(const std::string& program, const std::string& searchPath) {
  const auto executable = [](const std::filesystem::path& file) {
    std::error_code ec;
    return std::filesystem::is_regular_file(file, ec) && ::access(file.c_str(), X_OK) == 0;
  };
  if (program.empty()) return "";
  if (program.find('/') != std::string::npos) return executable(program) ? program : "";
  std::size_t begin = 0;
  while (begin <= searchPath.size()) {
    std::size_t end = searchPath.find(':', begin);
    if (end == std::string::npos) end = searchPath.size();
    const std::string dir = searchPath.substr(begin, end - begin);
    const std::filesystem::path candidate = std::filesystem::path(dir.empty() ? "." : dir) / program;
    if (executable(candidate)) return candidate.string();
    begin = end + 1;
  }
  return "";
}

double framesPerSecond(double dt, long every) { return 1.0 / (dt * static_cast<double>(std::max(1L, every))); }

std::vector<std::string> mp4Command(const std::string& ffmpeg, const std::string& framesDir, double fps,
                                    const std::string& mp4) {
  // ffmpeg expands the pattern with glob(3): escape the directory's own glob characters.
  std::string pattern;
  for (char c : std::filesystem::absolute(framesDir).lexically_normal().string()) {
    if (c == '\\' || c == '*' || c == '?' || c == '[' || c == ']' || c == '{' || c == '}') pattern += '\\';
    pattern += c;
  }
  if (pattern.empty() || pattern.back() != '/') pattern += '/';
  pattern += std::string(kFramePrefix) + "*.png";
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  // Absolute paths: never taken for an option ("-...") or a protocol ("name:...").
  return {ffmpeg,      "-nostdin",   "-hide_banner",
          "-loglevel", "error",      "-y",
          "-framerate", rate,        "-pattern_type",
          "glob",      "-i",         pattern,
          "-vf",       "pad=ceil(iw/2)*2:ceil(ih/2)*2",  // yuv420p needs even sizes.
          "-c:v",      "libx264",    "-pix_fmt",
          "yuv420p",   "-movflags",  "+faststart",
          std::filesystem::absolute(mp4).lexically_normal().string()};
}

int runCommand(const RunOptions& o, const std::string& searchPath, std::ostream& out, std::ostream& err) {
  std::string ffmpeg;
  if (!o.mp4.empty()) {
    if (o.frames.empty()) {
      err << "surge run: --mp4 needs --frames DIR (the frames it encodes)\n";
      return 2;
    }
    ffmpeg = findExecutable("ffmpeg", searchPath);
    if (ffmpeg.empty()) {
      err << "surge run: --mp4 needs ffmpeg, and there is no ffmpeg on PATH; nothing was run (install ffmpeg, "
             "or leave out --mp4 and encode the frames yourself)\n";
      return kExitNoFfmpeg;
    }
    std::error_code ec;
    if (std::filesystem::is_directory(o.frames, ec)) {
      for (const auto& entry : std::filesystem::directory_iterator(o.frames, ec)) {
        if (!isFrameFile(entry.path())) continue;
        err << "surge run: --mp4: the frames directory '" << o.frames << "' already holds " << kFramePrefix
            << "*.png files, which the video would include; nothing was run (use an empty directory)\n";
        return 1;
      }
    }
  }
  nlohmann::ordered_json summary = runScene(o);
  if (o.mp4.empty()) {
    out << summary.dump(2) << '\n';
    return 0;
  }
  const std::vector<std::string> command =
      mp4Command(ffmpeg, o.frames, framesPerSecond(summary["dt"].get<double>(), o.every), o.mp4);
  const int status = runProgram(command);
  summary["mp4"] = o.mp4;
  if (status != 0) summary["mp4"] = nullptr;
  out << summary.dump(2) << '\n';
  if (status != 0) {
    err << "surge run: ffmpeg " << (status < 0 ? "could not be run" : "failed (exit " + std::to_string(status) + ")")
        << "; the frames are in '" << o.frames << "'\n";
    return 1;
  }
  return 0;
}

// Summary: scene, file, particles, bodies, steps, dt, threads, simd, simd_width, ms_per_step {median,
// p10, p90} (wall time of Bridge::step over the steps after the first 10 %),
// particle_substeps_per_s, stages {name: median ms}, simulated_time_s, state_hash (particles
// and bodies, see state_hash.h), escaped (outside the scene's bounds), nan_count, max_speed,
// kinetic_energy, run_ms_total (every step's wall time summed), sleep {enabled,
// fell_asleep_at_s (-1: never), sleeping_steps (steps that found the particles asleep and ran
// no stage), awake_particles, sleeping_particles (after the last step)},
// capped_contact_particles (the most in one substep of the run, see
// StepProfile::cappedContactParticles), particles_stopped_at_grid_edge (summed over the run,
// StepProfile::particlesStoppedAtGridEdge), worst_over_run (the largest NaN count, escaped
// count, speed, kinetic energy and body penetration after any step), body_poses (every
// body, scene_metrics.h), observables {name: value} (docs/scene-format.md), memory_bytes {buffer:
// bytes held at the end (ParticleSystem::memoryUse), total, per_particle}; with emitters, emitted
// and dropped (particles due but beyond maxCount), summed over them.
nlohmann::ordered_json runScene(const RunOptions& o) {
  if (!o.frames.empty() && !std::filesystem::is_directory(o.frames))
    throw std::runtime_error("frames directory '" + o.frames + "' does not exist");
  if (!o.dump.empty() && !std::filesystem::is_directory(o.dump))
    throw std::runtime_error("dump directory '" + o.dump + "' does not exist");
  scenes::LoadedScene scene = scenes::loadScene(o.scene, o.set, o.threads);
  if (o.simdWidth != 0) scene.particles->setSimdWidth(o.simdWidth);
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
  std::vector<std::vector<double>> stageMs(stageNames().size());
  std::uint64_t cappedContactParticles = 0;
  std::uint64_t stoppedAtGridEdge = 0;
  long sleepingSteps = 0;      // Steps that found the particles asleep and ran no stage.
  double fellAsleepAt = -1.0;  // Simulated time the particles first fell asleep, or -1.
  double totalMs = 0.0;        // Every step's wall time, the first 10 % too.
  SceneHealth worst;   // The largest of each figure over the run's steps.
  SceneHealth latest;  // After the last step (a run has at least one).
  Progress progress("run " + scene.name, steps);
  for (long k = 0; k < steps; ++k) {
    const auto start = std::chrono::steady_clock::now();
    scene.step();
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    cappedContactParticles = std::max(cappedContactParticles, scene.particles->profile().cappedContactParticles);
    stoppedAtGridEdge += scene.particles->profile().particlesStoppedAtGridEdge;
    totalMs += ms;
    const bool ranNoStage = std::all_of(scene.particles->profile().stages.begin(), scene.particles->profile().stages.end(),
                                        [](const StageFigures& f) { return f.runs == 0; });
    if (ranNoStage && scene.particles->asleep()) ++sleepingSteps;
    if (fellAsleepAt < 0.0 && scene.particles->asleep()) fellAsleepAt = scene.particles->time();
    const SceneHealth now = measureHealth(scene);  // After the timing: it does not count.
    worst.nanCount = std::max(worst.nanCount, now.nanCount);
    worst.escaped = std::max(worst.escaped, now.escaped);
    worst.maxSpeed = std::max(worst.maxSpeed, now.maxSpeed);
    worst.kineticEnergy = std::max(worst.kineticEnergy, now.kineticEnergy);
    worst.maxBodyPenetration = std::max(worst.maxBodyPenetration, now.maxBodyPenetration);
    latest = now;
    if (k >= warmup) {
      stepMs.push_back(ms);
      for (std::size_t s = 0; s < stageNames().size(); ++s)
        stageMs[s].push_back(scene.particles->profile().stages[s].milliseconds);
    }
    if (metrics.is_open()) {
      nlohmann::ordered_json line = {{"step", k + 1},
                                     {"time", tidy(scene.particles->time())},
                                     {"ms", tidy(ms)},
                                     {"nan_count", now.nanCount},
                                     {"escaped", now.escaped},
                                     {"max_speed", tidy(now.maxSpeed)},
                                     {"body_penetration", tidy(now.maxBodyPenetration)},
                                     {"awake", scene.particles->profile().awakeParticles},
                                     {"sleeping", scene.particles->profile().sleepingParticles}};
      for (const std::string& name : scene.observables) line[name] = observe(scene, name, initialSurface);
      metrics << line.dump() << '\n';
    }
    if (!o.dump.empty() && (k + 1) % std::max(1L, o.every) == 0) {
      char name[32];
      std::snprintf(name, sizeof name, "step_%06ld", k + 1);
      const std::string prefix = (std::filesystem::path(o.dump) / name).string();
      dump::writeNpyFrame(prefix, *scene.particles);
      dump::writeVtkFrame(prefix + ".vtk", *scene.particles,
                          scene.name + ", step " + std::to_string(k + 1) + ", t = " + std::to_string(scene.particles->time()) + " s");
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
  const SceneHealth& health = latest;
  nlohmann::ordered_json stages = nlohmann::ordered_json::object();
  for (std::size_t s = 0; s < stageNames().size(); ++s) {
    if (p.profile().stages[s].runs == 0) continue;
    stages[std::string(stageNames()[s])] = tidy(quantile(stageMs[s], 0.5));
  }
  nlohmann::ordered_json observables = nlohmann::ordered_json::object();
  for (const std::string& name : scene.observables) observables[name] = observe(scene, name, initialSurface);
  const double substepsPerSecond =
      perStep.median > 0.0 ? double(p.particleCount()) * p.profile().substeps / (perStep.median * 1e-3) : 0.0;
  nlohmann::ordered_json summary = {
      {"scene", scene.name},
      {"file", o.scene},
      {"particles", p.particleCount()},
      {"bodies", scene.world->GetBodyCount()},
      {"steps", steps},
      {"dt", scene.dt},
      {"threads", p.threadCount()},
      {"simd", p.simdEnabled()},
      {"simd_width", p.simdWidth()},
      {"ms_per_step", {{"median", tidy(perStep.median)}, {"p10", tidy(perStep.p10)}, {"p90", tidy(perStep.p90)}}},
      {"particle_substeps_per_s", std::round(substepsPerSecond)},
      {"stages", stages},
      {"simulated_time_s", tidy(p.time())},
      {"state_hash", hex(scenes::sceneStateHash(p, *scene.world))},
      {"escaped", health.escaped},
      {"nan_count", health.nanCount},
      {"max_speed", tidy(health.maxSpeed)},
      {"kinetic_energy", tidy(health.kineticEnergy)},
      {"run_ms_total", tidy(totalMs)},
      {"sleep",
       {{"enabled", p.def().enableSleep},
        {"fell_asleep_at_s", tidy(fellAsleepAt)},
        {"sleeping_steps", sleepingSteps},
        {"awake_particles", p.profile().awakeParticles},
        {"sleeping_particles", p.profile().sleepingParticles}}},
      {"capped_contact_particles", cappedContactParticles},
      {"particles_stopped_at_grid_edge", stoppedAtGridEdge},
      {"worst_over_run",
       {{"nan_count", worst.nanCount},
        {"escaped", worst.escaped},
        {"max_speed", tidy(worst.maxSpeed)},
        {"kinetic_energy", tidy(worst.kineticEnergy)},
        {"body_penetration", tidy(worst.maxBodyPenetration)}}},
      {"body_poses", bodyPoses(*scene.world)},
      {"observables", observables},
  };
  // What the particle system holds at the end, by buffer (memoryUse), and per particle.
  nlohmann::ordered_json memory = nlohmann::ordered_json::object();
  std::size_t totalBytes = 0;
  for (const ParticleSystem::MemoryUse& use : p.memoryUse()) {
    memory[std::string(use.name)] = use.bytes;
    totalBytes += use.bytes;
  }
  memory["total"] = totalBytes;
  memory["per_particle"] = tidy(p.particleCount() > 0 ? double(totalBytes) / p.particleCount() : 0.0);
  summary["memory_bytes"] = memory;
  if (!scene.emitters.empty()) {
    std::uint64_t emitted = 0, dropped = 0;
    for (const scenes::Emitter& e : scene.emitters) emitted += e.emitted(), dropped += e.dropped();
    summary["emitted"] = emitted;
    summary["dropped"] = dropped;
  }
  return summary;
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
  run->add_option("--simd-width", options->simdWidth,
                  "Run the kernels of this many lanes (1 = scalar; 4, 8, 16 as the CPU has SSE2, AVX2, AVX-512)");
  run->add_option("--metrics", options->metrics, "Write one JSON line per step to this file");
  auto* frames = run->add_option("--frames", options->frames, "Write PNG frames into this directory");
  auto* dump = run->add_option("--dump", options->dump,
                               "Write particle frames into this directory: step_N_{position,velocity,flags,weight,group}"
                               ".npy (numpy.load) and step_N.vtk (VTK PolyData, ParaView)");
  auto* every = run->add_option("--every", options->every, "A frame (--frames, --dump) every this many steps")
                    ->check(CLI::Range(1L, 1000000000L))
                    ->capture_default_str();
  run->callback([frames, dump, every] {
    if (every->count() > 0 && frames->count() == 0 && dump->count() == 0)
      throw CLI::ValidationError("--every", "needs --frames or --dump");
  });
  run->add_option("--mp4", options->mp4,
                  "After the run, encode the frames into this MP4 file with ffmpeg (H.264, yuv420p, "
                  "1 / (every dt) frames per second); DIR must hold no frame_*.png yet")
      ->needs(frames);
  run->footer(
      "Exit codes: 0 success; 1 an error loading, running or encoding (message on stderr); 2 bad arguments; " +
      std::to_string(kExitNoFfmpeg) + " --mp4 given but no ffmpeg on PATH (refused before running).");
  return {run, [options, assignments] {
            options->set = parseAssignments(*assignments);
            const char* path = std::getenv("PATH");
            return runCommand(*options, path == nullptr ? "" : path, std::cout, std::cerr);
          }};
}

}  // namespace surge::cli
