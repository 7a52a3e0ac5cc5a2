// The rest compression of `surge sweep` (tools/validation/rest_compression, the rest tank of
// tools/cli/sweep_command): the measure on hand-made lattices, the tank before and after
// settling, rest runs shared by equal substeps, and the CSV's rest columns with and without
// --no-rest. (No timing here.)
#include <box2d/b2_body.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <span>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "rest_compression.h"
#include "scene_file.h"
#include "state_hash.h"
#include "surge/particle_flags.h"
#include "sweep_command.h"

namespace surge {
namespace {

const std::filesystem::path kDamBreak = std::filesystem::path(SURGE_SCENE_DIR) / "dam_break.json";
constexpr double kStride = 0.075;  // 0.75 D at r = 0.05.

ParticleSystem emptySystem() {
  ParticleSystemDef def;
  def.radius = 0.05f;
  return ParticleSystem(def);
}

void addParticle(ParticleSystem& system, double x, double y, std::uint32_t flags = kWaterParticle) {
  ParticleDef def;
  def.flags = flags;
  def.position = {static_cast<float>(x), static_cast<float>(y)};
  system.createParticle(def);
}

TEST(RestCompression, SurfaceIsThe99thPercentileOfTheWaterHeights) {
  ParticleSystem system = emptySystem();
  for (int i = 0; i < 100; ++i) addParticle(system, 0.01 * i, i);
  addParticle(system, 0.0, 1000.0, kWallParticle);  // Walls are not water.
  // numpy.percentile(range(100), 99) = 98.01.
  EXPECT_NEAR(validation::surfaceHeight(system), 98.01, 1e-9);
  EXPECT_EQ(validation::surfaceHeight(emptySystem()), 0.0);
}

TEST(RestCompression, UnsteppedLatticeIsOneRowBelowItsPackingHeight) {
  // 40 columns x 10 rows at the lattice pitch over a width of 40 pitches: the packing height
  // is 10 pitches, the top row of centres is at 9 pitches.
  ParticleSystem system = emptySystem();
  for (int row = 0; row < 10; ++row)
    for (int column = 0; column < 40; ++column) addParticle(system, column * kStride, row * kStride);
  for (int column = 0; column < 40; ++column) addParticle(system, column * kStride, 5.0, kWallParticle);
  const double width = 40 * kStride;
  EXPECT_NEAR(validation::latticeHeight(system, width), 10 * kStride, 1e-6);
  EXPECT_NEAR(validation::latticeHeight(system, width, 0.1), 400 * 0.01 / width, 1e-9);
  EXPECT_NEAR(validation::restCompression(system, width), 0.9, 1e-5);
  EXPECT_EQ(validation::latticeHeight(system, 0.0), 0.0);
  EXPECT_EQ(validation::restCompression(system, 0.0), 0.0);
}

// Distinct values of a coordinate, rounded to 1e-4 m.
std::size_t distinct(std::span<const float> values) {
  std::set<long> seen;
  for (float v : values) seen.insert(std::lround(v * 1e4));
  return seen.size();
}

TEST(RestTank, IsTheBlockAsALayerOnTheLatticeAndMeasuresOneWithinLatticeRounding) {
  scenes::LoadedScene tank = cli::loadRestTank(kDamBreak, {{"N", 1000}}, 1);
  const ParticleSystem& p = *tank.particles;
  const double w = tank.parameters.at("w");
  ASSERT_NEAR(w, std::sqrt(500.0) * kStride, 1e-9);
  for (std::uint32_t i = 0; i < p.particleCount(); ++i) {
    ASSERT_EQ(p.flags()[i] & kWallParticle, 0u);
    ASSERT_GE(p.positionX()[i], -1e-4f);
    ASSERT_LE(p.positionX()[i], 4.0 * w + 1e-4);
    ASSERT_GE(p.positionY()[i], -1e-4f);
    ASSERT_LE(p.positionY()[i], 0.5 * w + 1e-4);
  }
  const std::size_t rows = distinct(p.positionY()), columns = distinct(p.positionX());
  ASSERT_EQ(rows * columns, p.particleCount()) << "a full lattice";
  EXPECT_NEAR(static_cast<double>(p.particleCount()), 1000.0, 100.0) << "the block's N particles";
  // Centres: rows - 1 pitches high; packing: N s^2 / (4w), where columns * s is in (4w, 4w + s].
  const double compression = validation::restCompression(p, 4.0 * w);
  const double expected = (rows - 1.0) / rows * 4.0 * w / (columns * kStride);
  EXPECT_NEAR(compression, expected, 1e-5);
  EXPECT_LT(compression, 1.0 - 1.0 / rows + 1e-6);
  EXPECT_GT(compression, 1.0 - 1.0 / rows - kStride / (4.0 * w) - 1e-6);
  int staticBodies = 0, otherBodies = 0;
  for (const b2Body* b = tank.world->GetBodyList(); b != nullptr; b = b->GetNext())
    (b->GetType() == b2_staticBody ? staticBodies : otherBodies) += 1;
  EXPECT_EQ(staticBodies, 1) << "the dam break's container of edges";
  EXPECT_EQ(otherBodies, 0);
}

TEST(RestTank, SettlingCompressesTheLayer) {
  scenes::LoadedScene tank = cli::loadRestTank(kDamBreak, {{"N", 1000}}, 1);
  const double w = tank.parameters.at("w");
  const double unstepped = validation::restCompression(*tank.particles, 4.0 * w);
  const cli::RestResult r = cli::settleRestTank(tank, 1.0 / 60.0, 3, true, 4.0);
  RecordProperty("settled_compression", std::to_string(r.compression));
  EXPECT_NEAR(tank.particles->time(), 4.0, 1e-4) << "240 steps of 1/60 s";
  EXPECT_EQ(r.particles, tank.particles->particleCount());
  EXPECT_DOUBLE_EQ(r.compression, validation::restCompression(*tank.particles, 4.0 * w));
  EXPECT_LT(r.compression, unstepped - 0.04) << "unstepped " << unstepped;
  EXPECT_LT(r.compression, 1.0);
  EXPECT_GT(r.compression, 0.7);
  EXPECT_GT(r.drift, 0.0) << "the surface still moves a little";
  EXPECT_LT(r.drift, 0.03);
  for (std::uint32_t i = 0; i < tank.particles->particleCount(); ++i) {
    ASSERT_TRUE(std::isfinite(tank.particles->positionY()[i]));
    ASSERT_GT(tank.particles->positionY()[i], -0.1f);
  }
}

TEST(RestTank, EqualSubstepsGiveTheSameBits) {
  // What lets the sweep share one rest run between 1/30 s x 2 and 1/60 s x 1.
  auto settled = [](double dt, int iterations) {
    scenes::LoadedScene tank = cli::loadRestTank(kDamBreak, {{"N", 400}}, 1);
    const cli::RestResult r = cli::settleRestTank(tank, dt, iterations, true, 2.0);
    return std::make_pair(scenes::particleStateHash(*tank.particles), r.compression);
  };
  const auto coarse = settled(1.0 / 30.0, 2), fine = settled(1.0 / 60.0, 1), other = settled(1.0 / 60.0, 2);
  EXPECT_EQ(coarse.first, fine.first);
  EXPECT_EQ(coarse.second, fine.second);
  EXPECT_NE(other.first, fine.first);
}

struct Csv {
  std::vector<std::string> comments, header;
  std::vector<std::vector<std::string>> rows;
};

std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();  // getline drops a last empty field.
  return fields;
}

Csv runSweep(const std::string& options, const std::string& name) {
  const std::filesystem::path file = std::filesystem::path(::testing::TempDir()) / name;
  std::filesystem::remove(file);
  CLI::App app;
  cli::Command sweep = cli::addSweepCommand(app);
  app.parse("sweep --set N=200 --dt 1/30,1/60 --iterations 1,2 --threads 1,2 --kernels simd,scalar --csv " +
                file.string() + " " + options,
            false);
  EXPECT_EQ(sweep.run(), 0);
  Csv csv;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind('#', 0) == 0)
      csv.comments.push_back(line);
    else if (csv.header.empty())
      csv.header = splitFields(line);
    else
      csv.rows.push_back(splitFields(line));
  }
  return csv;
}

std::size_t column(const Csv& csv, const std::string& name) {
  for (std::size_t k = 0; k < csv.header.size(); ++k)
    if (csv.header[k] == name) return k;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST(SweepRest, CsvHasTheRestColumnsOneFigurePerSubstepAndModel) {
  const Csv csv = runSweep("--rest-time 2", "sweep_rest.csv");
  ASSERT_EQ(csv.rows.size(), 32u);  // 16 per model.
  const std::vector<std::string> tail(csv.header.end() - 10, csv.header.end());
  EXPECT_EQ(tail, (std::vector<std::string>{"rest_compression", "E_rest", "rest_drift", "rest_particles", "model",
                                            "E_buoyancy", "sleep_fell_asleep_s", "sleep_time_ratio", "E_sleep_surface",
                                            "E_sleep_box"}));
  ASSERT_EQ(csv.comments.size(), 1u);
  EXPECT_NE(csv.comments[0].find("settled 2 s"), std::string::npos) << csv.comments[0];
  const std::size_t c = column(csv, "rest_compression"), e = column(csv, "E_rest"), n = column(csv, "rest_particles");
  const std::size_t substep = column(csv, "substep"), model = column(csv, "model"), b = column(csv, "E_buoyancy");
  std::map<std::string, std::string> bySubstep, byStep;  // model and substep -> compression; model, dt, iterations -> buoyancy
  for (const auto& row : csv.rows) {
    ASSERT_EQ(row.size(), csv.header.size());
    EXPECT_TRUE(row[model] == "liquidFun" || row[model] == "accurateWater") << row[model];
    const double compression = std::stod(row[c]);
    EXPECT_GT(compression, 0.2);
    EXPECT_LT(compression, 1.5);
    EXPECT_NEAR(std::stod(row[e]), std::abs(compression - 1.0), 1e-5);
    EXPECT_GE(std::stod(row[column(csv, "rest_drift")]), 0.0);
    EXPECT_TRUE(std::isfinite(std::stod(row[b]))) << "the floating box had water beside it all along";
    const auto [known, added] = bySubstep.emplace(row[model] + " " + row[substep], row[c]);
    EXPECT_EQ(known->second, row[c]) << "substep " << row[substep] << ": dt, iterations, threads and kernels share it";
    const std::string step = row[model] + " " + row[column(csv, "dt")] + " " + row[column(csv, "iterations")];
    const auto [same, fresh] = byStep.emplace(step, row[b]);
    EXPECT_EQ(same->second, row[b]) << step << ": threads and kernels share the floating box";
  }
  EXPECT_EQ(bySubstep.size(), 6u) << "substeps 1/30, 1/60, 1/120 for each model";
  EXPECT_NE(bySubstep["liquidFun 1/30"], bySubstep["liquidFun 1/120"]);
  EXPECT_NE(bySubstep["liquidFun 1/60"], bySubstep["accurateWater 1/60"]);
  EXPECT_EQ(byStep.size(), 8u);
  EXPECT_NE(byStep["liquidFun 1/30 2"], byStep["liquidFun 1/60 1"]) << "the same substep, not the same box";
  // The figures are the rest tank's: settle it and float the box here the same way.
  for (const char* name : {"liquidFun", "accurateWater"}) {
    scenes::LoadedScene tank = cli::loadRestTank(kDamBreak, {{"N", 200}}, 2, name);
    const cli::RestResult direct = cli::settleRestTank(tank, 1.0 / 60.0, 2, true, 2.0);
    EXPECT_NEAR(std::stod(bySubstep[std::string(name) + " 1/120"]), direct.compression, 1e-5 * direct.compression)
        << name;
    EXPECT_NEAR(std::stod(byStep[std::string(name) + " 1/60 2"]), cli::floatRestBox(tank), 1e-5) << name;
    EXPECT_EQ(std::stoul(csv.rows[0][n]), direct.particles);
  }
}

TEST(SweepRest, SleepColumnsCompareTheSleepingRestTankWithTheAwakeOne) {
  const Csv csv = runSweep("--rest-time 6 --sleep --models liquidFun", "sweep_sleep.csv");
  ASSERT_EQ(csv.rows.size(), 16u);
  EXPECT_NE(csv.comments[0].find("sleep_fell_asleep_s"), std::string::npos) << csv.comments[0];
  const std::size_t asleep = column(csv, "sleep_fell_asleep_s"), ratio = column(csv, "sleep_time_ratio");
  const std::size_t surface = column(csv, "E_sleep_surface"), box = column(csv, "E_sleep_box");
  std::map<std::string, std::string> fellAsleep;  // dt and iterations -> the sleeping run's moment.
  for (const auto& row : csv.rows) {
    ASSERT_EQ(row.size(), csv.header.size());
    const double at = std::stod(row[asleep]);
    EXPECT_TRUE(at == -1.0 || (at > 0.0 && at <= 6.0 + 1e-6)) << at;
    EXPECT_GT(std::stod(row[ratio]), 0.0);
    EXPECT_GE(std::stod(row[surface]), 0.0);
    EXPECT_LT(std::stod(row[surface]), 5.0) << "the sleeping tank's surface is the awake one's, within a few D";
    EXPECT_TRUE(std::isfinite(std::stod(row[box])));
    fellAsleep.emplace(row[column(csv, "dt")] + " " + row[column(csv, "iterations")], row[asleep]);
  }
  // The moment is the sleeping rest tank's: settle it here the same way.
  scenes::LoadedScene tank = cli::loadRestTank(kDamBreak, {{"N", 200}}, 2, "liquidFun", true);
  tank.dt = 1.0f / 60.0f, tank.particleIterations = 2;
  double at = -1.0;
  for (int k = 0; k < 360 && at < 0.0; ++k) {
    tank.step();
    if (tank.particles->asleep()) at = tank.particles->time();
  }
  EXPECT_NEAR(std::stod(fellAsleep["1/60 2"]), at, 1e-4);
}

TEST(SweepRest, NoRestLeavesTheRestColumnsEmpty) {
  const Csv csv = runSweep("--no-rest --models liquidFun", "sweep_no_rest.csv");
  ASSERT_EQ(csv.rows.size(), 16u);
  ASSERT_EQ(csv.comments.size(), 1u);
  EXPECT_NE(csv.comments[0].find("--no-rest"), std::string::npos);
  const std::size_t first = column(csv, "rest_compression");
  EXPECT_EQ(first, csv.header.size() - 10);
  for (const auto& row : csv.rows) {
    ASSERT_EQ(row.size(), csv.header.size());
    for (std::size_t k = first; k < first + 4; ++k) EXPECT_EQ(row[k], "") << csv.header[k];
    EXPECT_EQ(row[column(csv, "model")], "liquidFun");
    EXPECT_EQ(row[column(csv, "E_buoyancy")], "");
    EXPECT_FALSE(row[column(csv, "E_MM")].empty()) << "the dam break still runs";
  }
}

}  // namespace
}  // namespace surge
