#include "sweep_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "assignments.h"
#include "scene_file.h"
#include "scene_metrics.h"
#include "step_stats.h"
#include "surge_front.h"

namespace surge::cli {
namespace {

struct SweepOptions {
  std::string scene = std::string(SURGE_SCENE_DIR) + "/dam_break.json";
  std::vector<std::string> set;
  std::vector<std::string> dts = {"1/30", "1/60", "1/120"};
  std::vector<int> iterations = {1, 2, 3, 4, 6, 8};
  std::vector<int> threads = {1, 2};
  std::vector<std::string> kernels = {"simd", "scalar"};
  std::string csv = "time_vs_error.csv";
};

// "1/60" or "0.0166".
double parseTime(const std::string& text) {
  const auto slash = text.find('/');
  const double value = slash == std::string::npos
                           ? std::stod(text)
                           : std::stod(text.substr(0, slash)) / std::stod(text.substr(slash + 1));
  if (!(value > 0.0) || !std::isfinite(value)) throw std::invalid_argument("dt " + text + ": must be > 0");
  return value;
}

// One run's curves, sampled after every step.
struct Trace {
  std::vector<validation::FrontSample> front;
  std::vector<double> kineticEnergy, centerX, centerY;
  std::vector<double> stepMs;
  std::uint32_t particles = 0, escaped = 0;
};

Trace runTrace(const SweepOptions& o, const std::map<std::string, double>& overrides, double dt, int iterations,
               int threads, bool simd, double endT) {
  scenes::LoadedScene scene = scenes::loadScene(o.scene, overrides, threads);
  scene.dt = static_cast<float>(dt);
  scene.particleIterations = iterations;
  scene.particles->setSimdEnabled(simd);
  const double w = scene.parameters.count("w") ? scene.parameters.at("w") : 1.0;
  const double timeScale =
      std::sqrt(2.0 * std::hypot(scene.particles->def().gravity.x, scene.particles->def().gravity.y) / w);
  Trace t;
  t.particles = scene.particles->particleCount();
  while (scene.particles->time() * timeScale < endT) {
    const auto start = std::chrono::steady_clock::now();
    scene.step();
    t.stepMs.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    const auto front = observe(scene, "front", 0.0);
    t.front.push_back({front["T"].get<double>(), front["Z"].get<double>()});
    t.kineticEnergy.push_back(measureHealth(scene).kineticEnergy);
    const auto center = observe(scene, "centerOfMass", 0.0);
    t.centerX.push_back(center[0].get<double>() / w), t.centerY.push_back(center[1].get<double>() / w);
  }
  t.escaped = measureHealth(scene).escaped;
  return t;
}

// RMS of (a - b) over RMS of b (0 when both are empty or b is all zero).
double relativeRms(const std::vector<double>& a, const std::vector<double>& b) {
  double diff = 0.0, ref = 0.0;
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t k = 0; k < n; ++k) diff += (a[k] - b[k]) * (a[k] - b[k]), ref += b[k] * b[k];
  return ref > 0.0 ? std::sqrt(diff / ref) : 0.0;
}

std::vector<double> frontZ(const Trace& t) {
  std::vector<double> z;
  for (const auto& s : t.front) z.push_back(s.Z);
  return z;
}

// RMS distance of two centre-of-mass paths (already in units of w).
double pathRms(const Trace& a, const Trace& b) {
  double sum = 0.0;
  const std::size_t n = std::min(a.centerX.size(), b.centerX.size());
  for (std::size_t k = 0; k < n; ++k)
    sum += std::pow(a.centerX[k] - b.centerX[k], 2.0) + std::pow(a.centerY[k] - b.centerY[k], 2.0);
  return n > 0 ? std::sqrt(sum / n) : 0.0;
}

int runSweep(const SweepOptions& o) {
  const std::map<std::string, double> overrides = parseAssignments(o.set);
  const auto experiment =
      validation::readMartinMoyce(std::string(SURGE_DATA_DIR) + "/martin_moyce_1952_surge_front.csv");
  const double endT = 3.33;
  std::ofstream csv(o.csv);
  if (!csv) throw std::runtime_error("cannot write '" + o.csv + "'");
  csv << "# surge sweep: " << o.scene << "; E_MM: front RMS relative error against Martin & Moyce at T in [0.41, "
      << endT << "] before the far wall; E_fast_*: against the scalar one-thread run with the same dt and iterations "
      << "(front and kinetic energy: RMS difference over the reference's RMS; com: RMS distance / w)\n";
  csv << "N,particles,dt,iterations,substep,threads,simd,ms_per_step,ms_per_sim_second,E_MM,E_fast_front,E_fast_ke,"
         "E_fast_com,escaped\n";
  for (const std::string& dtText : o.dts) {
    const double dt = parseTime(dtText);
    for (int iterations : o.iterations) {
      const Trace exact = runTrace(o, overrides, dt, iterations, 1, false, endT);
      for (int threads : o.threads) {
        for (const std::string& kernels : o.kernels) {
          const bool simd = kernels == "simd";
          const Trace t = (threads == 1 && !simd) ? exact : runTrace(o, overrides, dt, iterations, threads, simd, endT);
          const double msPerStep = quantile(t.stepMs, 0.5);
          const double wallZ = 3.9;  // The container is 4w wide: the front stops there.
          csv << (overrides.count("N") ? overrides.at("N") : 0.0) << ',' << t.particles << ',' << dtText << ','
              << iterations << ",1/" << std::lround(iterations / dt) << ',' << threads << ',' << (simd ? 1 : 0) << ','
              << msPerStep << ',' << msPerStep / dt << ',' << validation::frontRmsError(t.front, experiment, wallZ)
              << ',' << relativeRms(frontZ(t), frontZ(exact)) << ','
              << relativeRms(t.kineticEnergy, exact.kineticEnergy) << ',' << pathRms(t, exact) << ',' << t.escaped
              << '\n';
          std::cerr << "dt " << dtText << " iterations " << iterations << " threads " << threads << ' ' << kernels
                    << ": " << msPerStep << " ms/step\n";
        }
      }
    }
  }
  return 0;
}

}  // namespace

Command addSweepCommand(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* sweep = app.add_subcommand("sweep", "Run time against error on the dam break; write a CSV");
  sweep->add_option("--scene", o->scene, "Scene file (a dam break with parameter w)")->capture_default_str();
  sweep->add_option("--set", o->set, "Scene parameter NAME=VALUE (repeatable), e.g. N=100000")
      ->check(assignmentValidator());
  sweep->add_option("--dt", o->dts, "Steps (s), e.g. 1/60")->delimiter(',')->capture_default_str();
  sweep->add_option("--iterations", o->iterations, "Particle iterations")
      ->delimiter(',')
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  sweep->add_option("--threads", o->threads, "Thread counts")
      ->delimiter(',')
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  sweep->add_option("--kernels", o->kernels, "simd and/or scalar")
      ->delimiter(',')
      ->check(CLI::IsMember({"simd", "scalar"}))
      ->capture_default_str();
  sweep->add_option("--csv", o->csv, "Output CSV")->capture_default_str();
  return {sweep, [o] { return runSweep(*o); }};
}

}  // namespace surge::cli
