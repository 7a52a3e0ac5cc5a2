#include "sweep_command.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "assignments.h"
#include "buoyancy.h"
#include "rest_compression.h"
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
  bool noRest = false;
  double restTime = 12.0;  // Simulated seconds the rest tank settles.
  std::vector<std::string> models = {"liquidFun", "accurateWater"};
  bool sleep = false;  // Also settle each rest tank with sleep on and compare.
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

// The scene file as JSON, under the named model (its particleSystem.preset).
nlohmann::ordered_json sceneUnder(const std::filesystem::path& sceneFile, const std::string& model) {
  std::ifstream in(sceneFile);
  if (!in) throw scenes::SceneError(sceneFile.filename().string() + ": cannot read the file");
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::ordered_json scene;
  try {
    scene = nlohmann::ordered_json::parse(text.str());
  } catch (const nlohmann::json::exception& e) {
    throw scenes::SceneError(sceneFile.filename().string() + ": invalid JSON: " + e.what());
  }
  if (!scene.is_object()) throw scenes::SceneError(sceneFile.filename().string() + ": not a JSON object");
  if (!scene.contains("particleSystem")) scene["particleSystem"] = nlohmann::ordered_json::object();
  if (scene["particleSystem"].is_object()) scene["particleSystem"]["preset"] = model;  // Else the loader says why.
  return scene;
}

Trace runTrace(const SweepOptions& o, const std::string& model, const std::map<std::string, double>& overrides,
               double dt, int iterations, int threads, bool simd, double endT) {
  scenes::LoadedScene scene =
      scenes::parseScene(sceneUnder(o.scene, model).dump(), std::filesystem::path(o.scene).filename().string(), overrides, threads);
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

// The scene file with its particles replaced by the rest tank's layer.
std::string restTankJson(const std::filesystem::path& sceneFile, const std::string& model, bool sleep) {
  nlohmann::ordered_json scene = sceneUnder(sceneFile, model);
  if (sleep) scene["particleSystem"]["enableSleep"] = true;
  scene.erase("particles");
  scene.erase("emitters");
  scene["groups"] = nlohmann::ordered_json::array(
      {{{"shape", {{"type", "box"}, {"halfWidth", "2 * w"}, {"halfHeight", "w / 4"}, {"center", {"2 * w", "w / 4"}}}},
        {"flags", {"water"}}}});
  return scene.dump();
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
      << "(front and kinetic energy: RMS difference over the reference's RMS; com: RMS distance / w); ";
  if (!o.noRest)
    csv << "rest_compression: layer [0, 4w] x [0, w/2] settled " << o.restTime
        << " s, surface (99th percentile of y) over N s^2 / (4w), one run per model, dt and iterations "
           "(equal substeps give the same compression); E_rest = |rest_compression - 1|; rest_drift: (max - min) of the "
           "surface over the last second (every step) / the final surface; rest_particles: the layer's count; "
           "E_buoyancy: submerged fraction - 0.5 of a box of side w/10 and half the water's density floating 8 s on "
           "the settled layer (mean over the last 4 s); ";
  else
    csv << "rest tank not run (--no-rest): rest columns empty; ";
  csv << "model: the scene's particleSystem.preset (liquidFun: LiquidFun's model; accurateWater: the accurate-water "
         "preset); ";
  if (o.sleep && !o.noRest)
    csv << "sleep_*: the rest tank settled and its box floated again with particleSystem.enableSleep: "
           "sleep_fell_asleep_s (-1: never), sleep_time_ratio (wall time of that run over the awake one's), "
           "E_sleep_surface (|its settled surface - the awake one's| / D), E_sleep_box (|its box's final position - "
           "the awake one's| / the box's side)\n";
  else
    csv << "sleep columns empty (no --sleep)\n";
  csv << "N,particles,dt,iterations,substep,threads,simd,ms_per_step,ms_per_sim_second,E_MM,E_fast_front,E_fast_ke,"
         "E_fast_com,escaped,rest_compression,E_rest,rest_drift,rest_particles,model,E_buoyancy,sleep_fell_asleep_s,"
         "sleep_time_ratio,E_sleep_surface,E_sleep_box\n";
  // The rest tank runs with the fastest variant the sweep lists: all give the same bits.
  const int restThreads = *std::max_element(o.threads.begin(), o.threads.end());
  const bool restSimd = std::find(o.kernels.begin(), o.kernels.end(), "simd") != o.kernels.end();
  for (const std::string& model : o.models) {
    for (const std::string& dtText : o.dts) {
      const double dt = parseTime(dtText);
      for (int iterations : o.iterations) {
        const std::string label = model + " dt " + dtText + " iterations " + std::to_string(iterations);
        const Trace exact = runTrace(o, model, overrides, dt, iterations, 1, false, endT);
        // One rest run per model, dt and iteration count: equal substeps settle the layer
        // to the same bits (tests/sweep_rest_test.cpp checks it), but Box2D steps the
        // floating box by dt.
        std::optional<RestResult> rest;
        std::optional<SleepComparison> sleep;
        if (!o.noRest) {
          const auto start = std::chrono::steady_clock::now();
          scenes::LoadedScene tank = loadRestTank(o.scene, overrides, restThreads, model);
          rest = settleRestTank(tank, dt, iterations, restSimd, o.restTime);
          const double settledSurface = validation::surfaceHeight(*tank.particles);
          b2Vec2 box;
          rest->buoyancyError = floatRestBox(tank, &box);
          const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          std::cerr << label << ": rest compression " << rest->compression << " (surface range over the last second "
                    << rest->drift << "), floating box " << rest->buoyancyError << ", " << seconds << " s\n";
          if (o.sleep) {
            sleep = compareSleepingRestTank(o.scene, overrides, restThreads, model, dt, iterations, restSimd, o.restTime,
                                            settledSurface, box, seconds);
            std::cerr << label << ": with sleep, asleep at " << sleep->fellAsleepAt << " s, time ratio "
                      << sleep->timeRatio << ", surface " << sleep->surfaceError << " D, box " << sleep->boxError
                      << " sides\n";
          }
        }
        for (int threads : o.threads) {
          for (const std::string& kernels : o.kernels) {
            const bool simd = kernels == "simd";
            const Trace t = (threads == 1 && !simd) ? exact
                                                    : runTrace(o, model, overrides, dt, iterations, threads, simd, endT);
            const double msPerStep = quantile(t.stepMs, 0.5);
            const double wallZ = 3.9;  // The container is 4w wide: the front stops there.
            csv << (overrides.count("N") ? overrides.at("N") : 0.0) << ',' << t.particles << ',' << dtText << ','
                << iterations << ",1/" << std::lround(iterations / dt) << ',' << threads << ',' << (simd ? 1 : 0)
                << ',' << msPerStep << ',' << msPerStep / dt << ','
                << validation::frontRmsError(t.front, experiment, wallZ) << ',' << relativeRms(frontZ(t), frontZ(exact))
                << ',' << relativeRms(t.kineticEnergy, exact.kineticEnergy) << ',' << pathRms(t, exact) << ','
                << t.escaped << ',';
            if (rest)
              csv << rest->compression << ',' << std::abs(rest->compression - 1.0) << ',' << rest->drift << ','
                  << rest->particles;
            else
              csv << ",,,";
            csv << ',' << model << ',';
            if (rest) csv << rest->buoyancyError;
            if (sleep)
              csv << ',' << sleep->fellAsleepAt << ',' << sleep->timeRatio << ',' << sleep->surfaceError << ','
                  << sleep->boxError;
            else
              csv << ",,,,";
            csv << '\n';
            std::cerr << label << " threads " << threads << ' ' << kernels << ": " << msPerStep << " ms/step\n";
          }
        }
      }
    }
  }
  return 0;
}

}  // namespace

scenes::LoadedScene loadRestTank(const std::filesystem::path& sceneFile, const std::map<std::string, double>& overrides,
                                 int threads, const std::string& model, bool sleep) {
  return scenes::parseScene(restTankJson(sceneFile, model, sleep), sceneFile.filename().string(), overrides, threads);
}

SleepComparison compareSleepingRestTank(const std::filesystem::path& sceneFile,
                                        const std::map<std::string, double>& overrides, int threads,
                                        const std::string& model, double dt, int iterations, bool simd, double seconds,
                                        double awakeSurface, b2Vec2 awakeBox, double awakeSeconds) {
  const auto start = std::chrono::steady_clock::now();
  scenes::LoadedScene tank = loadRestTank(sceneFile, overrides, threads, model, true);
  SleepComparison c;
  settleRestTank(tank, dt, iterations, simd, seconds, &c.fellAsleepAt);
  const double diameter = 2.0 * tank.particles->def().radius;
  c.surfaceError = std::abs(validation::surfaceHeight(*tank.particles) - awakeSurface) / diameter;
  b2Vec2 box;
  floatRestBox(tank, &box);
  c.boxError = (box - awakeBox).Length() / (tank.parameters.at("w") / 10.0);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  c.timeRatio = awakeSeconds > 0.0 ? elapsed / awakeSeconds : 0.0;
  return c;
}

double floatRestBox(scenes::LoadedScene& tank, b2Vec2* finalPosition) {
  const double w = tank.parameters.at("w");
  const float side = static_cast<float>(w / 10.0);
  const double stride = 1.5 * tank.particles->def().radius;  // The lattice pitch.
  const double middle = 2.0 * w;                             // The layer spans [0, 4w].
  const double surface = validation::waterLevel(*tank.particles, 0.0, 4.0 * w, stride);
  b2BodyDef bd;
  bd.type = b2_dynamicBody;
  bd.position.Set(static_cast<float>(middle), static_cast<float>(surface) + 0.5f * side);
  b2Body* box = tank.world->CreateBody(&bd);
  b2PolygonShape shape;
  shape.SetAsBox(0.5f * side, 0.5f * side);
  box->CreateFixture(&shape, 0.5f * tank.particles->def().density);
  const long steps = std::max(2L, std::lround(8.0 / tank.dt)), measured = steps / 2;
  double sum = 0.0;
  long counted = 0;  // Samples with water on both sides (NaN levels are skipped).
  for (long step = 1; step <= steps; ++step) {
    tank.step();
    if (step <= steps - measured) continue;
    // The water a box side wide on either side, a few diameters clear of it.
    const double x = box->GetPosition().x, clear = 0.5 * side + 4.0 * tank.particles->def().radius;
    const double level = 0.5 * (validation::waterLevel(*tank.particles, x - clear - side, x - clear, stride) +
                                validation::waterLevel(*tank.particles, x + clear, x + clear + side, stride));
    const double fraction = validation::submergedFraction(*box, level);
    if (std::isnan(fraction)) continue;
    sum += fraction, ++counted;
  }
  if (finalPosition != nullptr) *finalPosition = box->GetPosition();
  return counted > 0 ? sum / static_cast<double>(counted) - 0.5 : std::numeric_limits<double>::quiet_NaN();
}

RestResult settleRestTank(scenes::LoadedScene& tank, double dt, int iterations, bool simd, double seconds,
                          double* fellAsleepAt) {
  tank.dt = static_cast<float>(dt);
  tank.particleIterations = iterations;
  tank.particles->setSimdEnabled(simd);
  const long steps = std::lround(seconds / dt), lastSecond = std::lround(1.0 / dt);
  // The surface after every step of the last second: the tank's vertical oscillation has a
  // period near 1 s, so two samples 1 s apart could miss it.
  double low = 1e300, high = -1e300;
  if (fellAsleepAt != nullptr) *fellAsleepAt = -1.0;
  for (long step = 1; step <= steps; ++step) {
    tank.step();
    if (fellAsleepAt != nullptr && *fellAsleepAt < 0.0 && tank.particles->asleep()) *fellAsleepAt = tank.particles->time();
    if (step > steps - lastSecond) {
      const double surface = validation::surfaceHeight(*tank.particles);
      low = std::min(low, surface), high = std::max(high, surface);
    }
  }
  RestResult r;
  r.particles = tank.particles->particleCount();
  r.compression = validation::restCompression(*tank.particles, 4.0 * tank.parameters.at("w"));
  const double surface = validation::surfaceHeight(*tank.particles);
  r.drift = steps >= lastSecond && surface > 0.0 ? (high - low) / surface : 0.0;
  return r;
}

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
  sweep->add_option("--rest-time", o->restTime, "Simulated seconds the rest tank settles")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  sweep->add_flag("--no-rest", o->noRest, "Skip the rest tank (rest columns left empty)");
  sweep->add_flag("--sleep", o->sleep,
                  "Settle each rest tank again with particleSystem.enableSleep and compare (the sleep_* columns)");
  sweep->add_option("--models", o->models,
                    "liquidFun (LiquidFun's model) and/or accurateWater (the preset); the scene's particleSystem.preset "
                    "is set to it, and the scene's own pressureStrength or bodyContactOffset, if any, still override it")
      ->delimiter(',')
      ->check(CLI::IsMember({"liquidFun", "accurateWater"}))
      ->capture_default_str();
  return {sweep, [o] { return runSweep(*o); }};
}

}  // namespace surge::cli
