#pragma once
/// @file resolve_command.h
/// `surge resolve SCENE [--set NAME=VALUE]`: prints the resolved form of a scene file
/// (scenes::resolveScene, docs/scene-format.md "The resolved form") on stdout.

#include <map>
#include <ostream>
#include <string>

#include "command.h"

namespace surge::cli {

/// Writes the resolved form of `scene` with the parameter `overrides` to `out`; returns 0.
/// A refused file throws scenes::SceneError ("FILE: JSON.path: problem"; main reports it, exit 1).
int resolveCommand(const std::string& scene, const std::map<std::string, double>& overrides, std::ostream& out);

/// Registers `resolve` on `app`.
Command addResolveCommand(CLI::App& app);

}  // namespace surge::cli
