// The dam-break front error of tools/validation (used by `surge sweep` and the validation test).
#include "surge_front.h"

#include <gtest/gtest.h>

#include <cmath>

namespace surge::validation {
namespace {

const std::vector<FrontSample> kExperiment = {{0.5, 1.0}, {1.0, 2.0}, {2.0, 3.0}, {3.0, 3.8}};

TEST(SurgeFront, ReadsTheBundledTable) {
  const auto table = readMartinMoyce(std::string(SURGE_DATA_DIR) + "/martin_moyce_1952_surge_front.csv");
  ASSERT_EQ(table.size(), 15u);
  EXPECT_DOUBLE_EQ(table.front().T, 0.41);
  EXPECT_DOUBLE_EQ(table.back().Z, 4.11);
  EXPECT_THROW(readMartinMoyce("/nonexistent.csv"), std::runtime_error);
}

TEST(SurgeFront, InterpolatesLinearly) {
  EXPECT_DOUBLE_EQ(interpolate(kExperiment, 0.75), 1.5);
  EXPECT_DOUBLE_EQ(interpolate(kExperiment, 5.0), 3.8);  // Past the end: the last value.
}

TEST(SurgeFront, UniformTenPercentLeadIsTenPercentError) {
  std::vector<FrontSample> simulated;
  for (int k = 0; k <= 40; ++k) {
    const double T = 0.1 * k;
    simulated.push_back({T, 1.1 * interpolate(kExperiment, T)});
  }
  EXPECT_NEAR(frontRmsError(simulated, kExperiment, 100.0, 0.0, 10.0), 0.1, 1e-12);
}

TEST(SurgeFront, SamplesPastTheWallOrOutsideTheWindowDoNotCount) {
  std::vector<FrontSample> simulated = {{0.0, 1.0}, {1.0, 2.0}, {2.0, 6.0}, {3.0, 6.0}};
  // Only T = 0.5 (Z 1.5 vs 1.0) and T = 1.0 (exact) count: the others are past wallZ = 3.9.
  EXPECT_NEAR(frontRmsError(simulated, kExperiment, 3.9, 0.0, 10.0), std::sqrt(0.25 / 2.0), 1e-12);
  // Window [0.9, 10]: only T = 1.0, which is exact.
  EXPECT_NEAR(frontRmsError(simulated, kExperiment, 3.9, 0.9, 10.0), 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(frontRmsError({}, kExperiment, 3.9)));
}

}  // namespace
}  // namespace surge::validation
