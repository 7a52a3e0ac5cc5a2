#pragma once
/// @file step_stats.h
/// Order statistics of per-step timings.

#include <vector>

namespace surge::cli {

/// Median and the 10th / 90th percentiles of a sample.
struct Spread {
  double median = 0.0;
  double p10 = 0.0;
  double p90 = 0.0;
};

/// The q-quantile (0 <= q <= 1) of `samples`, linearly interpolated between order
/// statistics (numpy's default); 0 for an empty sample.
double quantile(std::vector<double> samples, double q);

/// Median, p10 and p90 of `samples`.
Spread spreadOf(const std::vector<double>& samples);

}  // namespace surge::cli
