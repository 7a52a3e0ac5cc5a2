#pragma once
// Colour mixing: two touching particles that both have kColorMixingParticle exchange part
// of their colour difference every substep, channel by channel:
//   d = (k (c_a - c_b)) / 256 (integer, truncated toward zero), c_a -= d, c_b += d,
// with k = round(128 colorMixingStrength). Each exchange keeps the pair's sum exactly, so
// the scene's total colour never drifts, and equal colours stay equal.
//
// Colours are cold data: inside a step they still sit in the order the step started with,
// so a contact's particles are found through the step's composed sort order.

#include <cstdint>

#include "contact_buffer.h"
#include "surge/particle_defs.h"

namespace surge::detail {

/// Mixes the colours of one tile's contacts, in slot order. `coldIndex[i]` is where the
/// colour of current particle i is (nullptr: the same index).
void mixColors(const ContactBuffer& contacts, const std::uint32_t* flags, const std::uint32_t* coldIndex,
               Color* colors, std::int32_t strength128);

/// k for a colorMixingStrength in [0, 1] (clamped).
std::int32_t colorMixingFactor(float colorMixingStrength);

}  // namespace surge::detail
