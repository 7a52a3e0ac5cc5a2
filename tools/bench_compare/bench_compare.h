#pragma once
/// @file bench_compare.h
/// Compares two Google-Benchmark-style JSON result files (as `surge bench --json` or the
/// bench/ programs write them with --benchmark_repetitions) benchmark by benchmark: the
/// change of the median time and whether it is a slowdown beyond both a threshold and the
/// runs' own noise.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace surge::benchcompare {

/// Repetitions of one benchmark (times in the file's unit, converted to ms).
struct Samples {
  std::string name;
  std::vector<double> ms;
};

/// The iteration entries (not aggregates) of a results file, grouped by run name in file
/// order. Throws std::invalid_argument for a file that is not benchmark JSON.
std::vector<Samples> readSamples(const nlohmann::json& results);

struct Change {
  std::string name;
  double baseMedian = 0.0, newMedian = 0.0;  ///< ms.
  double baseSpread = 0.0, newSpread = 0.0;  ///< (max - min) / median of each side.
  double change = 0.0;                       ///< newMedian / baseMedian - 1.
  bool slower = false;  ///< change > threshold and > the larger of the two spreads.
};

struct Comparison {
  std::vector<Change> changes;        ///< Benchmarks in both files, in the base file's order.
  std::vector<std::string> onlyBase;  ///< Benchmarks missing from the new file.
  std::vector<std::string> onlyNew;
  bool anySlower() const;
};

/// `threshold` is a fraction (0.1 for 10%).
Comparison compare(const nlohmann::json& base, const nlohmann::json& next, double threshold);

/// A table of the comparison, one benchmark per line, with the verdict.
std::string formatComparison(const Comparison& comparison, double threshold);

}  // namespace surge::benchcompare
