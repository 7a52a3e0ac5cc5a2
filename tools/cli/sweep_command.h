#pragma once
/// @file sweep_command.h
/// `surge sweep`: run time against error on the dam break. For every step dt, particle
/// iteration count, thread count and kernel choice, runs the scene to T = 3.33 (Martin &
/// Moyce's units) and writes one CSV row: ms per step and per simulated second, the front's
/// RMS error against Martin & Moyce, and the fast path's error against the exact path (the
/// scalar, one-thread run with the same dt and iterations).

#include "command.h"

namespace surge::cli {

Command addSweepCommand(CLI::App& app);

}  // namespace surge::cli
