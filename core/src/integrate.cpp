#include "integrate.h"

#include "surge/particle_flags.h"

namespace surge::detail {

void stopWallParticles(std::size_t begin, std::size_t end, const std::uint32_t* flags, float* vx, float* vy) {
  for (std::size_t i = begin; i < end; ++i) {
    if (flags[i] & kWallParticle) vx[i] = 0.0f, vy[i] = 0.0f;
  }
}

}  // namespace surge::detail
