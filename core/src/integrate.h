#pragma once
// End of a substep: limit speeds to the critical velocity, stop wall particles, move.

#include <cstddef>
#include <cstdint>

namespace surge::detail {

/// |v| <= maxSpeed (LiquidFun's LimitVelocity, maxSpeed = v_c = D / dt), then p += dt v.
template <class Lanes>
void limitVelocityAndMove(std::size_t begin, std::size_t end, float* x, float* y, float* vx, float* vy, float dt,
                          float maxSpeed);

/// v = 0 for particles with the wall flag.
void stopWallParticles(std::size_t begin, std::size_t end, const std::uint32_t* flags, float* vx, float* vy);

}  // namespace surge::detail
