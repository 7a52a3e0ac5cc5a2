// Choosing the kernel width: the widths on offer, setSimdWidth and SURGE_SIMD_WIDTH.

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "surge/particle_system.h"

namespace surge {
namespace {

// Sets an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) had_ = true, old_ = old;
    setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (had_) {
      setenv(name_, old_.c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  bool had_ = false;
  std::string old_;
};

TEST(SimdWidth, WidthsStartWithScalarAndRiseAndANewSystemRunsTheWidest) {
  const ScopedEnv none("SURGE_SIMD_WIDTH", "");
  const std::vector<std::size_t> widths = simdWidths();
  ASSERT_FALSE(widths.empty());
  EXPECT_EQ(widths.front(), 1u);
  for (std::size_t k = 1; k < widths.size(); ++k) EXPECT_GT(widths[k], widths[k - 1]);
#if !SURGE_SIMD
  EXPECT_EQ(widths.size(), 1u);
#endif
  ParticleSystem system(ParticleSystemDef{});
  EXPECT_EQ(system.simdWidth(), widths.back());
  EXPECT_EQ(system.simdEnabled(), widths.back() > 1);
}

TEST(SimdWidth, SetSimdWidthTakesEveryOfferedWidthAndRefusesOthersChangingNothing) {
  ParticleSystem system(ParticleSystemDef{});
  for (const std::size_t width : simdWidths()) {
    system.setSimdWidth(width);
    EXPECT_EQ(system.simdWidth(), width);
    EXPECT_EQ(system.simdEnabled(), width > 1);
  }
  system.setSimdWidth(1);
  for (const std::size_t refused : {std::size_t{0}, std::size_t{3}, std::size_t{32}}) {
    try {
      system.setSimdWidth(refused);
      ADD_FAILURE() << refused << " lanes were accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
      EXPECT_NE(std::string(e.what()).find(std::to_string(refused) + " lanes"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("available: 1"), std::string::npos) << e.what();
    }
    EXPECT_EQ(system.simdWidth(), 1u);
  }
  system.setSimdEnabled(true);
  EXPECT_EQ(system.simdWidth(), simdWidths().back());
  system.setSimdEnabled(false);
  EXPECT_EQ(system.simdWidth(), 1u);
}

TEST(SimdWidth, EnvironmentChoosesTheWidthOfNewSystems) {
  for (const std::size_t width : simdWidths()) {
    const ScopedEnv chosen("SURGE_SIMD_WIDTH", std::to_string(width).c_str());
    EXPECT_EQ(ParticleSystem(ParticleSystemDef{}).simdWidth(), width);
  }
  for (const char* bad : {"3", "sixteen", "-4", "16x", "99999999999999999999999"}) {
    const ScopedEnv chosen("SURGE_SIMD_WIDTH", bad);
    try {
      ParticleSystem system(ParticleSystemDef{});
      ADD_FAILURE() << "SURGE_SIMD_WIDTH=" << bad << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
      EXPECT_NE(std::string(e.what()).find(std::string("SURGE_SIMD_WIDTH=") + bad), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace surge
