// The step profile: totals and per-stage figures, by stage index or name.
#include <cstring>
#include <string>
#include <vector>

#include "checks.h"
#include "errors.h"
#include "surge/step_profile.h"
#include "world.h"

using namespace surge;
using namespace surge::capi;

namespace {

// NUL-terminated copies of stageNames() (a string_view need not be terminated), made once
// and kept for the program's lifetime.
const std::vector<std::string>& stageNameStrings() {
  static const std::vector<std::string>* const names = [] {
    auto* copy = new std::vector<std::string>;
    for (std::string_view name : stageNames()) copy->emplace_back(name);
    return copy;
  }();
  return *names;
}

surge_stage_figures figuresOf(const World& world, std::size_t index) {
  const StepProfile& profile = world.scene.particles->profile();
  surge_stage_figures figures{stageNameStrings()[index].c_str(), 0.0, 0};
  if (index < profile.stages.size()) {
    figures.milliseconds = profile.stages[index].milliseconds;
    figures.runs = profile.stages[index].runs;
  }
  return figures;
}

}  // namespace

extern "C" {

uint32_t surge_stage_count(void) { return static_cast<uint32_t>(stageNameStrings().size()); }

const char* surge_stage_name(uint32_t index) {
  const auto& names = stageNameStrings();
  return index < names.size() ? names[index].c_str() : nullptr;
}

surge_status surge_world_get_profile(surge_world_id world, surge_step_profile* out) {
  return guard("surge_world_get_profile", [&] {
    const StepProfile& p = readable(world).particles().profile();
    requirePointer(out, "out");
    *out = {p.totalMilliseconds, p.substeps,         p.contactCount, p.bodyContactCount,
            p.tileCount,         p.incrementalSorts, p.particleCount,    p.awakeParticles,
            p.sleepingParticles};
  });
}

surge_status surge_world_get_stage_figures(surge_world_id world, uint32_t stage_index, surge_stage_figures* out) {
  return guard("surge_world_get_stage_figures", [&] {
    const World& w = readable(world);
    requirePointer(out, "out");
    if (stage_index >= stageNameStrings().size())
      refuse(SURGE_ERROR_INVALID_ARGUMENT,
             "stage_index: " + std::to_string(stage_index) +
                 " is not below surge_stage_count() = " + std::to_string(stageNameStrings().size()));
    *out = figuresOf(w, stage_index);
  });
}

surge_status surge_world_get_stage_figures_by_name(surge_world_id world, const char* name, surge_stage_figures* out) {
  return guard("surge_world_get_stage_figures_by_name", [&] {
    const World& w = readable(world);
    requirePointer(name, "name");
    requirePointer(out, "out");
    const auto& names = stageNameStrings();
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (names[k] == name) {
        *out = figuresOf(w, k);
        return;
      }
    }
    refuse(SURGE_ERROR_INVALID_ARGUMENT, "name: no stage is named '" + std::string(name) + "'");
  });
}

}  // extern "C"
