#include "stage_docs.h"

#include <utility>

#include "stage_table.h"

namespace surge::detail {
namespace {

// Names of the features a stage can need, as the doc writes them.
constexpr std::pair<std::uint32_t, std::string_view> kFeatureNames[] = {
    {kFeatureForces, "forces"},
    {kFeatureLifetime, "lifetimes"},
    {kFeatureBodies, "bodies"},
    {kFeatureSolidGroups, "solid groups"},
    {kFeatureRigidGroups, "rigid groups"},
    {kZombieParticle, "zombie"},
    {kWallParticle, "wall"},
    {kSpringParticle, "spring"},
    {kElasticParticle, "elastic"},
    {kViscousParticle, "viscous"},
    {kPowderParticle, "powder"},
    {kTensileParticle, "tensile"},
    {kColorMixingParticle, "colour mixing"},
    {kStaticPressureParticle, "static pressure"},
    {kRepulsiveParticle, "repulsive"},
    {kBarrierParticle, "barrier"},
    {kReactiveParticle, "reactive"},
    {kParticleContactFilterParticle, "particle contact filter"},
    {kParticleContactListenerParticle, "particle contact listener"},
};

// Every feature a stage needs has a name in the doc, and every kind of data.
static_assert(
    [] {
      for (const StageSpec& stage : kStages) {
        std::uint32_t named = 0;
        for (const auto& [bit, name] : kFeatureNames) named |= bit;
        if (((stage.features | stage.alsoNeeds) & ~named) != 0) return false;
      }
      for (std::string_view name : kDataNames)
        if (name.empty()) return false;
      return true;
    }(),
    "a stage's feature or a data kind has no name for docs/architecture.md");

std::string joined(std::uint32_t bits, auto&& nameOf, std::size_t count) {
  std::string text;
  for (std::size_t i = 0; i < count; ++i) {
    const auto [bit, name] = nameOf(i);
    if ((bits & bit) == 0) continue;
    if (!text.empty()) text += ", ";
    text += name;
  }
  return text;
}

std::string featureText(std::uint32_t features, std::uint32_t alsoNeeds) {
  const auto names = [](std::uint32_t bits) {
    return joined(
        bits, [](std::size_t i) { return kFeatureNames[i]; }, std::size(kFeatureNames));
  };
  std::string text = features == 0 ? "always" : names(features);
  if (alsoNeeds != 0) text += (features == 0 ? std::string(", ") : std::string(" and ")) + names(alsoNeeds);
  return text;
}

std::string dataText(std::uint32_t data) {
  if (data == 0) return "-";
  return joined(
      data, [](std::size_t i) { return std::pair{1u << i, kDataNames[i]}; }, kDataNames.size());
}

std::string_view phaseText(Phase phase) {
  switch (phase) {
    case Phase::kStepStart:
      return "step start";
    case Phase::kSubstep:
      return "substep";
    case Phase::kStepEnd:
      return "step end";
  }
  return "";
}

}  // namespace

std::string stageTableMarkdown() {
  std::string text =
      "| stage | phase | runs when the scene has | after | reads | writes | parallel over |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const StageSpec& stage : kStages) {
    std::string after;
    for (std::string_view before : stage.after) {
      if (before.empty()) continue;
      if (!after.empty()) after += ", ";
      after += before;
    }
    text += "| " + std::string(stage.name) + " | " + std::string(phaseText(stage.phase)) + " | " +
            featureText(stage.features, stage.alsoNeeds) + " | " + (after.empty() ? "-" : after) + " | " + dataText(stage.reads) +
            " | " + dataText(stage.writes) + " | " + std::string(stage.parallelOver) + " |\n";
  }
  return text;
}

std::string stageGraphText() {
  std::string text;
  for (const StageSpec& stage : kStages) {
    for (std::string_view before : stage.after)
      if (!before.empty()) text += std::string(before) + " -> " + std::string(stage.name) + "\n";
  }
  return text;
}

}  // namespace surge::detail
