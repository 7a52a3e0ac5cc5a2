// Colour mixing: touching colour-mixing particles exchange colour, the total of every
// channel is kept exactly, particles without the flag keep theirs, and colours follow
// their particles through the sort (checked by handle).
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "color_mixing.h"
#include "surge/particle_system.h"

namespace surge {
namespace {

constexpr float kRadius = 0.05f;

GroupHandle addBlock(ParticleSystem& system, Vec2 center, std::uint32_t flags, Color color) {
  const Shape box = Shape::box(0.3f, 0.3f);
  ParticleGroupDef def;
  def.shape = &box;
  def.position = center;
  def.flags = flags;
  def.color = color;
  return system.createGroup(def);
}

std::array<std::uint64_t, 4> channelSums(const ParticleSystem& system) {
  std::array<std::uint64_t, 4> sum{};
  for (Color c : system.colors()) sum[0] += c.r, sum[1] += c.g, sum[2] += c.b, sum[3] += c.a;
  return sum;
}

TEST(ColorMixing, TouchingBlocksMixAndKeepTheirTotalColour) {
  for (bool mixing : {true, false}) {
    ParticleSystemDef def;
    def.radius = kRadius;
    def.gravity = {0.0f, 0.0f};
    ParticleSystem system(def);
    const std::uint32_t flags = mixing ? std::uint32_t{kColorMixingParticle} : 0u;
    const GroupHandle red = addBlock(system, {-0.3f, 0.0f}, flags, {255, 0, 0, 255});
    const GroupHandle blue = addBlock(system, {0.3f + 0.075f, 0.0f}, flags, {0, 0, 255, 255});
    const auto before = channelSums(system);
    for (int k = 0; k < 30; ++k) system.step(1.0f / 60.0f, 3);
    EXPECT_EQ(channelSums(system), before);
    EXPECT_EQ(system.profile().runs("colorMixing"), mixing ? 3u : 0u);
    // Colours by handle: the red block's particles nearest the blue one turned bluish.
    std::uint32_t mixed = 0;
    for (ParticleHandle h : system.groupParticles(red)) {
      const Color c = system.colors()[system.indexOf(h)];
      mixed += c.b > 0;
      EXPECT_EQ(c.a, 255);
      EXPECT_EQ(c.g, 0);
    }
    for (ParticleHandle h : system.groupParticles(blue)) mixed += system.colors()[system.indexOf(h)].r > 0;
    if (mixing) {
      EXPECT_GT(mixed, 20u);
    } else {
      EXPECT_EQ(mixed, 0u);
    }
  }
}

TEST(ColorMixing, OnlyPairsWhereBothMixExchange) {
  ParticleSystemDef def;
  def.radius = kRadius;
  def.gravity = {0.0f, 0.0f};
  ParticleSystem system(def);
  const GroupHandle red = addBlock(system, {-0.3f, 0.0f}, kColorMixingParticle, {255, 0, 0, 255});
  const GroupHandle plain = addBlock(system, {0.3f + 0.075f, 0.0f}, 0, {0, 0, 255, 255});
  for (int k = 0; k < 10; ++k) system.step(1.0f / 60.0f, 3);
  for (ParticleHandle h : system.groupParticles(plain)) EXPECT_EQ(system.colors()[system.indexOf(h)], (Color{0, 0, 255, 255}));
  for (ParticleHandle h : system.groupParticles(red)) EXPECT_EQ(system.colors()[system.indexOf(h)], (Color{255, 0, 0, 255}));
}

TEST(ColorMixing, ExchangeIsExactAndSymmetric) {
  // One contact between particles 0 and 1, mixing at full strength (k = 128): half the
  // difference moves, truncated toward zero.
  detail::ContactBuffer contacts;
  contacts.a.push_back(0), contacts.b.push_back(1), contacts.weight.push_back(0.5f);
  contacts.normalX.push_back(1.0f), contacts.normalY.push_back(0.0f);
  contacts.realCount = 1;
  const std::uint32_t flags[2] = {kColorMixingParticle, kColorMixingParticle};
  Color colors[2] = {{200, 0, 7, 255}, {100, 50, 0, 255}};
  detail::mixColors(contacts, flags, nullptr, colors, detail::colorMixingFactor(1.0f));
  EXPECT_EQ(colors[0], (Color{150, 25, 4, 255}));   // 200 - 50, 0 + 25, 7 - 3 (3.5 truncated)
  EXPECT_EQ(colors[1], (Color{150, 25, 3, 255}));
  // Through a cold index: current particle 0's colour is at 1 and 1's at 0.
  Color swapped[2] = {{0, 0, 0, 0}, {255, 255, 255, 255}};
  const std::uint32_t coldIndex[2] = {1, 0};
  detail::mixColors(contacts, flags, coldIndex, swapped, detail::colorMixingFactor(0.5f));
  EXPECT_EQ(swapped[1], (Color{192, 192, 192, 192}));  // 255 - 255 * 64 / 256 = 255 - 63
  EXPECT_EQ(swapped[0], (Color{63, 63, 63, 63}));
}

}  // namespace
}  // namespace surge
