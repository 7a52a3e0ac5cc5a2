#pragma once
/// @file assignments.h
/// `--set NAME=VALUE` options of the commands that load scenes (run, sweep).

#include <CLI/CLI.hpp>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace surge::cli {

/// "N=100000" -> ("N", 100000). Throws std::invalid_argument with a message naming the
/// option for a missing name, a missing '=' or a value that is not a finite number.
std::pair<std::string, double> parseAssignment(const std::string& text);

/// Validator for CLI11 options holding such texts (bad ones are argument errors, exit 2).
CLI::Validator assignmentValidator();

/// The texts as a map; a later assignment of a name wins.
std::map<std::string, double> parseAssignments(const std::vector<std::string>& texts);

}  // namespace surge::cli
