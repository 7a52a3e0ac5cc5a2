// The benchmark comparison behind `surge bench --compare`.
#include "bench_compare.h"

#include <gtest/gtest.h>

namespace surge::benchcompare {
namespace {

// Google-Benchmark-style results: one iteration entry per repetition (ms), plus a median
// aggregate that the reader must skip.
nlohmann::json results(const std::string& name, std::vector<double> ms) {
  nlohmann::json list = nlohmann::json::array();
  for (double m : ms)
    list.push_back({{"name", name}, {"run_name", name}, {"run_type", "iteration"}, {"real_time", m * 1e6},
                    {"time_unit", "ns"}});
  list.push_back({{"name", name + "_median"}, {"run_name", name}, {"run_type", "aggregate"},
                  {"real_time", 1.0}, {"time_unit", "ns"}});
  return {{"context", nlohmann::json::object()}, {"benchmarks", list}};
}

TEST(BenchCompare, FlagsATwentyPercentSlowdown) {
  const Comparison c = compare(results("dam_break/threads:2", {10.0, 10.1, 9.9}),
                               results("dam_break/threads:2", {12.0, 12.1, 11.9}), 0.1);
  ASSERT_EQ(c.changes.size(), 1u);
  EXPECT_NEAR(c.changes[0].change, 0.2, 1e-9);
  EXPECT_TRUE(c.changes[0].slower);
  EXPECT_TRUE(c.anySlower());
  EXPECT_NE(formatComparison(c, 0.1).find("SLOWER"), std::string::npos);
}

TEST(BenchCompare, PassesAOnePercentChange) {
  const Comparison c =
      compare(results("bodies/threads:1", {10.0, 10.2, 9.8}), results("bodies/threads:1", {10.1, 10.3, 9.9}), 0.1);
  ASSERT_EQ(c.changes.size(), 1u);
  EXPECT_NEAR(c.changes[0].change, 0.01, 1e-9);
  EXPECT_FALSE(c.anySlower());
}

TEST(BenchCompare, NoisyRunsDoNotFlagWithinTheirSpread) {
  // 15% slower than base, but the runs themselves spread by 40%.
  const Comparison c = compare(results("x", {10.0, 14.0, 8.0}), results("x", {11.5, 9.0, 13.0}), 0.1);
  EXPECT_FALSE(c.anySlower());
}

TEST(BenchCompare, ReportsBenchmarksOnOneSideOnly) {
  nlohmann::json base = results("a", {1.0});
  base["benchmarks"].push_back({{"name", "b"}, {"run_name", "b"}, {"real_time", 1.0}, {"time_unit", "ms"}});
  const Comparison c = compare(base, results("c", {1.0}), 0.1);
  EXPECT_TRUE(c.changes.empty());
  EXPECT_EQ(c.onlyBase, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(c.onlyNew, (std::vector<std::string>{"c"}));
}

TEST(BenchCompare, RejectsFilesThatAreNotResults) {
  EXPECT_THROW(readSamples(nlohmann::json{{"x", 1}}), std::invalid_argument);
  nlohmann::json bad = results("a", {1.0});
  bad["benchmarks"][0]["time_unit"] = "fortnights";
  EXPECT_THROW(readSamples(bad), std::invalid_argument);
}

}  // namespace
}  // namespace surge::benchcompare
