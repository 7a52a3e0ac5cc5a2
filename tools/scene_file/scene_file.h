#pragma once
/// @file scene_file.h
/// Scene files: JSON descriptions ("surge-scene-1", see docs/scene-format.md) of a particle
/// system, its particle groups and particles, and the Box2D bodies it is coupled to.
/// parseScene / loadScene check the whole file (unknown fields, types, ranges, shapes Box2D
/// would assert on) and build a runnable scene, or throw a SceneError naming the file, the
/// JSON path of the bad value and the problem.
/// resolveScene / resolveSceneText write the resolved form: the same scene with every
/// override, expression and default spelled out as a number.

#include <box2d/b2_world.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "emitter.h"
#include "motion.h"
#include "surge/box2d/bridge.h"
#include "surge/math.h"
#include "surge/particle_system.h"

namespace surge::scenes {

/// A refused scene file: what() is one line "FILE: JSON.PATH: problem", e.g.
/// "dam_break.json: groups[1].shape.radius: must be > 0". Invalid JSON is reported as
/// "FILE: line L, column C: invalid JSON: problem".
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A loaded, runnable scene: owns the world, the particle system and the bridge.
struct LoadedScene {
  std::string name;
  std::string description;         ///< "description" of the file, or empty.
  std::unique_ptr<b2World> world;  ///< Always present (may have no bodies).
  std::unique_ptr<ParticleSystem> particles;
  std::unique_ptr<box2d::Bridge> bridge;  ///< Joins them (declared last: destroyed first).
  float dt = 1.0f / 60.0f;                ///< Step (unit: second).
  int velocityIterations = 8, positionIterations = 3, particleIterations = 0;  ///< 0: recommended.
  double duration = 10.0;                                                      ///< Default run length (unit: second).
  bool hasBounds = false;                                                      ///< For counting escaped particles.
  Vec2 boundsLower, boundsUpper;             ///< unit: metre; only meaningful with hasBounds.
  std::vector<std::string> observables;      ///< Validated names, in file order.
  std::map<std::string, double> parameters;  ///< Final values (after overrides), incl. derived.
  std::vector<Emitter> emitters;             ///< "emitters", in file order; run by step().
  std::vector<BodyMotion> motions;           ///< Scripted kinematic bodies, in body order; run by step().

  LoadedScene() = default;
  LoadedScene(LoadedScene&&) noexcept = default;
  /// Drops this scene's bridge first (it refers to this scene's particles and world), then
  /// moves member by member. (The default would destroy the old world and particles while
  /// the old bridge still refers to them.)
  LoadedScene& operator=(LoadedScene&& other) noexcept;
  ~LoadedScene() = default;  // Members in reverse order: the bridge first.

  /// One step of dt from the current time t0 = particles->time():
  ///  1. every motion sets its body's velocities to its expressions at t = t0;
  ///  2. every emitter (in file order) creates the particles due by t0 + dt;
  ///  3. Bridge::step(dt, velocity, position, particle iterations): particles, then b2World::Step.
  /// Throws SceneError if a motion expression is not finite at t0 (nothing has changed then).
  void step();
};

/// The particle capacity of a scene whose file sets no particleSystem.maxCount (2^22, about
/// 400 MB of particles): more is refused with an error that names it.
inline constexpr std::uint32_t kSceneParticleBudget = std::uint32_t{1} << 22;

/// The largest scene text the loader reads (64 MiB): larger is refused before it is read.
/// Loading is linear in the size (docs/scene-format.md, "Limits", gives measured rates).
inline constexpr std::uintmax_t kMaxSceneFileBytes = std::uintmax_t{64} << 20;

/// Parses and builds. `sourceName` is used in messages (the file name). `overrides` replace
/// values of declared "parameters" (an override of an undeclared name is a SceneError).
/// `threads` (if > 0) replaces world.threads.
/// @throws SceneError for any invalid input (nothing is left half-built).
LoadedScene parseScene(std::string_view json, std::string_view sourceName,
                       const std::map<std::string, double>& overrides = {}, int threads = 0);

/// Reads the file and calls parseScene with its file name (not the full path) as sourceName.
/// @throws SceneError also when the file cannot be read.
LoadedScene loadScene(const std::filesystem::path& file, const std::map<std::string, double>& overrides = {},
                      int threads = 0);

/// The resolved form of a scene (docs/scene-format.md, "The resolved form"): the same
/// format "surge-scene-1", as JSON text (2-space indent, a final newline), that builds the
/// same scene bit for bit with no overrides:
///  - `overrides` applied; "parameters" keep their final values and "derived" their values,
///    as plain numbers (for reference, and for the motion expressions that use them);
///  - every other number evaluated: an expression string becomes the number the loader
///    used (a float field the shortest decimal that reads back to the same float, an
///    integer an integer), except motion expressions that use t, which stay as they are;
///  - every field the loader reads written out, absent ones with the default it used, in
///    the order of docs/scene-format.md. Fields whose absence means "none" (bounds, motion
///    and its components, an emitter's stop) stay absent.
/// The scene is built in full (and discarded), so a file is refused exactly as parseScene
/// refuses it. Resolving a resolved text gives the same text.
/// @throws SceneError for any invalid input.
std::string resolveSceneText(std::string_view json, std::string_view sourceName,
                             const std::map<std::string, double>& overrides = {});

/// Reads the file and calls resolveSceneText with its file name as sourceName.
/// @throws SceneError also when the file cannot be read.
std::string resolveScene(const std::filesystem::path& file, const std::map<std::string, double>& overrides = {});

}  // namespace surge::scenes
