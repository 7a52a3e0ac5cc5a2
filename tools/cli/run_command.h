#pragma once
/// @file run_command.h
/// `surge run SCENE`: loads a scene file, runs it, prints one JSON summary on stdout.

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "command.h"

namespace surge::cli {

struct RunOptions {
  std::string scene;                  ///< Scene file (JSON, docs/scene-format.md).
  std::map<std::string, double> set;  ///< Parameter overrides (--set N=100000).
  long steps = 0;                     ///< Steps to run; 0: from --seconds or the scene's duration.
  double seconds = 0.0;               ///< Simulated seconds to run; 0: the scene's duration.
  int threads = 0;                    ///< 0: the scene's.
  bool scalar = false;                ///< Scalar kernels instead of SIMD.
  std::string metrics;                ///< JSON-lines file, one line per step; empty: none.
  std::string frames;                 ///< Directory for PNG frames; empty: none.
  long every = 10;                    ///< A frame every this many steps.
};

/// Runs the scene and returns the summary (fields in run_command.cpp).
nlohmann::ordered_json runScene(const RunOptions& options);

/// Registers `run` on `app`.
Command addRunCommand(CLI::App& app);

}  // namespace surge::cli
