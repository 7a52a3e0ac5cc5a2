#include "step_stats.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace surge::cli {

double quantile(std::vector<double> samples, double q) {
  if (samples.empty()) return 0.0;
  std::sort(samples.begin(), samples.end());
  const double position = std::clamp(q, 0.0, 1.0) * static_cast<double>(samples.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, samples.size() - 1);
  const double t = position - static_cast<double>(below);
  return samples[below] + t * (samples[above] - samples[below]);
}

Spread spreadOf(const std::vector<double>& samples) {
  return {quantile(samples, 0.5), quantile(samples, 0.1), quantile(samples, 0.9)};
}

}  // namespace surge::cli
