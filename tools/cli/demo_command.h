#pragma once
/// @file demo_command.h
/// `surge demo`: the water-box scene for N water particles, K timed steps, a JSON report
/// on stdout and a picture of the run: frames of the collapse coloured by speed.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "command.h"
#include "frame_strip.h"

namespace surge::cli {

/// Options of `surge demo`.
struct DemoOptions {
  std::uint32_t particles = 100000;  ///< Water particles (about).
  int steps = 300;
  int threads = 2;
  int iterations = 3;                      ///< Particle iterations per step; 0: LiquidFun's recommendation.
  double dt = 1.0 / 60.0;                  ///< Step (s).
  std::string picture = "surge_demo.png";  ///< PNG of frames of the run (demoFrameSteps); empty: none.
  bool scalar = false;                     ///< Run the scalar kernels instead of SIMD.
};

/// The steps after which the picture takes a frame, ascending (0: before the first step):
/// the steps nearest 0, 0.25, 0.5, 1 and 2 s of simulated time that the run reaches, and
/// its last step.
std::vector<int> demoFrameSteps(int steps, double dt);

/// Runs the demo and returns its report (see docs in demo_command.cpp). When a picture is
/// written and `picture` is not null, it receives the strip that was written.
/// @throws surge::Error from the engine, std::runtime_error if the picture cannot be written.
nlohmann::ordered_json runDemo(const DemoOptions& options, std::optional<render::FrameStrip>* picture = nullptr);

/// Registers `demo` on `app`; its run prints the report on stdout and returns 0.
Command addDemoCommand(CLI::App& app);

}  // namespace surge::cli
