// `surge bench`'s scenes and table (bench_table.h): scene specs parsed or refused by name,
// LiquidFun's figures read from the project's copy, the table's ratios.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "bench_table.h"

namespace surge::cli {
namespace {

TEST(BenchTable, SceneSpecsParse) {
  const BenchScene plain = parseBenchScene("mixed");
  EXPECT_EQ(plain.name, "mixed");
  EXPECT_TRUE(plain.overrides.empty());
  const BenchScene sized = parseBenchScene("dam_break@N=100000@A=0.5");
  EXPECT_EQ(sized.name, "dam_break");
  EXPECT_EQ(sized.label, "dam_break@N=100000@A=0.5");
  ASSERT_EQ(sized.overrides.size(), 2u);
  EXPECT_EQ(sized.overrides.at("N"), 100000.0);
  EXPECT_EQ(sized.overrides.at("A"), 0.5);
  for (const char* bad : {"", "@N=1", "dam_break@N", "dam_break@=3", "dam_break@N=ten", "dam_break@N=1x", "dam_break@"})
    EXPECT_THROW(parseBenchScene(bad), std::invalid_argument) << bad;
}

TEST(BenchTable, LiquidFunsFiguresAreTheAnchors) {
  const auto figures = readLiquidFunFigures(std::filesystem::path(SURGE_SOURCE_DIR) / "tools/data/liquidfun_speed.csv");
  // ../shared/anchors/liquidfun_scenes.md, "LiquidFun on this machine kind".
  EXPECT_EQ(liquidFunMsPerStep(figures, "dam_break", 10000), 3.74);
  EXPECT_EQ(liquidFunMsPerStep(figures, "dam_break", 100000), 47.4);
  EXPECT_EQ(liquidFunMsPerStep(figures, "mixed", 40000), 22.5);
  EXPECT_EQ(liquidFunMsPerStep(figures, "bodies", 30000), 14.9);
  EXPECT_FALSE(liquidFunMsPerStep(figures, "dam_break", 2000).has_value());
  EXPECT_FALSE(liquidFunMsPerStep(figures, "boat", 10000).has_value());
}

TEST(BenchTable, BadFigureFilesAreRefused) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "surge_bench_table_test.csv";
  for (const char* text : {"scene,N\nx,1\n", "scene,N,particles,ms_per_step\ndam_break,10000,10082\n",
                           "scene,N,particles,ms_per_step\ndam_break,ten,10082,3.7\n"}) {
    std::ofstream(file) << text;
    EXPECT_THROW(readLiquidFunFigures(file), std::runtime_error) << text;
  }
  EXPECT_THROW(readLiquidFunFigures(file.string() + ".missing"), std::runtime_error);
  std::filesystem::remove(file);
}

TEST(BenchTable, TheTableHasTheSpeedupAndTheRatio) {
  BenchRow row{"dam_break", 10082, {{1, 1.2}, {2, 0.8}}, 3.74};
  BenchRow unknown{"boat", 5228, {{1, 2.0}, {2, 1.0}}, std::nullopt};
  const std::string table = formatBenchTable({row, unknown}, {1, 2});
  EXPECT_NE(table.find("| dam_break | 10082 | 1.20 ms | 0.80 ms | 1.50x | 3.74 ms | 4.7x |"), std::string::npos) << table;
  EXPECT_NE(table.find("| boat | 5228 | 2.00 ms | 1.00 ms | 2.00x | - | - |"), std::string::npos) << table;
}

}  // namespace
}  // namespace surge::cli
