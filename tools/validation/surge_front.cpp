#include "surge_front.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace surge::validation {

std::vector<FrontSample> readMartinMoyce(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::vector<FrontSample> samples;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'T') continue;
    std::istringstream row(line);
    FrontSample s;
    char comma = 0;
    if (!(row >> s.T >> comma >> s.Z) || comma != ',')
      throw std::runtime_error(file.string() + ": bad row '" + line + "'");
    samples.push_back(s);
  }
  if (samples.empty()) throw std::runtime_error(file.string() + ": no samples");
  return samples;
}

double interpolate(const std::vector<FrontSample>& curve, double T) {
  if (curve.empty()) return std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 1; k < curve.size(); ++k) {
    if (curve[k].T >= T) {
      const double f = (T - curve[k - 1].T) / (curve[k].T - curve[k - 1].T);
      return curve[k - 1].Z + f * (curve[k].Z - curve[k - 1].Z);
    }
  }
  return curve.back().Z;
}

double frontRmsError(const std::vector<FrontSample>& simulated, const std::vector<FrontSample>& experiment,
                     double wallZ, double tMin, double tMax) {
  double sum = 0.0;
  int count = 0;
  for (const FrontSample& e : experiment) {
    if (e.T < tMin || e.T > tMax || simulated.empty() || e.T > simulated.back().T) continue;
    const double z = interpolate(simulated, e.T);
    if (z >= wallZ) continue;
    sum += std::pow((z - e.Z) / e.Z, 2.0);
    ++count;
  }
  return count > 0 ? std::sqrt(sum / count) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace surge::validation
