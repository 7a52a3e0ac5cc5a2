#pragma once
/// @file stress_api_actions.h
/// Hostile API use for the stress cases with an "api" field: before every step of the case's
/// scene, the action makes calls a careless or hostile program would make. Every call that
/// must be refused has to throw surge::Error with the expected code and change nothing the
/// step sees; the case's usual checks (no NaN, nothing escaped, memory, time) then show the
/// scene survived what was accepted. The actions (docs/stability.md):
///  - nan_everywhere: NaN, infinities and values beyond the bounds of surge/limits.h through
///    every setter, creator and step of the particle system and the bridge;
///  - stale_handles: particles and groups created, destroyed, then used through every call
///    that takes a handle, and handles that never existed;
///  - churn: 10,000 particles and a group created and destroyed before every step (memory
///    must stay flat: the handle table and the arrays reuse what was freed);
///  - threads_and_radius: the thread count (1 to 3) and the radius (+-5%) changed every step;
///  - destroy_in_use: the dynamic body the water pushes is destroyed and recreated, and a
///    solid group created in the flow and destroyed while particles touch it.

#include <cstdint>
#include <functional>
#include <string>

#include "scene_file.h"

namespace surge::cli {

struct ApiActionTally {
  std::uint64_t calls = 0;    ///< Hostile calls made.
  std::uint64_t refused = 0;  ///< Of those, refused as they must be.
  std::string failure;        ///< The first call that was not refused as it must be; empty: none.
};

/// Runs before the step numbered `step` (from 0).
using ApiAction = std::function<void(scenes::LoadedScene& scene, long step, ApiActionTally& tally)>;

/// The action named `name`; throws std::runtime_error naming the valid ones otherwise.
ApiAction apiAction(const std::string& name);

}  // namespace surge::cli
