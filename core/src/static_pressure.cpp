#include "static_pressure.h"

#include <algorithm>

#include "surge/particle_flags.h"

namespace surge::detail {

void accumulateStaticPressure(const ContactBuffer& contacts, const std::uint32_t* flags, const float* pressure,
                              float* sums) {
  const std::size_t n = contacts.size();
  for (std::size_t c = 0; c < n; ++c) {
    const std::uint32_t a = contacts.a[c], b = contacts.b[c];
    if (isPaddingContact(a, b) || !((flags[a] | flags[b]) & kStaticPressureParticle)) continue;
    const float w = contacts.weight[c];
    sums[a] += w * pressure[b];
    sums[b] += w * pressure[a];
  }
}

void relaxStaticPressure(std::size_t begin, std::size_t end, const std::uint32_t* flags, const float* weight,
                         const float* sums, float* next, const StaticPressureParams& p) {
  for (std::size_t i = begin; i < end; ++i) {
    if (!(flags[i] & kStaticPressureParticle)) {
      next[i] = 0.0f;
      continue;
    }
    const float w = weight[i];
    const float denominator = w + p.relaxation;
    // An isolated particle with no relaxation (0 / 0) has no pressure.
    const float h = denominator > 0.0f ? (sums[i] + p.pressurePerWeight * (w - p.minWeight)) / denominator : 0.0f;
    next[i] = std::clamp(h, 0.0f, p.maxPressure);
  }
}

}  // namespace surge::detail
