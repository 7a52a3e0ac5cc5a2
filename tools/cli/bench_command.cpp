#include "bench_command.h"

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>
#include <vector>

#include "bench_compare.h"
#include "scene_file.h"

namespace surge::cli {
namespace {

struct BenchOptions {
  std::string json;                  // Output file for a run.
  std::vector<std::string> compare;  // BASE NEW.
  std::vector<std::string> scenes = {"dam_break", "bodies"};
  std::vector<int> threads = {1, 2};
  int repetitions = 3;
  long steps = 100;  // Timed steps per repetition.
  long warmup = 30;  // Untimed steps first (the scene's start is not its steady state).
  double threshold = 0.10;
};

// A name from the bundled scenes directory, or a path to a scene file.
std::filesystem::path sceneFile(const std::string& scene) {
  if (std::filesystem::exists(scene)) return scene;
  const std::filesystem::path bundled = std::filesystem::path(SURGE_SCENE_DIR) / (scene + ".json");
  if (std::filesystem::exists(bundled)) return bundled;
  throw std::runtime_error("no scene '" + scene + "' (neither a file nor one of " SURGE_SCENE_DIR ")");
}

int runBench(const BenchOptions& o) {
  nlohmann::ordered_json entries = nlohmann::ordered_json::array();
  for (const std::string& name : o.scenes) {
    const std::filesystem::path file = sceneFile(name);
    for (int threads : o.threads) {
      const std::string runName = name + "/threads:" + std::to_string(threads);
      for (int r = 0; r < o.repetitions; ++r) {
        scenes::LoadedScene scene = scenes::loadScene(file, {}, threads);
        for (long k = 0; k < o.warmup; ++k) scene.step();
        const auto start = std::chrono::steady_clock::now();
        for (long k = 0; k < o.steps; ++k) scene.step();
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / o.steps;
        std::cerr << runName << " repetition " << r + 1 << '/' << o.repetitions << ": " << ms << " ms/step\n";
        entries.push_back({{"name", runName},
                           {"run_name", runName},
                           {"run_type", "iteration"},
                           {"repetitions", o.repetitions},
                           {"repetition_index", r},
                           {"threads", threads},
                           {"iterations", o.steps},
                           {"real_time", ms},
                           {"cpu_time", ms},
                           {"time_unit", "ms"},
                           {"particles", scene.particles->particleCount()}});
      }
    }
  }
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  const nlohmann::ordered_json results = {{"context",
                                           {{"date", date},
                                            {"executable", "surge bench"},
                                            {"num_cpus", std::thread::hardware_concurrency()},
                                            {"steps_per_repetition", o.steps},
                                            {"warmup_steps", o.warmup}}},
                                          {"benchmarks", entries}};
  std::ofstream out(o.json);
  if (!out) throw std::runtime_error("cannot write '" + o.json + "'");
  out << results.dump(2) << '\n';
  return 0;
}

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace

Command addBenchCommand(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* bench =
      app.add_subcommand("bench", "Time the bundled scenes (--json OUT) or compare two results (--compare)");
  auto* json = bench->add_option("--json", o->json, "Run the scenes and write Google-Benchmark-style JSON here");
  auto* compare = bench->add_option("--compare", o->compare, "Compare BASE.json NEW.json; exit 3 if slower")
                      ->expected(2)
                      ->excludes(json);
  bench->add_option("--scenes", o->scenes, "Scenes (bundled names or files)")->delimiter(',')->capture_default_str();
  bench->add_option("--threads", o->threads, "Thread counts")
      ->delimiter(',')
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  bench->add_option("--repetitions", o->repetitions, "Repetitions per scene and thread count")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  bench->add_option("--steps", o->steps, "Timed steps per repetition")
      ->check(CLI::Range(1L, 1000000L))
      ->capture_default_str();
  bench->add_option("--warmup", o->warmup, "Untimed steps before timing")
      ->check(CLI::Range(0L, 1000000L))
      ->capture_default_str();
  bench->add_option("--threshold", o->threshold, "Slowdown (fraction) that fails --compare")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  bench->require_option(1, 0);
  (void)compare;
  return {bench, [o] {
            if (!o->compare.empty()) {
              const auto result = benchcompare::compare(readJson(o->compare[0]), readJson(o->compare[1]), o->threshold);
              std::cout << benchcompare::formatComparison(result, o->threshold);
              return result.anySlower() ? kSlowerExitCode : 0;
            }
            if (o->json.empty()) throw std::invalid_argument("bench: give --json OUT or --compare BASE NEW");
            return runBench(*o);
          }};
}

}  // namespace surge::cli
