#include "assignments.h"

#include <cmath>
#include <stdexcept>

namespace surge::cli {

std::pair<std::string, double> parseAssignment(const std::string& text) {
  const auto equals = text.find('=');
  if (equals == std::string::npos || equals == 0)
    throw std::invalid_argument("--set " + text + ": expected NAME=VALUE");
  std::size_t used = 0;
  const std::string value = text.substr(equals + 1);
  double number = 0.0;
  try {
    number = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size() || !std::isfinite(number))
    throw std::invalid_argument("--set " + text + ": the value must be a finite number");
  return {text.substr(0, equals), number};
}

CLI::Validator assignmentValidator() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        try {
          parseAssignment(text);
        } catch (const std::invalid_argument& e) {
          return e.what();
        }
        return {};
      },
      "NAME=VALUE");
}

std::map<std::string, double> parseAssignments(const std::vector<std::string>& texts) {
  std::map<std::string, double> out;
  for (const std::string& text : texts) {
    const auto [name, value] = parseAssignment(text);
    out[name] = value;
  }
  return out;
}

}  // namespace surge::cli
