// Strips of frames (tools/render): the window the panels share, the speed scale, the panels'
// pixels (speed colours, walls, clipping to the panel) and the font's glyphs.

#include "frame_strip.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "color_ramp.h"
#include "pixel_font.h"
#include "strip_view.h"

namespace surge {
namespace {

using render::ParticleSnapshot;

void add(ParticleSnapshot& s, float x, float y, float vx, float vy, bool wall) {
  s.x.push_back(x);
  s.y.push_back(y);
  s.vx.push_back(vx);
  s.vy.push_back(vy);
  s.wall.push_back(wall ? 1 : 0);
}

/// A box of wall particles [-1, 11] x [-1, 10] (floor and two sides), no water.
ParticleSnapshot box() {
  ParticleSnapshot s;
  for (float x = -1.0f; x <= 11.0f; x += 0.5f) add(s, x, -1.0f, 0, 0, true);
  for (float y = -1.0f; y <= 10.0f; y += 0.5f) {
    add(s, -1.0f, y, 0, 0, true);
    add(s, 11.0f, y, 0, 0, true);
  }
  return s;
}

TEST(StripView, BoxWideAndAsHighAsTheWaterInAnyFrame) {
  const double r = 0.05;
  ParticleSnapshot tall = box(), flat = box(), escaped = box();
  add(tall, 1.0f, 3.0f, 0, 0, false);
  add(tall, 0.0f, 0.0f, 0, 0, false);
  add(flat, 9.0f, 0.5f, 0, 0, false);
  add(flat, NAN, 1.0f, 0, 0, false);  // Non-finite: ignored.
  add(escaped, 5.0f, 500.0f, 0, 0, false);
  const Aabb both = render::stripView({tall, flat}, r);
  EXPECT_FLOAT_EQ(both.lower.x, -1.0f - 0.05f);
  EXPECT_FLOAT_EQ(both.upper.x, 11.0f + 0.05f);
  EXPECT_FLOAT_EQ(both.lower.y, -1.0f - 0.05f);
  // Headroom above the highest water (3 m, in the first frame), below the box's top (10 m).
  EXPECT_GT(both.upper.y, 3.0f + 0.05f);
  EXPECT_LT(both.upper.y, 4.0f);
  EXPECT_LT(render::stripView({flat}, r).upper.y, both.upper.y);
  // An escaped particle stretches the view to the box's top, no further.
  EXPECT_FLOAT_EQ(render::stripView({flat, escaped}, r).upper.y, 10.0f + 0.05f);

  ParticleSnapshot water;
  add(water, 0.0f, 0.0f, 0, 0, false);
  add(water, 2.0f, 1.0f, 0, 0, false);
  const Aabb free = render::stripView({water}, r);
  EXPECT_FLOAT_EQ(free.lower.x, -0.05f);
  EXPECT_FLOAT_EQ(free.upper.y, 1.05f);
  const Aabb none = render::stripView({ParticleSnapshot{}}, r);
  EXPECT_GT(none.upper.x, none.lower.x);
}

TEST(StripView, KeepRightEndCutsOnlyLongViews) {
  const Aabb longView{{0.0f, 0.0f}, {100.0f, 5.0f}};
  const Aabb cut = render::keepRightEnd(longView, 8.0);
  EXPECT_FLOAT_EQ(cut.lower.x, 60.0f);
  EXPECT_FLOAT_EQ(cut.upper.x, 100.0f);
  EXPECT_FLOAT_EQ(cut.lower.y, 0.0f);
  const Aabb kept = render::keepRightEnd(longView, 25.0);
  EXPECT_FLOAT_EQ(kept.lower.x, 0.0f);
}

TEST(StripView, SpeedTopIsTheFastestWaterRoundedUp) {
  ParticleSnapshot a = box(), b = box();
  add(a, 1.0f, 1.0f, 1.0f, 0.0f, false);
  add(b, 1.0f, 1.0f, 3.0f, -2.0f, false);  // 3.61 m/s: step 0.5 (a quarter is 0.9), top 4.
  add(b, 2.0f, 1.0f, 0.0f, 0.0f, false);
  b.vx[0] = 50.0f;  // A wall's velocity is not the water's.
  EXPECT_DOUBLE_EQ(render::stripSpeedTop({a, b}), 4.0);
  EXPECT_DOUBLE_EQ(render::stripSpeedTop({box()}), 1.0);
}

TEST(ColorRamp, EndsClampAndDiffer) {
  EXPECT_EQ(render::rampColor(-1.0), render::rampColor(0.0));
  EXPECT_EQ(render::rampColor(2.0), render::rampColor(1.0));
  EXPECT_EQ(render::rampColor(NAN), render::rampColor(0.0));
  EXPECT_NE(render::rampColor(0.0), render::rampColor(0.5));
  EXPECT_NE(render::rampColor(0.5), render::rampColor(1.0));
}

TEST(FrameStrip, PanelsShowEachFrameInSpeedColoursClippedToThePanel) {
  ParticleSnapshot still = box(), moving = box();
  still.time = 0.0;
  moving.time = 1.5;
  add(still, 2.0f, 1.0f, 0, 0, false);
  add(moving, 8.0f, 0.5f, 4.0f, 0.0f, false);  // Top of the scale below: fully fast.
  add(moving, 5.0f, 9.0f, 2.0f, 0.0f, false);  // Above the view: not drawn anywhere.
  render::StripOptions o;
  o.width = 600;
  o.speedTop = 4.0;
  o.view = Aabb{{-1.5f, -1.5f}, {11.5f, 4.0f}};
  const render::FrameStrip strip = render::drawFrameStrip({still, moving}, 0.2, o);
  ASSERT_EQ(strip.panels.size(), 2u);
  EXPECT_DOUBLE_EQ(strip.panels[1].time, 1.5);
  EXPECT_DOUBLE_EQ(strip.speedTop, 4.0);
  auto colourAt = [&](std::size_t k, double x, double y) {
    const render::PictureFrame& f = strip.panels[k].frame;
    return strip.image.at(static_cast<int>(std::floor(f.toImageX(x))), static_cast<int>(std::floor(f.toImageY(y))));
  };
  EXPECT_EQ(colourAt(0, 2.0, 1.0), render::rampColor(0.0));
  EXPECT_EQ(colourAt(1, 8.0, 0.5), render::rampColor(1.0));
  EXPECT_EQ(colourAt(1, 2.0, 1.0), o.panelBackground);  // Frame 0's water is not in frame 1.
  EXPECT_EQ(colourAt(0, 8.0, 0.5), o.panelBackground);
  EXPECT_EQ(colourAt(0, -1.0, 0.0), o.wallInk);
  EXPECT_EQ(colourAt(1, 11.0, 2.0), o.wallInk);
  // The particle above the view leaves no pixel of its colour anywhere in the image.
  const render::Rgba above = render::rampColor(0.5);
  for (int y = 0; y < strip.image.height(); ++y)
    for (int x = 0; x < strip.image.width(); ++x) ASSERT_NE(strip.image.at(x, y), above) << x << "," << y;
}

TEST(FrameStrip, RejectsNoFramesAndBadViews) {
  EXPECT_THROW(render::drawFrameStrip({}, 0.1), std::invalid_argument);
  render::StripOptions o;
  o.view = Aabb{{0.0f, 0.0f}, {0.0f, 1.0f}};
  EXPECT_THROW(render::drawFrameStrip({box()}, 0.1, o), std::invalid_argument);
}

/// The pixels of `text` drawn alone at scale 1.
std::vector<std::uint8_t> glyphPixels(const std::string& text) {
  render::Image image(8, render::kGlyphHeight + render::kGlyphDescent, {255, 255, 255, 255});
  render::drawText(image, 0, 0, text, {0, 0, 0, 255}, 1);
  return image.bytes();
}

TEST(PixelFont, LabelsHaveTheirOwnGlyphs) {
  const std::string drawn = "abcdefghijklmnopqrstuvwxyz0123456789.,:-+=/() ";
  const auto unknown = glyphPixels("~");
  std::vector<std::vector<std::uint8_t>> seen;
  for (char c : drawn) {
    const auto pixels = glyphPixels(std::string(1, c));
    EXPECT_NE(pixels, unknown) << "'" << c << "' has no glyph";
    for (const auto& other : seen) EXPECT_NE(pixels, other) << "'" << c << "' looks like an earlier glyph";
    seen.push_back(pixels);
  }
}

}  // namespace
}  // namespace surge
