#pragma once
/// @file stress_command.h
/// `surge stress`: the stability catalogue (tools/scenes/stress/catalogue.json). Each case
/// loads a scene with parameter overrides and steps it, taking after every step the number
/// of non-finite particles, of particles outside the scene's bounds, the fastest particle,
/// the kinetic energy and the memory; it passes when there is no NaN, nothing escaped (no
/// particle and no body centre outside the scene's bounds), no
/// particle ran faster than the speed limit and memory and wall time stayed below the case's
/// limits. The speed bound (no explosion) is twice the largest of: the particles' speed
/// limit (a diameter per substep), g dt (what gravity adds in a step), the fastest point of
/// any body (bodies push particles, and push them out of themselves), plus the float
/// spacing of positions at the scene's bounds per substep (far from the origin positions
/// are that coarse); with it the kinetic energy is bounded too. No particle centre may be
/// deeper inside a body than that speed moves in a substep. A soak case (settleSteps) also
/// requires that after settling the surface height moves at most maxSurfaceDrift and the
/// kinetic energy ends at most maxKineticEnergyAtEnd. Prints one Markdown table.

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "command.h"

namespace surge::cli {

struct StressOptions {
  std::string catalogue;  ///< The catalogue file (its scenes are relative to its folder).
  bool all = false;       ///< Every case; otherwise the quick ones.
  bool quick = false;     ///< The quick ones: the default, for scripts that say so.
  std::string only;       ///< One case by name (quick or not).
  std::string json;       ///< Also write the results here.
};

/// The result of one case, as JSON: the case's fields, the figures, "pass" and, when it
/// failed, "failure".
nlohmann::ordered_json runStressCase(const nlohmann::json& stressCase, const std::string& sceneDir);

/// Runs the cases, prints the table to `out`; returns 0 when every case passed, else 1.
int stressCommand(const StressOptions& options, std::ostream& out);

Command addStressCommand(CLI::App& app);

}  // namespace surge::cli
