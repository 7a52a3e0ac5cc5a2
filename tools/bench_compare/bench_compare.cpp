#include "bench_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

namespace surge::benchcompare {
namespace {

double toMilliseconds(double value, const std::string& unit) {
  if (unit == "ns") return value * 1e-6;
  if (unit == "us") return value * 1e-3;
  if (unit == "ms") return value;
  if (unit == "s") return value * 1e3;
  throw std::invalid_argument("unknown time_unit '" + unit + "'");
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double spread(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  const double m = median(v);
  return m > 0.0 ? (*hi - *lo) / m : 0.0;
}

}  // namespace

std::vector<Samples> readSamples(const nlohmann::json& results) {
  if (!results.is_object() || !results.contains("benchmarks") || !results["benchmarks"].is_array())
    throw std::invalid_argument("not benchmark results: no \"benchmarks\" array");
  std::vector<Samples> out;
  std::map<std::string, std::size_t> index;
  for (const auto& entry : results["benchmarks"]) {
    if (entry.value("run_type", std::string("iteration")) != "iteration") continue;  // Skip aggregates.
    const std::string name = entry.value("run_name", entry.value("name", std::string()));
    if (name.empty() || !entry.contains("real_time")) throw std::invalid_argument("benchmark entry without name or real_time");
    const double ms = toMilliseconds(entry["real_time"].get<double>(), entry.value("time_unit", std::string("ns")));
    auto [it, added] = index.emplace(name, out.size());
    if (added) out.push_back({name, {}});
    out[it->second].ms.push_back(ms);
  }
  return out;
}

bool Comparison::anySlower() const {
  return std::any_of(changes.begin(), changes.end(), [](const Change& c) { return c.slower; });
}

Comparison compare(const nlohmann::json& base, const nlohmann::json& next, double threshold) {
  const std::vector<Samples> a = readSamples(base), b = readSamples(next);
  Comparison result;
  for (const Samples& s : a) {
    const auto match = std::find_if(b.begin(), b.end(), [&](const Samples& t) { return t.name == s.name; });
    if (match == b.end()) {
      result.onlyBase.push_back(s.name);
      continue;
    }
    Change c;
    c.name = s.name;
    c.baseMedian = median(s.ms), c.newMedian = median(match->ms);
    c.baseSpread = spread(s.ms), c.newSpread = spread(match->ms);
    c.change = c.baseMedian > 0.0 ? c.newMedian / c.baseMedian - 1.0 : 0.0;
    c.slower = c.change > threshold && c.change > std::max(c.baseSpread, c.newSpread);
    result.changes.push_back(c);
  }
  for (const Samples& t : b)
    if (std::none_of(a.begin(), a.end(), [&](const Samples& s) { return s.name == t.name; }))
      result.onlyNew.push_back(t.name);
  return result;
}

std::string formatComparison(const Comparison& comparison, double threshold) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-40s %12s %12s %8s %14s  %s\n", "benchmark", "base ms", "new ms", "change",
                "noise (b/n)", "verdict");
  out += line;
  for (const Change& c : comparison.changes) {
    std::snprintf(line, sizeof line, "%-40s %12.4f %12.4f %+7.1f%% %6.1f%%/%5.1f%%  %s\n", c.name.c_str(), c.baseMedian,
                  c.newMedian, 100.0 * c.change, 100.0 * c.baseSpread, 100.0 * c.newSpread,
                  c.slower ? "SLOWER" : "ok");
    out += line;
  }
  for (const std::string& name : comparison.onlyBase) out += name + ": missing from the new results\n";
  for (const std::string& name : comparison.onlyNew) out += name + ": new (no baseline)\n";
  std::snprintf(line, sizeof line,
                "threshold: a benchmark is SLOWER when its median grew by more than %.1f%% and by more than the "
                "spread (max - min over repetitions) of either run\n",
                100.0 * threshold);
  out += line;
  return out;
}

}  // namespace surge::benchcompare
