#include "resolve_command.h"

#include <iostream>
#include <memory>
#include <vector>

#include "assignments.h"
#include "scene_file.h"

namespace surge::cli {

int resolveCommand(const std::string& scene, const std::map<std::string, double>& overrides, std::ostream& out) {
  out << scenes::resolveScene(scene, overrides);  // Built and checked in full before anything is written.
  out.flush();
  return out ? 0 : 1;
}

Command addResolveCommand(CLI::App& app) {
  auto scene = std::make_shared<std::string>();
  auto assignments = std::make_shared<std::vector<std::string>>();
  CLI::App* resolve = app.add_subcommand(
      "resolve", "Print a scene file's resolved form on stdout (overrides, expressions, defaults as numbers)");
  resolve->add_option("scene", *scene, "Scene file (JSON, docs/scene-format.md)")->required();
  resolve->add_option("--set", *assignments, "Set a scene parameter, NAME=VALUE (repeatable)")
      ->check(assignmentValidator());
  resolve->footer(
      "The output is a scene file of the same format that builds the same scene bit for bit; resolving it again "
      "gives the same text. Exit codes: 0 success; 1 a refused scene file (FILE: JSON.path: problem on stderr); "
      "2 bad arguments.");
  return {resolve, [scene, assignments] { return resolveCommand(*scene, parseAssignments(*assignments), std::cout); }};
}

}  // namespace surge::cli
