#pragma once
/// @file command.h
/// The shape of a `surge` subcommand: it registers its options on the CLI11 app, and once
/// the command line is parsed the one that was chosen runs.

#include <CLI/CLI.hpp>
#include <functional>

namespace surge::cli {

/// A registered subcommand. Keep it while the app parses: its options are bound to storage
/// that `run` owns (hence [[nodiscard]]).
struct [[nodiscard]] Command {
  CLI::App* app = nullptr;   ///< The CLI11 subcommand (parsed() tells whether it was chosen).
  std::function<int()> run;  ///< Runs it; returns the process exit code.
};

}  // namespace surge::cli
