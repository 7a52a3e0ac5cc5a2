#pragma once
// The dam-break surge front against Martin & Moyce (1952): their table, and the RMS relative
// error of a simulated front curve Z(T) against it (Z = front / w, T = t sqrt(2 g / w)).

#include <filesystem>
#include <vector>

namespace surge::validation {

struct FrontSample {
  double T = 0.0;  ///< t sqrt(2 g / w).
  double Z = 0.0;  ///< front / w.
};

/// Martin & Moyce's table (tools/data/martin_moyce_1952_surge_front.csv: "T,Z" rows after
/// '#' comments and a header). Throws std::runtime_error if unreadable or empty.
std::vector<FrontSample> readMartinMoyce(const std::filesystem::path& file);

/// Z of a sampled curve (increasing T) at T, linearly interpolated; the last Z beyond it.
double interpolate(const std::vector<FrontSample>& curve, double T);

/// RMS relative error (Z_sim - Z_exp) / Z_exp at the experiment's times in [tMin, tMax]
/// where the simulated front has not reached `wallZ` (the far wall). NaN if no sample counts.
double frontRmsError(const std::vector<FrontSample>& simulated, const std::vector<FrontSample>& experiment,
                     double wallZ, double tMin = 0.41, double tMax = 3.33);

}  // namespace surge::validation
