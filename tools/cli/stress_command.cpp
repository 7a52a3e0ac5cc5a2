#include "stress_command.h"

#include <box2d/b2_body.h>
#include <box2d/b2_fixture.h>
#include <box2d/b2_world.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <vector>

#include "scene_file.h"
#include "scene_metrics.h"
#include "step_stats.h"
#include "stress_api_actions.h"
#include "surge/particle_system_def.h"

namespace surge::cli {
namespace {

// Resident memory of this process now (MB), from /proc/self/statm; 0 where it is missing.
double residentMegabytes() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  if (!(statm >> pages >> resident)) return 0.0;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

nlohmann::json readCatalogue(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot open the stress catalogue '" + file + "'");
  nlohmann::json catalogue = nlohmann::json::parse(in);
  if (!catalogue.contains("cases") || !catalogue["cases"].is_array())
    throw std::runtime_error(file + ": \"cases\" must be an array");
  return catalogue;
}

double tidy(double v) { return std::round(v * 1e6) / 1e6; }

// The fastest point of any body (m/s): its centre's speed plus |omega| times the farthest
// corner of its fixtures' boxes. Bodies push particles as fast as they move.
double fastestBodyPoint(const b2World& world) {
  double fastest = 0.0;
  for (const b2Body* body = world.GetBodyList(); body != nullptr; body = body->GetNext()) {
    if (body->GetType() == b2_staticBody) continue;
    const b2Vec2 centre = body->GetWorldCenter();
    double reach = 0.0;
    for (const b2Fixture* f = body->GetFixtureList(); f != nullptr; f = f->GetNext()) {
      for (int32 child = 0; child < f->GetShape()->GetChildCount(); ++child) {
        const b2AABB box = f->GetAABB(child);
        for (const b2Vec2 corner : {box.lowerBound, box.upperBound, b2Vec2(box.lowerBound.x, box.upperBound.y),
                                    b2Vec2(box.upperBound.x, box.lowerBound.y)})
          reach = std::max(reach, double((corner - centre).Length()));
      }
    }
    fastest = std::max(fastest, double(body->GetLinearVelocity().Length()) +
                                    std::abs(double(body->GetAngularVelocity())) * reach);
  }
  return fastest;
}

// Dynamic and kinematic bodies whose centre of mass is outside the scene's bounds.
std::uint32_t escapedBodies(const scenes::LoadedScene& scene) {
  if (!scene.hasBounds) return 0;
  std::uint32_t escaped = 0;
  for (const b2Body* body = scene.world->GetBodyList(); body != nullptr; body = body->GetNext()) {
    if (body->GetType() == b2_staticBody) continue;
    const b2Vec2 c = body->GetWorldCenter();
    if (!(c.x >= scene.boundsLower.x && c.y >= scene.boundsLower.y && c.x <= scene.boundsUpper.x &&
          c.y <= scene.boundsUpper.y))
      ++escaped;
  }
  return escaped;
}

// Float spacing (m) at the largest coordinate of the scene's bounds: positions are only that
// precise, so a velocity set from a position difference carries that much over a substep.
double positionSpacing(const scenes::LoadedScene& scene) {
  if (!scene.hasBounds) return 0.0;
  const float far = std::max({std::abs(scene.boundsLower.x), std::abs(scene.boundsLower.y),
                              std::abs(scene.boundsUpper.x), std::abs(scene.boundsUpper.y)});
  return double(std::nextafter(far, INFINITY) - far);
}

std::string fixed(double v, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

}  // namespace

nlohmann::ordered_json runStressCase(const nlohmann::json& c, const std::string& sceneDir) {
  const std::string name = c.at("name").get<std::string>();
  std::map<std::string, double> overrides;
  if (c.contains("set"))
    for (const auto& [key, value] : c["set"].items()) overrides[key] = value.get<double>();
  const long steps = c.at("steps").get<long>();
  const double maxMemory = c.value("maxMemoryMB", 512.0), maxSeconds = c.value("maxSeconds", 60.0);
  // A soak: after settleSteps the surface height and the kinetic energy must stay put.
  const long settleSteps = c.value("settleSteps", 0L);
  double settledSurface = 0.0, settledEnergy = 0.0, surfaceDrift = 0.0, endEnergy = 0.0;
  nlohmann::ordered_json r = {{"case", name}, {"pushes", c.value("pushes", "")}, {"steps", steps}};

  const double baseline = residentMegabytes();
  double peak = baseline;
  const auto start = std::chrono::steady_clock::now();
  std::uint32_t nan = 0, escaped = 0, bodiesEscaped = 0;
  double fastest = 0.0, energy = 0.0, speedLimit = 0.0, penetration = 0.0, substep = 0.0;
  std::vector<double> stepMs;
  std::string failure;
  ApiActionTally api;
  try {
    const ApiAction action = c.contains("api") ? apiAction(c["api"].get<std::string>()) : ApiAction{};
    scenes::LoadedScene scene = scenes::loadScene(std::filesystem::path(sceneDir) / c.at("scene").get<std::string>(),
                                                  overrides);
    const int iterations = scene.particleIterations > 0
                               ? scene.particleIterations
                               : recommendedParticleIterations(scene.particles->def().gravity,
                                                               scene.particles->def().radius, scene.dt);
    // A diameter per substep, or what gravity adds in a step if that is more (a step of 1 s
    // lets a body fall 10 m/s and push the particles it lands on).
    const Vec2 g = scene.particles->def().gravity;
    const double particleLimit = std::max(2.0 * scene.particles->def().radius * iterations / scene.dt,
                                          std::hypot(double(g.x), double(g.y)) * scene.dt);
    const double precision = positionSpacing(scene) * iterations / scene.dt;
    substep = scene.dt / iterations;
    r["particles_at_start"] = scene.particles->particleCount();
    for (long k = 0; k < steps; ++k) {
      // The bodies as they enter the step push the particles during it.
      const double bodiesBefore = fastestBodyPoint(*scene.world);
      if (action) action(scene, k, api);
      const auto stepStart = std::chrono::steady_clock::now();
      scene.step();
      stepMs.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - stepStart).count());
      const SceneHealth health = measureHealth(scene);
      nan = std::max(nan, health.nanCount);
      escaped = std::max(escaped, health.escaped);
      bodiesEscaped = std::max(bodiesEscaped, escapedBodies(scene));
      fastest = std::max(fastest, health.maxSpeed);
      const double bodies = std::max(bodiesBefore, fastestBodyPoint(*scene.world));
      speedLimit = std::max(speedLimit, 2.0 * std::max(particleLimit, bodies) + precision);
      energy = std::max(energy, health.kineticEnergy);
      penetration = std::max(penetration, health.maxBodyPenetration);
      if (k % 16 == 0 || k + 1 == steps) peak = std::max(peak, residentMegabytes());
      if (settleSteps > 0 && k + 1 == settleSteps) {
        settledSurface = surfaceHeight(*scene.particles);
        settledEnergy = health.kineticEnergy;
      }
      if (settleSteps > 0 && k + 1 > settleSteps) {
        surfaceDrift = std::max(surfaceDrift, std::abs(surfaceHeight(*scene.particles) - settledSurface));
        endEnergy = health.kineticEnergy;
      }
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (seconds > maxSeconds) {
        failure = "over " + fixed(maxSeconds, 0) + " s after " + std::to_string(k + 1) + " steps";
        break;
      }
    }
    r["particles_at_end"] = scene.particles->particleCount();
  } catch (const std::exception& e) {
    failure = std::string("error: ") + e.what();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double memory = std::max(0.0, peak - baseline);
  if (failure.empty() && !api.failure.empty()) failure = api.failure;
  // A case that must be refused passes when it is, with an error naming what it expects.
  const std::string expectedError = c.value("expectError", "");
  if (!expectedError.empty()) {
    if (failure.rfind("error: ", 0) == 0 && failure.find(expectedError) != std::string::npos) {
      r["refused_with"] = failure.substr(7);
      failure.clear();
    } else {
      failure = failure.empty() ? "not refused (expected an error naming " + expectedError + ")"
                                : failure + " (expected an error naming " + expectedError + ")";
    }
  }
  if (failure.empty()) {
    if (nan != 0) failure = std::to_string(nan) + " non-finite particles";
    else if (escaped != 0) failure = std::to_string(escaped) + " particles outside the bounds";
    else if (bodiesEscaped != 0) failure = std::to_string(bodiesEscaped) + " bodies outside the bounds";
    else if (penetration > speedLimit * substep)
      failure = "a particle " + fixed(penetration, 3) + " m inside a body, deeper than the speed bound moves in a substep";
    else if (fastest > speedLimit) failure = "a particle at " + fixed(fastest, 3) + " m/s, over the limit";
    else if (settleSteps > 0 && surfaceDrift > c.at("maxSurfaceDrift").get<double>())
      failure = "the surface moved " + fixed(surfaceDrift, 4) + " m after settling";
    else if (settleSteps > 0 && endEnergy > c.at("maxKineticEnergyAtEnd").get<double>())
      failure = "kinetic energy " + fixed(endEnergy, 4) + " J at the end, settled it was " + fixed(settledEnergy, 4);
    else if (memory > maxMemory) failure = fixed(memory, 0) + " MB, over " + fixed(maxMemory, 0) + " MB";
  }
  r["nan"] = nan;
  r["escaped"] = escaped;
  r["bodies_escaped"] = bodiesEscaped;
  r["max_speed"] = tidy(fastest);
  r["speed_limit"] = tidy(speedLimit);
  r["max_kinetic_energy"] = tidy(energy);
  r["max_body_penetration"] = tidy(penetration);
  r["max_body_penetration_allowed"] = tidy(speedLimit * substep);
  if (settleSteps > 0) {
    r["surface_drift_m"] = tidy(surfaceDrift);
    r["kinetic_energy_settled"] = tidy(settledEnergy);
    r["kinetic_energy_at_end"] = tidy(endEnergy);
  }
  if (c.contains("api")) {
    r["api_calls"] = api.calls;
    r["api_refused"] = api.refused;
  }
  r["memory_mb"] = tidy(memory);
  r["max_memory_mb"] = maxMemory;
  r["ms_per_step_median"] = stepMs.empty() ? 0.0 : tidy(spreadOf(stepMs).median);
  r["wall_s"] = tidy(wall);
  r["max_wall_s"] = maxSeconds;
  r["pass"] = failure.empty();
  if (!failure.empty()) r["failure"] = failure;
  return r;
}

int stressCommand(const StressOptions& o, std::ostream& out) {
  const nlohmann::json catalogue = readCatalogue(o.catalogue);
  const std::string sceneDir = std::filesystem::path(o.catalogue).parent_path().string();
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  bool found = o.only.empty();
  out << "| case | what it pushes | NaN | escaped (particles + bodies) | max speed / bound (m/s) | max KE (J) | "
         "body penetration / bound (m) | memory (MB) | ms/step | wall (s) | result |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|\n";
  bool allPassed = true;
  for (const nlohmann::json& c : catalogue["cases"]) {
    const std::string name = c.at("name").get<std::string>();
    if (!o.only.empty() ? name != o.only : !(o.all || c.value("quick", false))) continue;
    found = true;
    const nlohmann::ordered_json r = runStressCase(c, sceneDir);
    const bool pass = r["pass"].get<bool>();
    allPassed = allPassed && pass;
    out << "| " << name << " | " << r["pushes"].get<std::string>() << " | " << r["nan"] << " | " << r["escaped"]
        << " + " << r["bodies_escaped"] << " | " << fixed(r["max_speed"], 2) << " / " << fixed(r["speed_limit"], 2) << " | "
        << fixed(r["max_kinetic_energy"], 3) << " | " << fixed(r["max_body_penetration"], 3) << " / "
        << fixed(r["max_body_penetration_allowed"], 3) << " | " << fixed(r["memory_mb"], 0) << " | "
        << fixed(r["ms_per_step_median"], 3) << " | " << fixed(r["wall_s"], 1) << " | "
        << (pass ? "pass" : "FAIL: " + r["failure"].get<std::string>());
    if (r.contains("refused_with")) out << " (refused: " << r["refused_with"].get<std::string>() << ")";
    if (r.contains("api_calls"))
      out << " (API: " << r["api_calls"] << " calls, " << r["api_refused"] << " refused)";
    if (r.contains("surface_drift_m")) {
      out << " (surface drift " << fixed(r["surface_drift_m"], 4) << " m, kinetic energy " << fixed(r["kinetic_energy_settled"], 4)
          << " J settled, " << fixed(r["kinetic_energy_at_end"], 4) << " J at the end)";
    }
    out << " |\n";
    out.flush();
    results.push_back(r);
  }
  if (!found) throw std::runtime_error("no stress case named '" + o.only + "' in " + o.catalogue);
  if (!o.json.empty()) {
    std::ofstream file(o.json);
    if (!file) throw std::runtime_error("cannot write '" + o.json + "'");
    file << results.dump(2) << '\n';
  }
  return allPassed ? 0 : 1;
}

Command addStressCommand(CLI::App& app) {
  auto options = std::make_shared<StressOptions>();
  options->catalogue = std::string(SURGE_SCENE_DIR) + "/stress/catalogue.json";
  CLI::App* stress = app.add_subcommand("stress", "Run the stability catalogue; print a table of figures and pass/fail");
  auto* all = stress->add_flag("--all", options->all, "Every case (default: the quick ones, a few seconds)");
  // The default, named for scripts that want to say so.
  stress->add_flag("--quick", options->quick, "The quick cases (the default; part of ctest, label stress)")->excludes(all);
  stress->add_option("--case", options->only, "Only this case");
  stress->add_option("--catalogue", options->catalogue, "The catalogue file")->capture_default_str();
  stress->add_option("--json", options->json, "Also write the results as JSON to this file");
  stress->footer("Exit codes: 0 every case passed; 1 a case failed (the table says why); 2 bad arguments.");
  return {stress, [options] { return stressCommand(*options, std::cout); }};
}

}  // namespace surge::cli
