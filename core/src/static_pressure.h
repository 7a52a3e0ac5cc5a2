#pragma once
// Static pressure (LiquidFun's kStaticPressureParticle): an iterative pressure solve that
// makes piles and tanks of water less compressible than the weight-based pressure alone.
// Each iteration, for particles with the flag,
//   h_i = clamp((sum_j w_ij h_j + staticPressureStrength p_c (w_i - w0)) / (w_i + relaxation), 0, 0.25 p_c)
// over the contacts with the flag (either side), Jacobi from the previous iterate; the
// result is added to the particle's pressure. It is warm-started: the values carry over
// from substep to substep with the particles, so the pressure of a deep tank builds up
// over steps rather than within one substep's iterations.

#include <cstddef>
#include <cstdint>

#include "contact_buffer.h"

namespace surge::detail {

struct StaticPressureParams {
  float pressurePerWeight = 0.0f;  // staticPressureStrength * p_c.
  float maxPressure = 0.0f;        // 0.25 * p_c.
  float relaxation = 0.0f;         // staticPressureRelaxation.
  float minWeight = 1.0f;
};

/// sums[a] += w h[b], sums[b] += w h[a] over one tile's contacts with the flag (the caller
/// zeroes sums; even tiles, then odd tiles).
void accumulateStaticPressure(const ContactBuffer& contacts, const std::uint32_t* flags, const float* pressure,
                              float* sums);

/// Particles [begin, end): the next iterate into `next` (0 for particles without the flag).
void relaxStaticPressure(std::size_t begin, std::size_t end, const std::uint32_t* flags, const float* weight,
                         const float* sums, float* next, const StaticPressureParams& p);

}  // namespace surge::detail
