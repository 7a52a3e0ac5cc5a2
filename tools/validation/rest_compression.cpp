#include "rest_compression.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "surge/particle_flags.h"

namespace surge::validation {
namespace {

std::vector<double> waterHeights(const ParticleSystem& particles) {
  std::vector<double> heights;
  heights.reserve(particles.particleCount());
  for (std::uint32_t i = 0; i < particles.particleCount(); ++i)
    if ((particles.flags()[i] & kWallParticle) == 0 && std::isfinite(particles.positionY()[i]))
      heights.push_back(particles.positionY()[i]);
  return heights;
}

std::uint32_t waterCount(const ParticleSystem& particles) {
  std::uint32_t count = 0;
  for (std::uint32_t i = 0; i < particles.particleCount(); ++i) count += (particles.flags()[i] & kWallParticle) == 0;
  return count;
}

}  // namespace

double surfaceHeight(const ParticleSystem& particles) {
  std::vector<double> heights = waterHeights(particles);
  if (heights.empty()) return 0.0;
  // numpy's default percentile: interpolate between the order statistics around q (n - 1).
  const double position = 0.99 * static_cast<double>(heights.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, heights.size() - 1);
  std::nth_element(heights.begin(), heights.begin() + static_cast<std::ptrdiff_t>(below), heights.end());
  const double low = heights[below];
  const double high =
      above == below ? low : *std::min_element(heights.begin() + static_cast<std::ptrdiff_t>(above), heights.end());
  return low + (position - static_cast<double>(below)) * (high - low);
}

double latticeHeight(const ParticleSystem& particles, double width, double stride) {
  if (!(width > 0.0)) return 0.0;
  const double pitch = stride > 0.0 ? stride : 1.5 * static_cast<double>(particles.def().radius);
  return static_cast<double>(waterCount(particles)) * pitch * pitch / width;
}

double restCompression(const ParticleSystem& particles, double width, double stride) {
  const double lattice = latticeHeight(particles, width, stride);
  return lattice > 0.0 ? surfaceHeight(particles) / lattice : 0.0;
}

}  // namespace surge::validation
