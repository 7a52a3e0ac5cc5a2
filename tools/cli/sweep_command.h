#pragma once
/// @file sweep_command.h
/// `surge sweep`: run time against error on the dam break. For every step dt, particle
/// iteration count, thread count and kernel choice, runs the scene to T = 3.33 (Martin &
/// Moyce's units) and writes one CSV row: ms per step and per simulated second, the front's
/// RMS error against Martin & Moyce, and the fast path's error against the exact path (the
/// scalar, one-thread run with the same dt and iterations). Unless `--no-rest`, it also
/// settles a rest tank (loadRestTank, settleRestTank) and adds its compression to the rows
/// of that dt and iteration count, and the error of a floating box's submerged fraction
/// (floatRestBox). One rest run per model, dt and iteration count serves every thread count
/// and kernel choice (they give the same bits; equal substeps give the same compression, but
/// Box2D steps the box by dt). Every row is run for
/// each model (`--models`: LiquidFun's and the accurate-water preset, the scene file's
/// particleSystem.preset set to it).

#include <box2d/b2_math.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include "command.h"
#include "scene_file.h"

namespace surge::cli {

Command addSweepCommand(CLI::App& app);

/// The rest tank: the dam-break scene file's world and container with its particles
/// replaced by one water layer [0, 4w] x [0, w/2] on the lattice (w the scene's parameter).
/// For dam_break that is its block's N particles spread over the container's width (the
/// block [0, w] x [0, 2w] holds N s^2 = 2 w^2), the shape of LiquidFun's bodies scene without
/// the bodies. `threads` (> 0) replaces world.threads. Throws scenes::SceneError as loadScene
/// does (a file without the parameter w fails on the layer's expressions).
/// `model` is a particleSystem.preset name ("liquidFun", "accurateWater") it runs under.
/// With `sleep`, its particleSystem.enableSleep is set.
scenes::LoadedScene loadRestTank(const std::filesystem::path& sceneFile,
                                 const std::map<std::string, double>& overrides = {}, int threads = 0,
                                 const std::string& model = "liquidFun", bool sleep = false);

/// What settling the rest tank gives.
struct RestResult {
  double compression = 0.0;  ///< Surface (99th percentile of y) over the lattice height N s^2 / (4w).
  /// (max - min) of the surface over the last second, after every step, over the final
  /// surface; 0 for a run shorter than 1 s.
  double drift = 0.0;
  std::uint32_t particles = 0;
  /// floatRestBox's result: submerged fraction - 0.5 (0 when not run).
  double buoyancyError = 0.0;
};

/// Steps the rest tank for `seconds` of simulated time (round(seconds / dt) steps of dt with
/// `iterations` particle iterations; SIMD kernels as `simd`) and measures it. With
/// `fellAsleepAt`, the simulated time the particles first slept goes there (-1: never).
RestResult settleRestTank(scenes::LoadedScene& tank, double dt, int iterations, bool simd, double seconds,
                          double* fellAsleepAt = nullptr);

/// On the settled rest tank: a box of side w/10 (as the bodies scene's) and half the water's
/// density let down onto the surface at the tank's middle, 8 s of floating, and its mean
/// submerged fraction over the last 4 s (validation::submergedFraction, against the water
/// level beside it) minus Archimedes' 0.5.
/// The box's final position goes to `finalPosition` when given.
double floatRestBox(scenes::LoadedScene& tank, b2Vec2* finalPosition = nullptr);

/// The sleeping rest tank against the awake one (the sweep's --sleep columns).
struct SleepComparison {
  double fellAsleepAt = -1.0;  ///< Simulated time (s) it first slept; -1: never.
  double timeRatio = 0.0;      ///< Wall time of settling and floating the box, over the awake run's.
  double surfaceError = 0.0;   ///< |settled surface - the awake tank's| / D.
  double boxError = 0.0;       ///< |final box position - the awake tank's box's| / the box's side.
};

/// Settles the rest tank with sleep on as settleRestTank did the awake one (the same dt,
/// iterations, kernels and seconds), floats the box as floatRestBox did, and compares with the
/// awake tank's settled surface (validation::surfaceHeight), its box's final position and its
/// wall time (settling and floating, seconds).
SleepComparison compareSleepingRestTank(const std::filesystem::path& sceneFile,
                                        const std::map<std::string, double>& overrides, int threads,
                                        const std::string& model, double dt, int iterations, bool simd, double seconds,
                                        double awakeSurface, b2Vec2 awakeBox, double awakeSeconds);

}  // namespace surge::cli
