#pragma once
/// @file demo_command.h
/// `surge demo`: the water-box scene for N water particles, K timed steps, a JSON report
/// on stdout and a picture of the final state.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "command.h"

namespace surge::cli {

/// Options of `surge demo`.
struct DemoOptions {
  std::uint32_t particles = 100000;  ///< Water particles (about).
  int steps = 300;
  int threads = 2;
  int iterations = 3;                      ///< Particle iterations per step; 0: LiquidFun's recommendation.
  double dt = 1.0 / 60.0;                  ///< Step (s).
  std::string picture = "surge_demo.png";  ///< PNG of the final state; empty: none.
  bool scalar = false;                     ///< Run the scalar kernels instead of SIMD.
};

/// Runs the demo and returns its report (see docs in demo_command.cpp).
/// @throws surge::Error from the engine, std::runtime_error if the picture cannot be written.
nlohmann::ordered_json runDemo(const DemoOptions& options);

/// Registers `demo` on `app`; its run prints the report on stdout and returns 0.
Command addDemoCommand(CLI::App& app);

}  // namespace surge::cli
