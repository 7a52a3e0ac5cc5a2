// `surge demo`'s picture: frames of the run at the scheduled times, one panel each, the
// water moving between them, and the run's figures the same as without a picture.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "color_ramp.h"
#include "demo_command.h"
#include "png_read.h"

namespace surge {
namespace {

using test_support::PngPixels;
using test_support::readPng;

TEST(DemoFrames, StepsOfTheScheduledTimesAndTheEnd) {
  const double dt = 1.0 / 60.0;
  EXPECT_EQ(cli::demoFrameSteps(300, dt), (std::vector<int>{0, 15, 30, 60, 120, 300}));
  EXPECT_EQ(cli::demoFrameSteps(120, dt), (std::vector<int>{0, 15, 30, 60, 120}));
  EXPECT_EQ(cli::demoFrameSteps(40, dt), (std::vector<int>{0, 15, 30, 40}));
  EXPECT_EQ(cli::demoFrameSteps(1, dt), (std::vector<int>{0, 1}));
  // A coarse step: 0.25 s and 0.5 s both fall on step 1 (0.5 s), taken once.
  EXPECT_EQ(cli::demoFrameSteps(10, 0.5), (std::vector<int>{0, 1, 2, 4, 10}));
}

cli::DemoOptions smallDemo(const std::string& picture) {
  cli::DemoOptions o;
  o.particles = 2000;
  o.steps = 150;  // 2.5 s: frames at 0, 0.25, 0.5, 1, 2 and 2.5 s.
  o.threads = 1;
  o.picture = picture;
  return o;
}

std::string tempPng(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / ("surge_demo_picture_test_" + name + ".png")).string();
}

/// Pixels of `panel` in `png` whose colour is neither the panel's background nor the walls'.
std::vector<bool> waterMask(const PngPixels& png, const render::StripPanel& panel, const render::StripOptions& look) {
  std::vector<bool> mask(static_cast<std::size_t>(panel.width) * panel.height);
  for (int y = 0; y < panel.height; ++y)
    for (int x = 0; x < panel.width; ++x) {
      const render::Rgba c = png.at(panel.left + x, panel.top + y);
      mask[static_cast<std::size_t>(y) * panel.width + x] = c != look.panelBackground && c != look.wallInk;
    }
  return mask;
}

TEST(DemoPicture, OnePanelPerFrameAndTheWaterMoves) {
  const std::string path = tempPng("strip");
  const cli::DemoOptions o = smallDemo(path);
  std::optional<render::FrameStrip> strip;
  const auto report = cli::runDemo(o, &strip);
  ASSERT_TRUE(strip.has_value());
  ASSERT_FALSE(report["picture"].is_null());
  const PngPixels png = readPng(path);
  std::filesystem::remove(path);
  ASSERT_EQ(png.width, strip->image.width());
  ASSERT_EQ(png.height, strip->image.height());
  EXPECT_EQ(png.rgba, strip->image.bytes());

  const std::vector<int> steps = cli::demoFrameSteps(o.steps, o.dt);
  ASSERT_EQ(steps.size(), 6u);
  ASSERT_EQ(strip->panels.size(), steps.size());
  EXPECT_GE(strip->columns * strip->rows, static_cast<int>(steps.size()));
  const render::StripPanel& first = strip->panels.front();
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const render::StripPanel& p = strip->panels[k];
    EXPECT_NEAR(p.time, steps[k] * o.dt, 1e-4) << "panel " << k;
    EXPECT_EQ(p.width, first.width);
    EXPECT_EQ(p.height, first.height);
    EXPECT_GE(p.left, 0);
    EXPECT_GE(p.top, 0);
    EXPECT_LE(p.left + p.width, png.width);
    EXPECT_LE(p.top + p.height, png.height);
    for (std::size_t j = 0; j < k; ++j) {
      const render::StripPanel& q = strip->panels[j];
      const bool apart = p.left >= q.left + q.width || q.left >= p.left + p.width || p.top >= q.top + q.height ||
                         q.top >= p.top + p.height;
      EXPECT_TRUE(apart) << "panels " << j << " and " << k << " overlap";
    }
  }

  // Every frame shows water; its footprint changes from frame to frame (the block collapses).
  const render::StripOptions look;
  std::vector<std::vector<bool>> masks;
  for (const render::StripPanel& p : strip->panels) masks.push_back(waterMask(png, p, look));
  for (std::size_t k = 0; k < masks.size(); ++k) {
    std::size_t water = 0, moved = 0;
    for (std::size_t i = 0; i < masks[k].size(); ++i) {
      water += masks[k][i];
      if (k > 0) moved += masks[k][i] != masks[k - 1][i];
    }
    EXPECT_GT(water, masks[k].size() / 20) << "panel " << k;
    if (k > 0) {
      EXPECT_GT(moved, water / 100) << "panels " << k - 1 << " and " << k << " show the same water";
    }
  }

  // Coloured by speed: the water is still at t = 0 (all the ramp's bottom colour) and
  // moving in every later frame (colours up the ramp).
  const render::Rgba still = render::rampColor(0.0);
  auto countStill = [&](std::size_t k) {
    std::size_t n = 0, water = 0;
    const render::StripPanel& p = strip->panels[k];
    for (int y = 0; y < p.height; ++y)
      for (int x = 0; x < p.width; ++x)
        if (masks[k][static_cast<std::size_t>(y) * p.width + x]) {
          ++water;
          n += png.at(p.left + x, p.top + y) == still;
        }
    return static_cast<double>(n) / water;
  };
  EXPECT_EQ(countStill(0), 1.0);
  for (std::size_t k = 1; k < masks.size(); ++k) EXPECT_LT(countStill(k), 0.5) << "panel " << k;
}

TEST(DemoPicture, CaptionsDifferBetweenPanels) {
  const std::string path = tempPng("captions");
  std::optional<render::FrameStrip> strip;
  cli::runDemo(smallDemo(path), &strip);
  std::filesystem::remove(path);
  ASSERT_TRUE(strip.has_value());
  // The caption row just above each panel: inked, and not the same text twice.
  const render::Rgba ink = render::StripOptions{}.ink;
  std::vector<std::vector<bool>> captions;
  for (const render::StripPanel& p : strip->panels) {
    std::vector<bool> inked;
    for (int y = std::max(0, p.top - 30); y < p.top; ++y)
      for (int x = p.left; x < p.left + std::min(p.width, 300); ++x) inked.push_back(strip->image.at(x, y) == ink);
    EXPECT_GT(std::count(inked.begin(), inked.end(), true), 20);
    for (const auto& other : captions) EXPECT_NE(inked, other);
    captions.push_back(inked);
  }
}

TEST(DemoPicture, FiguresAreTheSameWithoutAPicture) {
  const std::string path = tempPng("same");
  const auto with = cli::runDemo(smallDemo(path));
  std::filesystem::remove(path);
  const auto without = cli::runDemo(smallDemo(""));
  EXPECT_TRUE(without["picture"].is_null());
  for (const char* key :
       {"particles", "substeps_per_step", "contacts", "simulated_time_s", "nan_count", "max_speed", "escaped"})
    EXPECT_EQ(with[key], without[key]) << key;
}

}  // namespace
}  // namespace surge
