// Particle frames (tools/dump): the .npy files read back with xtensor's reader and the VTK
// file read back by a parser of the legacy format, value for value. tests/check_dump.py
// reads a `surge run --dump` with numpy itself (ctest RunDump.NumpyAndVtkAgree).

#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <xtensor/xnpy.hpp>

#include "particle_dump.h"
#include "surge/particle_system.h"

namespace surge {
namespace {

std::filesystem::path freshDir(const std::string& name) {
  // The process id keeps two builds' test runs apart.
  const auto dir = std::filesystem::temp_directory_path() /
                   ("surge_dump_test_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Three particles, one in a group, with distinct values in every field.
ParticleSystem smallSystem() {
  ParticleSystemDef def;
  def.radius = 0.25f;
  ParticleSystem system(def);
  ParticleDef a;
  a.position = {1.5f, -2.25f}, a.velocity = {0.5f, 3.0f}, a.flags = kViscousParticle;
  system.createParticle(a);
  const Vec2 origin{0.0f, 0.0f};
  ParticleGroupDef g;
  g.positions = std::span(&origin, 1), g.position = {4.0f, 4.0f}, g.flags = kPowderParticle;
  system.createGroup(g);
  ParticleDef c;
  c.position = {-7.0f, 0.125f}, c.velocity = {-1.0f, 0.0f};
  system.createParticle(c);
  system.step(1.0f / 60.0f, 1);  // Weights and the sorted order, as a run's frame has them.
  return system;
}

TEST(Dump, NpyFramesHoldEveryFieldInOrder) {
  const ParticleSystem system = smallSystem();
  const auto dir = freshDir("npy");
  const std::string prefix = (dir / "step_000001").string();
  dump::writeNpyFrame(prefix, system);
  const std::size_t n = system.particleCount();
  ASSERT_EQ(n, 3u);
  const auto position = xt::load_npy<float>(prefix + "_position.npy");
  const auto velocity = xt::load_npy<float>(prefix + "_velocity.npy");
  const auto flags = xt::load_npy<std::uint32_t>(prefix + "_flags.npy");
  const auto weight = xt::load_npy<float>(prefix + "_weight.npy");
  const auto group = xt::load_npy<std::int32_t>(prefix + "_group.npy");
  ASSERT_EQ(position.shape(), (std::vector<std::size_t>{n, 2}));
  ASSERT_EQ(velocity.shape(), (std::vector<std::size_t>{n, 2}));
  ASSERT_EQ(flags.shape(), (std::vector<std::size_t>{n}));
  ASSERT_EQ(weight.shape(), (std::vector<std::size_t>{n}));
  ASSERT_EQ(group.shape(), (std::vector<std::size_t>{n}));
  int grouped = 0;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(position(i, 0), system.positionX()[i]);
    EXPECT_EQ(position(i, 1), system.positionY()[i]);
    EXPECT_EQ(velocity(i, 0), system.velocityX()[i]);
    EXPECT_EQ(velocity(i, 1), system.velocityY()[i]);
    EXPECT_EQ(flags(i), system.flags()[i]);
    EXPECT_EQ(weight(i), system.weights()[i]);
    EXPECT_EQ(group(i), system.groupSlots()[i]);
    grouped += group(i) >= 0 ? 1 : 0;
  }
  EXPECT_EQ(grouped, 1);
}

TEST(Dump, AnUnwritablePathIsAnErrorNamingTheFile) {
  const ParticleSystem system = smallSystem();
  const std::string missing = (freshDir("missing") / "no_such_dir" / "step").string();
  try {
    dump::writeNpyFrame(missing, system);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing + "_position.npy"), std::string::npos) << e.what();
  }
  EXPECT_THROW(dump::writeVtkFrame(missing + ".vtk", system, "t"), std::runtime_error);
}

// A reader of what writeVtkFrame writes: header lines, then big-endian 32-bit blocks.
class VtkReader {
 public:
  explicit VtkReader(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    text_ = bytes.str();
  }
  std::string line() {
    const std::size_t end = text_.find('\n', at_);
    std::string l = text_.substr(at_, end - at_);
    at_ = end + 1;
    return l;
  }
  std::vector<std::uint32_t> words(std::size_t count) {
    std::vector<std::uint32_t> out(count);
    for (std::size_t k = 0; k < count; ++k) {
      std::uint32_t v = 0;
      for (int b = 0; b < 4; ++b) v = (v << 8) | static_cast<unsigned char>(text_.at(at_++));
      out[k] = v;
    }
    EXPECT_EQ(text_.at(at_++), '\n') << "a block ends with a newline";
    return out;
  }
  bool atEnd() const { return at_ == text_.size(); }

 private:
  std::string text_;
  std::size_t at_ = 0;
};

TEST(Dump, VtkFrameIsLegacyBinaryPolyData) {
  const ParticleSystem system = smallSystem();
  const std::string path = (freshDir("vtk") / "step_000001.vtk").string();
  dump::writeVtkFrame(path, system, "small\nscene");
  const std::size_t n = system.particleCount();
  VtkReader vtk(path);
  EXPECT_EQ(vtk.line(), "# vtk DataFile Version 3.0");
  EXPECT_EQ(vtk.line(), "small scene");
  EXPECT_EQ(vtk.line(), "BINARY");
  EXPECT_EQ(vtk.line(), "DATASET POLYDATA");
  EXPECT_EQ(vtk.line(), "POINTS 3 float");
  const auto points = vtk.words(3 * n);
  EXPECT_EQ(vtk.line(), "VERTICES 3 6");
  const auto cells = vtk.words(2 * n);
  EXPECT_EQ(vtk.line(), "POINT_DATA 3");
  EXPECT_EQ(vtk.line(), "VECTORS velocity float");
  const auto velocity = vtk.words(3 * n);
  EXPECT_EQ(vtk.line(), "SCALARS weight float 1");
  EXPECT_EQ(vtk.line(), "LOOKUP_TABLE default");
  const auto weight = vtk.words(n);
  EXPECT_EQ(vtk.line(), "SCALARS flags unsigned_int 1");
  EXPECT_EQ(vtk.line(), "LOOKUP_TABLE default");
  const auto flags = vtk.words(n);
  EXPECT_EQ(vtk.line(), "SCALARS group int 1");
  EXPECT_EQ(vtk.line(), "LOOKUP_TABLE default");
  const auto group = vtk.words(n);
  EXPECT_TRUE(vtk.atEnd());
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(std::bit_cast<float>(points[3 * i]), system.positionX()[i]);
    EXPECT_EQ(std::bit_cast<float>(points[3 * i + 1]), system.positionY()[i]);
    EXPECT_EQ(std::bit_cast<float>(points[3 * i + 2]), 0.0f);
    EXPECT_EQ(cells[2 * i], 1u);
    EXPECT_EQ(cells[2 * i + 1], i);
    EXPECT_EQ(std::bit_cast<float>(velocity[3 * i]), system.velocityX()[i]);
    EXPECT_EQ(std::bit_cast<float>(velocity[3 * i + 1]), system.velocityY()[i]);
    EXPECT_EQ(std::bit_cast<float>(weight[i]), system.weights()[i]);
    EXPECT_EQ(flags[i], system.flags()[i]);
    EXPECT_EQ(std::bit_cast<std::int32_t>(group[i]), system.groupSlots()[i]);
  }
}

}  // namespace
}  // namespace surge
