#pragma once
/// @file bench_command.h
/// `surge bench`: performance-regression runs of the bundled scenes (Google-Benchmark-style
/// JSON) and the comparison of two such files.

#include "command.h"

namespace surge::cli {

/// Exit code of `surge bench --compare` when some benchmark got slower.
inline constexpr int kSlowerExitCode = 3;

/// Registers `bench` on `app`.
Command addBenchCommand(CLI::App& app);

}  // namespace surge::cli
