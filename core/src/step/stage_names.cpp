// The public view of kStages: stage names and the profile's lookup by name.

#include <array>
#include <string>

#include "stage_table.h"
#include "surge/error.h"
#include "surge/step_profile.h"

namespace surge {

std::span<const std::string_view> stageNames() {
  static constexpr auto kNames = [] {
    std::array<std::string_view, detail::kStageCount> names{};
    for (std::size_t i = 0; i < detail::kStageCount; ++i) names[i] = detail::kStages[i].name;
    return names;
  }();
  return kNames;
}

const StageFigures& StepProfile::stage(std::string_view name) const {
  for (const StageFigures& figures : stages)
    if (figures.name == name) return figures;
  throw Error(ErrorCode::kInvalidArgument, "StepProfile: no stage named '" + std::string(name) + "'");
}

}  // namespace surge
