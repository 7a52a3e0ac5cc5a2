#include "color_mixing.h"

#include <algorithm>
#include <cmath>

#include "surge/particle_flags.h"

namespace surge::detail {
namespace {

void exchange(std::uint8_t& a, std::uint8_t& b, std::int32_t k) {
  const std::int32_t d = (k * (std::int32_t{a} - std::int32_t{b})) / 256;  // |d| <= |a - b| / 2.
  a = static_cast<std::uint8_t>(a - d);
  b = static_cast<std::uint8_t>(b + d);
}

}  // namespace

std::int32_t colorMixingFactor(float colorMixingStrength) {
  return static_cast<std::int32_t>(std::lround(128.0f * std::clamp(colorMixingStrength, 0.0f, 1.0f)));
}

void mixColors(const ContactBuffer& contacts, const std::uint32_t* flags, const std::uint32_t* coldIndex,
               Color* colors, std::int32_t strength128) {
  const std::size_t n = contacts.size();
  for (std::size_t c = 0; c < n; ++c) {
    const std::uint32_t a = contacts.a[c], b = contacts.b[c];
    if (isPaddingContact(a, b) || !(flags[a] & flags[b] & kColorMixingParticle)) continue;
    Color& ca = colors[coldIndex != nullptr ? coldIndex[a] : a];
    Color& cb = colors[coldIndex != nullptr ? coldIndex[b] : b];
    exchange(ca.r, cb.r, strength128), exchange(ca.g, cb.g, strength128);
    exchange(ca.b, cb.b, strength128), exchange(ca.a, cb.a, strength128);
  }
}

}  // namespace surge::detail
