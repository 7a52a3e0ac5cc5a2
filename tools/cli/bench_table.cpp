#include "bench_table.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace surge::cli {
namespace {

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.push_back("");
  return parts;
}

double number(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) throw std::invalid_argument(what + ": '" + text + "' is not a number");
  return value;
}

std::string fixed(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

}  // namespace

BenchScene parseBenchScene(const std::string& text) {
  const std::vector<std::string> parts = split(text, '@');
  if (parts.empty() || parts[0].empty()) throw std::invalid_argument("bench scene '" + text + "': no scene name");
  BenchScene scene{text, parts[0], {}};
  for (std::size_t k = 1; k < parts.size(); ++k) {
    const std::size_t equals = parts[k].find('=');
    if (equals == std::string::npos || equals == 0)
      throw std::invalid_argument("bench scene '" + text + "': '" + parts[k] + "' is not NAME=VALUE");
    scene.overrides[parts[k].substr(0, equals)] =
        number(parts[k].substr(equals + 1), "bench scene '" + text + "': " + parts[k].substr(0, equals));
  }
  return scene;
}

std::vector<LiquidFunFigure> readLiquidFunFigures(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read '" + file.string() + "'");
  std::vector<LiquidFunFigure> figures;
  std::string line;
  bool header = true;
  int lineNumber = 0;
  while (std::getline(in, line)) {
    ++lineNumber;
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      if (line != "scene,N,particles,ms_per_step")
        throw std::runtime_error(file.string() + ":" + std::to_string(lineNumber) + ": unexpected header '" + line + "'");
      header = false;
      continue;
    }
    const std::vector<std::string> fields = split(line, ',');
    const std::string where = file.string() + ":" + std::to_string(lineNumber);
    if (fields.size() != 4) throw std::runtime_error(where + ": expected 4 fields");
    try {
      figures.push_back({fields[0], number(fields[1], where), static_cast<std::uint32_t>(number(fields[2], where)),
                         number(fields[3], where)});
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(e.what());
    }
  }
  return figures;
}

std::optional<double> liquidFunMsPerStep(const std::vector<LiquidFunFigure>& figures, const std::string& scene,
                                         double n) {
  for (const LiquidFunFigure& f : figures)
    if (f.scene == scene && f.n == n) return f.msPerStep;
  return std::nullopt;
}

std::string formatBenchTable(const std::vector<BenchRow>& rows, const std::vector<int>& threads) {
  const int most = threads.empty() ? 1 : *std::max_element(threads.begin(), threads.end());
  const bool speedup = most > 1 && std::find(threads.begin(), threads.end(), 1) != threads.end();
  std::string text = "| scene | particles |";
  std::string rule = "|---|---|";
  for (const int t : threads) text += " Surge, " + std::to_string(t) + (t == 1 ? " thread |" : " threads |"), rule += "---|";
  if (speedup) text += " " + std::to_string(most) + "-thread speedup |", rule += "---|";
  text += " LiquidFun, 1 thread | Surge (" + std::to_string(most) + ") vs LiquidFun |\n";
  rule += "---|---|\n";
  text += rule;
  for (const BenchRow& row : rows) {
    text += "| " + row.label + " | " + std::to_string(row.particles) + " |";
    for (const int t : threads) {
      const auto it = row.msPerStep.find(t);
      text += it == row.msPerStep.end() ? " - |" : " " + fixed(it->second, 2) + " ms |";
    }
    const auto one = row.msPerStep.find(1), many = row.msPerStep.find(most);
    if (speedup) text += " " + fixed(one->second / many->second, 2) + "x |";
    if (row.liquidFun && many != row.msPerStep.end()) {
      text += " " + fixed(*row.liquidFun, 2) + " ms | " + fixed(*row.liquidFun / many->second, 1) + "x |\n";
    } else {
      text += " - | - |\n";
    }
  }
  return text;
}

}  // namespace surge::cli
