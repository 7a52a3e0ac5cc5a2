#pragma once
// Pressure and damping, LiquidFun's model (its b2ParticleSystem::SolvePressure and
// SolveDamping; docs/architecture.md).
//
// Per particle (after all weights are summed): gravity, then the pressure
//   h_i = min(pressureStrength * p_c * max(0, w_i - w0), 0.25 p_c).
// Per contact of a tile: pressure impulses  f = dt / (density D) * w * (h_a + h_b) * n,
// v_a -= f, v_b += f; then damping, in place batch after batch (Gauss-Seidel like
// LiquidFun, which is stable where a simultaneous update of all contacts with the same
// coefficient is not; see kSolveBatch in contact_buffer.h).

#include <cstdint>

#include "contact_buffer.h"

namespace surge::detail {

struct PressureFieldParams {
  float gravityVelocityX = 0.0f;  // dt * gravityScale * gravity.
  float gravityVelocityY = 0.0f;
  float pressurePerWeight = 0.0f;  // pressureStrength * p_c.
  float maxPressure = 0.0f;        // 0.25 * p_c.
  float minWeight = 1.0f;
  // LiquidFun's exceptions, when the scene has them: pressure 0 for particles with a flag of
  // noPressureFlags, and staticPressure[i] added for those with staticPressureFlag.
  const std::uint32_t* flags = nullptr;
  std::uint32_t noPressureFlags = 0;
  std::uint32_t staticPressureFlag = 0;
  const float* staticPressure = nullptr;
};

/// Particles [begin, end): v += gravity dt; pressure[i] from weight[i] (and the flags'
/// exceptions when p.flags is set).
template <class Lanes>
void computePressureField(std::size_t begin, std::size_t end, const float* weight, float* pressure, float* vx,
                          float* vy, const PressureFieldParams& p);

/// The damping strength the particle and body solves use: the def's, at most 1 (LiquidFun's
/// default). A contact's damping factor reaches dampingStrength w (w up to 1 between
/// particles) and a pair's approach becomes (1 - 2 factor) of what it was: above 1 it grows
/// without bound (the stress case strengths_x10 checks it). LiquidFun has no such bound; at
/// its default nothing changes.
inline float stableDampingStrength(float dampingStrength) { return dampingStrength < 1.0f ? dampingStrength : 1.0f; }

struct ContactSolveParams {
  float velocityPerPressure = 0.0f;  // dt / (density * D).
  float linearDamping = 0.0f;        // dampingStrength.
  float quadraticDamping = 0.0f;     // 1 / v_c.
};

/// Velocities as (vx, vy) pairs, pairs[2 i] and pairs[2 i + 1], for particles [begin, end):
/// the contact solve reads and writes both components of a particle together.
void packVelocityPairs(std::size_t begin, std::size_t end, const float* vx, const float* vy, float* pairs);
void unpackVelocityPairs(std::size_t begin, std::size_t end, const float* pairs, float* vx, float* vy);

/// Pressure then damping over one tile's contacts (batched solve layout), on velocities
/// packed as pairs. With `wallShares` (scenes with wall particles) each side takes its
/// share of the exchange by the batch's wall bits (contacts.wallBits, set by the contact
/// stage or computeWallBits). `scratch` holds the pressure impulses between computing and
/// applying them; the step passes one per worker so it allocates nothing.
template <class Lanes>
void solvePressureAndDampingPairs(const ContactBuffer& contacts, const float* pressure, float* velocityPairs,
                                  const ContactSolveParams& p, bool wallShares, AlignedArray<float>& scratch);

/// The same on separate velocity arrays (packs the particles the contacts name; for tests
/// and single tiles, allocates).
template <class Lanes>
void solvePressureAndDamping(const ContactBuffer& contacts, const float* pressure, float* vx, float* vy,
                             const ContactSolveParams& p, bool wallShares = false);

}  // namespace surge::detail
