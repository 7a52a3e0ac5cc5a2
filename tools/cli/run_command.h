#pragma once
/// @file run_command.h
/// `surge run SCENE`: loads a scene file, runs it, prints one JSON summary on stdout.

#include <cstddef>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "command.h"

namespace surge::cli {

struct RunOptions {
  std::string scene;                  ///< Scene file (JSON, docs/scene-format.md).
  std::map<std::string, double> set;  ///< Parameter overrides (--set N=100000).
  long steps = 0;                     ///< Steps to run; 0: from --seconds or the scene's duration.
  double seconds = 0.0;               ///< Simulated seconds to run; 0: the scene's duration.
  int threads = 0;                    ///< 0: the scene's.
  bool scalar = false;                ///< Scalar kernels instead of SIMD.
  std::size_t simdWidth = 0;          ///< Kernel lanes (0: the system's default).
  std::string metrics;                ///< JSON-lines file, one line per step; empty: none.
  std::string frames;                 ///< Directory for PNG frames; empty: none.
  std::string dump;                   ///< Directory for particle frames (.npy and .vtk); empty: none.
  long every = 10;                    ///< A frame (PNG, dump) every this many steps.
  std::string mp4;                    ///< Encode the frames into this MP4 file (needs frames, ffmpeg); empty: none.
};

/// Exit code of `surge run --mp4` when there is no ffmpeg on PATH (refused before running).
inline constexpr int kExitNoFfmpeg = 4;

/// Runs the scene and returns the summary (fields in run_command.cpp). Ignores `mp4`.
nlohmann::ordered_json runScene(const RunOptions& options);

/// The executable `program` in the ':'-separated directory list `searchPath` (as in $PATH;
/// an empty entry is the current directory), or "" when there is none. A `program` with a
/// '/' is checked as it is.
std::string findExecutable(const std::string& program, const std::string& searchPath);

/// Frames per second of frames written every `every` steps of `dt` seconds: 1 / (every dt).
double framesPerSecond(double dt, long every);

/// The ffmpeg command (argv, `ffmpeg` first) that encodes every frame_*.png of `framesDir`
/// (in name order, i.e. step order) into `mp4`: H.264 (libx264), yuv420p, at `fps` frames
/// per second, sizes padded to even numbers, overwriting `mp4`. Paths are made absolute;
/// glob characters of the directory are escaped.
std::vector<std::string> mp4Command(const std::string& ffmpeg, const std::string& framesDir, double fps,
                                    const std::string& mp4);

/// `surge run` as the command line runs it, with `searchPath` as $PATH: refuses --mp4 before
/// running (kExitNoFfmpeg) when there is no ffmpeg on the search path, and (exit 1) when the
/// frames directory already holds frame_*.png files; runs; encodes the MP4; prints the
/// summary on `out` and messages on `err`. Returns the exit code (0, 1 or kExitNoFfmpeg).
/// Scene and run errors are thrown (main reports them, exit 1).
int runCommand(const RunOptions& options, const std::string& searchPath, std::ostream& out, std::ostream& err);

/// Registers `run` on `app`.
Command addRunCommand(CLI::App& app);

}  // namespace surge::cli
