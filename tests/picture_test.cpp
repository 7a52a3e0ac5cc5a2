// Pictures of particle systems (tools/render): a PNG written to disk and read back with
// libpng has the particles' colours at their positions and the background elsewhere.

#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "particle_picture.h"
#include "png_read.h"

namespace surge {
namespace {

using test_support::PngPixels;
using test_support::readPng;

std::string tempPngPath(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / ("surge_picture_test_" + name + ".png")).string();
}

/// The pixel (column, row) holding world point p.
std::pair<int, int> pixelOf(const render::PictureFrame& frame, Vec2 p) {
  return {static_cast<int>(std::floor(frame.toImageX(p.x))), static_cast<int>(std::floor(frame.toImageY(p.y)))};
}

TEST(ParticlePicture, PngHasParticleColoursOnBackground) {
  ParticleSystemDef def;
  def.radius = 0.1f;
  ParticleSystem system(def);
  const Vec2 positions[] = {{0.0f, 0.0f}, {2.0f, 0.0f}, {0.0f, 1.0f}, {2.0f, 1.0f}};
  const Color colors[] = {{200, 30, 30, 255}, {30, 160, 60, 255}, {30, 60, 200, 128}, {200, 160, 30, 0}};
  for (int i = 0; i < 4; ++i) {
    ParticleDef particle;
    particle.position = positions[i];
    particle.color = colors[i];
    system.createParticle(particle);
  }

  render::PictureOptions options;
  options.width = 400;
  const std::string path = tempPngPath("colours");
  const render::PictureFrame frame = render::writeParticlePicture(path, system, options);
  const PngPixels png = readPng(path);
  std::filesystem::remove(path);
  ASSERT_EQ(png.width, 400);
  // The world box is 2.2 m x 1.2 m (centres plus a radius each side): the image is wider
  // than tall, and tall enough for the particles plus the margins.
  EXPECT_GT(png.height, static_cast<int>(1.2 * frame.pixelsPerMetre) + 2 * options.marginPixels);
  EXPECT_LT(png.height, png.width);
  EXPECT_EQ(png.height, render::drawParticlePicture(system, options).image.height());

  for (int i = 0; i < 4; ++i) {
    const render::Rgba expected{colors[i].r, colors[i].g, colors[i].b, 255};  // Drawn opaque.
    for (Vec2 offset : {Vec2{0.0f, 0.0f}, Vec2{0.05f, 0.0f}, Vec2{0.0f, -0.05f}}) {
      const auto [x, y] = pixelOf(frame, positions[i] + offset);
      ASSERT_GE(x, 0);
      ASSERT_GE(y, 0);
      ASSERT_LT(x, png.width);
      ASSERT_LT(y, png.height);
      EXPECT_EQ(png.at(x, y), expected) << "particle " << i << " at pixel " << x << "," << y;
    }
  }
  // y is up: the particle at y = 1 is drawn above the one at y = 0.
  EXPECT_LT(pixelOf(frame, positions[2]).second, pixelOf(frame, positions[0]).second);
  // Far from every particle: background.
  const auto [cx, cy] = pixelOf(frame, {1.0f, 0.5f});
  EXPECT_EQ(png.at(cx, cy), options.background);
  EXPECT_EQ(png.at(0, 0), options.background);
}

TEST(ParticlePicture, ASleepingSystemIsDrawnInTheSleepingShade) {
  ParticleSystemDef def;
  def.radius = 0.1f, def.gravity = {0.0f, 0.0f};
  def.enableSleep = true, def.timeToSleep = 0.0f;  // Particles at rest sleep after one step.
  ParticleSystem system(def);
  ParticleDef particle;
  particle.color = {200, 30, 30, 255};
  system.createParticle(particle);
  particle.position = {1.0f, 0.0f};
  system.createParticle(particle);
  render::PictureOptions options;
  options.width = 200;
  const auto colourAt = [&](Vec2 p) {
    const render::Picture picture = render::drawParticlePicture(system, options);
    const auto [x, y] = pixelOf(picture.frame, p);
    return picture.image.at(x, y);
  };
  EXPECT_EQ(colourAt({0.0f, 0.0f}), (render::Rgba{200, 30, 30, 255}));
  system.step(1.0f / 60.0f);
  ASSERT_TRUE(system.asleep());
  const render::Rgba g = options.sleepingShade;
  EXPECT_EQ(colourAt({0.0f, 0.0f}), (render::Rgba{static_cast<std::uint8_t>((200 + g.r + 1) / 2),
                                                   static_cast<std::uint8_t>((30 + g.g + 1) / 2),
                                                   static_cast<std::uint8_t>((30 + g.b + 1) / 2), 255}));
}

TEST(ParticlePicture, EmptySystemDrawsBackground) {
  ParticleSystem system;
  render::PictureOptions options;
  options.width = 64;
  options.marginPixels = 4;
  options.annotate = false;
  const render::Picture picture = render::drawParticlePicture(system, options);
  for (int y = 0; y < picture.image.height(); ++y)
    for (int x = 0; x < picture.image.width(); ++x) ASSERT_EQ(picture.image.at(x, y), options.background);
}

TEST(ParticlePicture, RejectsBadOptions) {
  ParticleSystem system;
  render::PictureOptions options;
  options.width = 8;
  EXPECT_THROW(render::drawParticlePicture(system, options), std::invalid_argument);
  options.width = 100;
  options.marginPixels = 50;
  EXPECT_THROW(render::drawParticlePicture(system, options), std::invalid_argument);
}

TEST(ParticlePicture, UnwritablePathThrows) {
  ParticleSystem system;
  EXPECT_THROW(render::writeParticlePicture("/nonexistent-dir/x.png", system), std::runtime_error);
}

}  // namespace
}  // namespace surge

namespace surge {
namespace {

TEST(ParticlePicture, OutlinesAreDrawnAndFitTheView) {
  ParticleSystemDef def;
  def.radius = 0.05f;
  ParticleSystem system(def);
  ParticleDef p;
  p.position = {0.0f, 0.0f};
  system.createParticle(p);
  render::PictureOptions options;
  options.annotate = false;
  // A square 2 m to the right of the only particle: the view must grow to hold it.
  options.outlines.push_back({{{2.0f, -0.5f}, {3.0f, -0.5f}, {3.0f, 0.5f}, {2.0f, 0.5f}}, true});
  const render::Picture picture = render::drawParticlePicture(system, options);
  const render::PictureFrame& f = picture.frame;
  ASSERT_LT(f.toImageX(3.0), picture.image.width());
  auto inkAt = [&](double x, double y) {
    return picture.image.at(static_cast<int>(std::floor(f.toImageX(x))), static_cast<int>(std::floor(f.toImageY(y)))) ==
           options.outlineInk;
  };
  EXPECT_TRUE(inkAt(2.5, 0.5));   // Top side.
  EXPECT_TRUE(inkAt(2.0, 0.0));   // Left side.
  EXPECT_TRUE(inkAt(2.5, -0.5));  // Bottom side, the closing segment included.
  EXPECT_FALSE(inkAt(2.5, 0.0));  // Inside: not filled.
  EXPECT_FALSE(inkAt(1.0, 0.0));  // Between the particle and the square.
}

}  // namespace
}  // namespace surge
