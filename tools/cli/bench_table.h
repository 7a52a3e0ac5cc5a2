#pragma once
/// @file bench_table.h
/// `surge bench`'s scenes and its table: each scene's ms per step on each thread count beside
/// LiquidFun's figure for the same scene (tools/data/liquidfun_speed.csv).

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace surge::cli {

/// A bundled scene (or scene file) with parameter overrides: "NAME" or "NAME@K=V@K2=V2".
struct BenchScene {
  std::string label;  ///< As given, e.g. "dam_break@N=100000".
  std::string name;   ///< The scene, e.g. "dam_break".
  std::map<std::string, double> overrides;
};

/// Parses "NAME[@K=V]..."; throws std::invalid_argument naming what is wrong.
BenchScene parseBenchScene(const std::string& text);

/// LiquidFun's measured speed on one scene and size.
struct LiquidFunFigure {
  std::string scene;
  double n = 0;                 ///< The scene's N parameter.
  std::uint32_t particles = 0;  ///< What that N gives.
  double msPerStep = 0;
};

/// Reads the figures (CSV with '#' comment lines and a header: scene,N,particles,ms_per_step).
std::vector<LiquidFunFigure> readLiquidFunFigures(const std::filesystem::path& file);

/// LiquidFun's ms per step for `scene` of `n`, if measured.
std::optional<double> liquidFunMsPerStep(const std::vector<LiquidFunFigure>& figures, const std::string& scene,
                                         double n);

/// One scene's results: the median ms per step on each thread count, and LiquidFun's.
struct BenchRow {
  std::string label;
  std::uint32_t particles = 0;
  std::map<int, double> msPerStep;  ///< By thread count.
  std::optional<double> liquidFun;
};

/// The table (Markdown): scene, particles, ms per step for each thread count, the speedup of
/// the most threads over one, LiquidFun's one-thread figure and how many times faster Surge is.
std::string formatBenchTable(const std::vector<BenchRow>& rows, const std::vector<int>& threads);

}  // namespace surge::cli
