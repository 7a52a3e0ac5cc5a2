// The step's one description (core/src/step/stage_table.h): the doc's table comes from it,
// its edges order every two stages that share data, and the profile follows it.

#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "step/stage_docs.h"
#include "step/stage_table.h"
#include "surge/error.h"
#include "surge/particle_system.h"

namespace surge {
namespace {

using detail::kStageCount;
using detail::kStages;
using detail::Phase;

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// reaches[i][j]: stage j waits, directly or not, for stage i.
std::array<std::array<bool, kStageCount>, kStageCount> reachability() {
  std::array<std::array<bool, kStageCount>, kStageCount> reaches{};
  for (std::size_t j = 0; j < kStageCount; ++j) {
    for (std::string_view before : kStages[j].after) {
      if (before.empty()) continue;
      const std::size_t i = detail::stageIndex(before);
      reaches[i][j] = true;
      for (std::size_t k = 0; k < kStageCount; ++k)
        if (reaches[k][i]) reaches[k][j] = true;  // Table order is a topological order.
    }
  }
  return reaches;
}

TEST(StageTable, ArchitectureDocShowsTheTable) {
  const std::string path = std::string(SURGE_SOURCE_DIR) + "/docs/architecture.md";
  const std::string doc = readFile(path);
  const std::string begin = "<!-- stage-table:begin (tests/stage_table_test.cpp checks it) -->\n";
  const std::string end = "<!-- stage-table:end -->";
  const std::size_t from = doc.find(begin);
  const std::size_t to = doc.find(end);
  ASSERT_NE(from, std::string::npos) << "docs/architecture.md lacks the line " << begin;
  ASSERT_NE(to, std::string::npos) << "docs/architecture.md lacks the line " << end;
  const std::string table = doc.substr(from + begin.size(), to - from - begin.size());
  if (std::getenv("SURGE_UPDATE_DOCS") != nullptr && table != detail::stageTableMarkdown()) {
    // Rewrites the doc's table from the description, for whoever changed a stage.
    std::ofstream(path) << doc.substr(0, from + begin.size()) << detail::stageTableMarkdown() << doc.substr(to);
    GTEST_SKIP() << "docs/architecture.md's stage table rewritten";
  }
  EXPECT_EQ(table, detail::stageTableMarkdown())
      << "docs/architecture.md's stage table is not the description's: run this test with SURGE_UPDATE_DOCS=1 to "
         "rewrite it, or paste:\n"
      << detail::stageTableMarkdown();
}

TEST(StageTable, PrintsTheSubstepGraph) {
  const std::string graph = detail::stageGraphText();
  std::cout << graph;
  // Every substep stage but the first waits for something, and the move comes after all
  // but the two beside the chain (the cold order and the colours it indexes).
  const std::size_t integrate = detail::stageIndex("integrate");
  const auto reaches = reachability();
  for (std::size_t i = 0; i < kStageCount; ++i) {
    if (kStages[i].phase != Phase::kSubstep) continue;
    if (kStages[i].name != "cellKeys") {
      EXPECT_NE(graph.find(" -> " + std::string(kStages[i].name) + "\n"), std::string::npos) << kStages[i].name;
    }
    if (i != integrate && kStages[i].name != "colorMixing" && kStages[i].name != "composeColdOrder") {
      EXPECT_TRUE(reaches[i][integrate]) << kStages[i].name << " is not before integrate";
    }
  }
}

// Two stages of a substep that touch the same data, one of them writing it, must be
// ordered by the graph: otherwise they may run at the same time.
TEST(StageTable, StagesSharingDataAreOrdered) {
  const auto reaches = reachability();
  for (std::size_t i = 0; i < kStageCount; ++i) {
    for (std::size_t j = i + 1; j < kStageCount; ++j) {
      if (kStages[i].phase != Phase::kSubstep || kStages[j].phase != Phase::kSubstep) continue;
      const std::uint32_t conflict = (kStages[i].writes & (kStages[j].reads | kStages[j].writes)) |
                                     (kStages[j].writes & kStages[i].reads);
      if (conflict == 0) continue;
      EXPECT_TRUE(reaches[i][j]) << kStages[j].name << " may run beside " << kStages[i].name
                                 << " though they share data (bits " << conflict << ")";
    }
  }
}

TEST(StageTable, ProfileHasOneEntryPerStage) {
  const auto names = stageNames();
  ASSERT_EQ(names.size(), kStageCount);
  EXPECT_EQ(std::set<std::string_view>(names.begin(), names.end()).size(), names.size());

  ParticleSystemDef def;
  def.threadCount = 1;
  ParticleSystem system(def);
  // Created against the grid's order, so the first substep sorts them.
  std::vector<Vec2> positions;
  for (int row = 20; row > 0; --row)
    for (int column = 20; column > 0; --column) positions.push_back({0.09f * column, 0.09f * row});
  ParticleBatchDef batch;
  batch.positions = positions;
  system.createParticles(batch);
  system.step(1.0f / 60.0f, 3);
  const StepProfile& profile = system.profile();
  ASSERT_EQ(profile.stages.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(profile.stages[i].name, names[i]);
  // The cold order is composed every substep that sorted; the cold arrays move once.
  EXPECT_EQ(profile.runs("cellKeys"), 3u);
  EXPECT_EQ(profile.runs("composeColdOrder"), profile.runs("reorderHot"));
  EXPECT_GE(profile.runs("composeColdOrder"), 1u);
  EXPECT_EQ(profile.runs("reorderCold"), 1u);
  EXPECT_EQ(profile.runs("wall"), 0u);          // No wall particle.
  EXPECT_EQ(profile.runs("limitVelocity"), 0u);  // Integrate limits and moves in one pass.
  EXPECT_THROW(profile.runs("reorder"), Error);
}

}  // namespace
}  // namespace surge
