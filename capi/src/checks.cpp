#include "checks.h"

#include <cstdio>

#include "surge/particle_flags.h"

namespace surge::capi {

std::string describe(float value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", static_cast<double>(value));
  return text;
}

std::string describe(surge_vec2 value) { return "(" + describe(value.x) + ", " + describe(value.y) + ")"; }

void requireParticleFlags(std::uint32_t flags, const std::string& argument) {
  if ((flags & ~kAllParticleFlags) != 0) {
    char text[16];
    std::snprintf(text, sizeof text, "0x%x", flags & ~kAllParticleFlags);
    refuse(SURGE_ERROR_INVALID_ARGUMENT, argument + ": unknown particle flag bits " + text);
  }
}

void requireGroupFlags(std::uint32_t flags, const std::string& argument) {
  if ((flags & ~kAllGroupFlags) != 0) {
    char text[16];
    std::snprintf(text, sizeof text, "0x%x", flags & ~kAllGroupFlags);
    refuse(SURGE_ERROR_INVALID_ARGUMENT, argument + ": unknown group flag bits " + text);
  }
}

}  // namespace surge::capi
