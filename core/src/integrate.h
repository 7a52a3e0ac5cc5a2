#pragma once
// End of a substep: limit speeds to the critical velocity, stop wall particles, move.

#include <cstddef>
#include <cstdint>

namespace surge::detail {

/// |v| <= maxSpeed (LiquidFun's LimitVelocity, maxSpeed = v_c = D / dt), then p += dt v.
template <class Lanes>
void limitVelocityAndMove(std::size_t begin, std::size_t end, float* x, float* y, float* vx, float* vy, float dt,
                          float maxSpeed);

/// |v| <= maxSpeed only (when something runs between the limit and the move).
template <class Lanes>
void limitVelocity(std::size_t begin, std::size_t end, float* vx, float* vy, float maxSpeed);

/// p += dt v only.
template <class Lanes>
void move(std::size_t begin, std::size_t end, float* x, float* y, const float* vx, const float* vy, float dt);

/// v = 0 for particles with the wall flag.
void stopWallParticles(std::size_t begin, std::size_t end, const std::uint32_t* flags, float* vx, float* vy);

}  // namespace surge::detail
