#include "bench_command.h"

#include <algorithm>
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
#include "bench_table.h"
#include "scene_file.h"

namespace surge::cli {
namespace {

struct BenchOptions {
  std::string json;                  // Output file for a run (optional: the table is printed anyway).
  std::vector<std::string> compare;  // BASE NEW.
  // The comparison scenes of ../shared/anchors/liquidfun_scenes.md at the sizes LiquidFun was timed at.
  std::vector<std::string> scenes = {"dam_break", "dam_break@N=100000", "mixed", "bodies"};
  bool large = false;  // Also the 1M-particle dam break.
  std::vector<int> threads = {1, 2};
  int repetitions = 3;
  long steps = 240;  // Timed steps per repetition; a repetition's figure is their median.
  long warmup = 60;  // Untimed steps first (the scene's start is not its steady state).
  double threshold = 0.10;
};

// A name from the bundled scenes directory, or a path to a scene file.
std::filesystem::path sceneFile(const std::string& scene) {
  if (std::filesystem::exists(scene)) return scene;
  const std::filesystem::path bundled = std::filesystem::path(SURGE_SCENE_DIR) / (scene + ".json");
  if (std::filesystem::exists(bundled)) return bundled;
  throw std::runtime_error("no scene '" + scene + "' (neither a file nor one of " SURGE_SCENE_DIR ")");
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

int runBench(const BenchOptions& o) {
  std::vector<std::string> sceneNames = o.scenes;
  if (o.large) sceneNames.push_back("dam_break@N=1000000");
  std::vector<BenchScene> benchScenes;
  for (const std::string& text : sceneNames) benchScenes.push_back(parseBenchScene(text));  // All checked first.
  const std::vector<LiquidFunFigure> liquidFun =
      readLiquidFunFigures(std::filesystem::path(SURGE_DATA_DIR) / "liquidfun_speed.csv");
  nlohmann::ordered_json entries = nlohmann::ordered_json::array();
  std::vector<BenchRow> rows;
  for (const BenchScene& bench : benchScenes) {
    const std::filesystem::path file = sceneFile(bench.name);
    BenchRow row{bench.label, 0, {}, std::nullopt};
    for (int threads : o.threads) {
      const std::string runName = bench.label + "/threads:" + std::to_string(threads);
      std::vector<double> repetitionMedians;
      for (int r = 0; r < o.repetitions; ++r) {
        scenes::LoadedScene scene = scenes::loadScene(file, bench.overrides, threads);
        if (!row.liquidFun && scene.parameters.count("N") != 0)
          row.liquidFun = liquidFunMsPerStep(liquidFun, bench.name, scene.parameters.at("N"));
        for (long k = 0; k < o.warmup; ++k) scene.step();
        std::vector<double> stepMs(static_cast<std::size_t>(o.steps));
        for (double& ms : stepMs) {
          const auto start = std::chrono::steady_clock::now();
          scene.step();
          ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        }
        const double ms = median(stepMs);
        repetitionMedians.push_back(ms);
        row.particles = scene.particles->particleCount();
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
      row.msPerStep[threads] = median(repetitionMedians);
    }
    rows.push_back(row);
  }
  std::cout << "Median ms per step over steps " << o.warmup << ".." << o.warmup + o.steps << " (median of "
            << o.repetitions << " runs); LiquidFun's from tools/data/liquidfun_speed.csv\n\n"
            << formatBenchTable(rows, o.threads);
  if (o.json.empty()) return 0;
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
      app.add_subcommand("bench", "Time the comparison scenes beside LiquidFun's figures (and --json OUT), or compare two results (--compare)");
  auto* json = bench->add_option("--json", o->json, "Also write the runs as Google-Benchmark-style JSON here");
  auto* compare = bench->add_option("--compare", o->compare, "Compare BASE.json NEW.json; exit 3 if slower")
                      ->expected(2)
                      ->excludes(json);
  bench->add_option("--scenes", o->scenes, "Scenes (bundled names or files), each NAME or NAME@PARAM=VALUE...")
      ->delimiter(',')
      ->capture_default_str();
  bench->add_flag("--large", o->large, "Also the 1M-particle dam break (dam_break@N=1000000)");
  bench->add_option("--threads", o->threads, "Thread counts")
      ->delimiter(',')
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  bench->add_option("--repetitions", o->repetitions, "Repetitions per scene and thread count")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  bench->add_option("--steps", o->steps, "Timed steps per repetition (their median is its figure)")
      ->check(CLI::Range(1L, 1000000L))
      ->capture_default_str();
  bench->add_option("--warmup", o->warmup, "Untimed steps before timing")
      ->check(CLI::Range(0L, 1000000L))
      ->capture_default_str();
  bench->add_option("--threshold", o->threshold, "Slowdown (fraction) that fails --compare")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  (void)compare;
  return {bench, [o] {
            if (!o->compare.empty()) {
              const auto result = benchcompare::compare(readJson(o->compare[0]), readJson(o->compare[1]), o->threshold);
              std::cout << benchcompare::formatComparison(result, o->threshold);
              return result.anySlower() ? kSlowerExitCode : 0;
            }
            return runBench(*o);
          }};
}

}  // namespace surge::cli
