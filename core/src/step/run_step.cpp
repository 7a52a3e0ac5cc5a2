// The step: per-step bookkeeping, the step-start stages, the substep job graph (built once
// from kStages, re-run every substep), the step-end stages.

#include <chrono>
#include <utility>
#include <vector>

#include "sleep.h"
#include "stage_helpers.h"
#include "stage_table.h"

namespace surge::detail {
namespace {

// Runs one stage if the scene needs it, timing it into the profile when it did something.
void runStage(SystemState& s, std::size_t stage) {
  if (!stageNeeded(stage, s.features)) return;
  const auto start = std::chrono::steady_clock::now();
  const bool ran = kStages[stage].run(s);
  const auto stop = std::chrono::steady_clock::now();
  if (!ran) return;
  StageFigures& figures = s.profile.stages[stage];
  figures.milliseconds += std::chrono::duration<double, std::milli>(stop - start).count();
  figures.runs += 1;
}

void runPhase(SystemState& s, Phase phase) {
  for (std::size_t i = 0; i < kStageCount; ++i)
    if (kStages[i].phase == phase) runStage(s, i);
}

void buildSubstepGraph(SystemState& s) {
  parallel::JobGraph& graph = s.substepGraph;
  std::array<parallel::JobGraph::JobId, kStageCount> job{};
  for (std::size_t i = 0; i < kStageCount; ++i) {
    if (kStages[i].phase != Phase::kSubstep) continue;
    job[i] = graph.add(std::string(kStages[i].name), [&s, i] { runStage(s, i); });
    for (std::string_view before : kStages[i].after)
      if (!before.empty()) graph.depend(job[i], job[stageIndex(before)]);
  }
}

// OR and AND of flags; no member initialisers, so many chunk results stay on reduceChunks' stack.
struct FlagSums {
  std::uint32_t any, all;
};

// Per step: OR of all flags, plus pseudo-flags; and whether all particles' flags are equal.
std::uint32_t collectFeatures(SystemState& s) {
  const std::uint32_t* flags = s.particles.flags.data();
  const FlagSums sums = parallel::reduceChunks(
      s.particles.size(), kParticleChunk, FlagSums{0u, ~0u},
      [&](std::size_t begin, std::size_t end) {
        FlagSums f{0u, ~0u};
        for (std::size_t i = begin; i < end; ++i) {
          f.any |= flags[i];
          f.all &= flags[i];
        }
        return f;
      },
      [](FlagSums a, FlagSums b) { return FlagSums{a.any | b.any, a.all & b.all}; });
  s.uniformFlags = s.particles.size() == 0 || sums.any == sums.all;
  std::uint32_t features = sums.any;
  if (s.finiteLifetimeCount > 0 && s.def.destroyByAge) features |= kFeatureLifetime;
  if (s.coupling != nullptr) features |= kFeatureBodies;
  if (!s.pendingForces.empty()) features |= kFeatureForces;
  // Pairs still touching must get their end events after the last listener has gone.
  if (!s.touchingParticles.empty()) features |= kParticleContactListenerParticle;
  for (const GroupRecord& group : s.groups) {
    if (!group.alive) continue;
    if (group.groupFlags & kSolidParticleGroup) features |= kFeatureSolidGroups;
    if (group.groupFlags & kRigidParticleGroup) features |= kFeatureRigidGroups;
  }
  return features;
}

void collectGroupTables(SystemState& s) {
  GroupTables& tables = s.groupTables;
  const std::size_t groups = s.groups.size();
  tables.staleSolid.assign(groups, 0);
  tables.rigidIndex.assign(groups, -1);
  tables.anySolidStale = false;
  tables.rigidCount = 0;
  for (std::size_t g = 0; g < groups; ++g) {
    const GroupRecord& group = s.groups[g];
    if (!group.alive) continue;
    if ((group.groupFlags & kSolidParticleGroup) && group.depthStale) {
      tables.staleSolid[g] = 1;
      tables.anySolidStale = true;
    }
    if (group.groupFlags & kRigidParticleGroup) tables.rigidIndex[g] = static_cast<std::int32_t>(tables.rigidCount++);
  }
}

SubstepConstants substepConstants(const ParticleSystemDef& def, float timeStep, std::int32_t iterations) {
  SubstepConstants c;
  c.dt = timeStep / static_cast<float>(iterations);
  c.diameter = 2.0f * def.radius;
  c.criticalVelocity = c.diameter / c.dt;
  c.criticalPressure = def.density * c.criticalVelocity * c.criticalVelocity;
  const float stride = 0.75f * c.diameter;  // LiquidFun's particle stride.
  c.particleMass = def.density * stride * stride;
  c.maxPressure = 0.25f * c.criticalPressure;
  c.velocityPerPressure = c.dt / (def.density * c.diameter);
  return c;
}

// Every figure back to its default, keeping the stage entries' storage (a step allocates nothing).
void resetProfile(StepProfile& profile, std::int32_t iterations) {
  std::vector<StageFigures> stages = std::move(profile.stages);
  for (StageFigures& figures : stages) figures = StageFigures{figures.name};
  profile = StepProfile{};
  profile.stages = std::move(stages);
  profile.substeps = static_cast<std::uint32_t>(iterations);
}

constexpr std::size_t kZombiesStage = stageIndex("zombies");
static_assert(kZombiesStage < kStageCount);

}  // namespace

void runStep(SystemState& s, float timeStep, std::int32_t iterations) {
  const auto start = std::chrono::steady_clock::now();
  resetProfile(s.profile, iterations);
  if (s.substepGraph.size() == 0) buildSubstepGraph(s);
  s.timeStep = timeStep;
  bool slept = false;
  s.executor.run([&] {
    // First, so a coupling that refuses its bodies (it throws) leaves the particles as they were.
    if (s.coupling != nullptr) s.coupling->beginStep(timeStep, s.bodies);
    if (s.def.enableSleep && s.sleep.asleep && stayAsleep(s)) {
      slept = true;
      return;
    }
    s.features = collectFeatures(s);
    s.particleContactsBegun.clear();  // "Of the last step", also when no stage fills them.
    s.particleContactsEnded.clear();
    runPhase(s, Phase::kStepStart);
    // Removing zombies can drop flags from the scene; otherwise the features stand.
    if (s.profile.stages[kZombiesStage].runs > 0) s.features = collectFeatures(s);
    s.groupsInHot = (s.features & kFeaturesReadingGroups) != 0;
    if (!(s.features & kStaticPressureParticle)) invalidateCaches(s, Change::kNoStaticPressureThisStep);
    if (!(s.features & kWallParticle)) invalidateCaches(s, Change::kNoWallsThisStep);
    if (s.features & (kFeatureSolidGroups | kFeatureRigidGroups)) collectGroupTables(s);
    s.substep = substepConstants(s.def, timeStep, iterations);
    try {
      for (std::int32_t k = 0; k < iterations; ++k) {
        s.substepIndex = static_cast<std::uint32_t>(k);
        ++s.substepCount;
        s.substepGraph.run(s.executor);
      }
      if (s.coupling != nullptr) s.coupling->endStep(s.bodies);
    } catch (...) {
      // A coupling that throws mid-step: the step-end stages still run (the cold arrays
      // and handles catch up with the hot ones), so the system stays consistent, if
      // part-way through the step.
      for (const StageSpec& stage : kStages)
        if (stage.phase == Phase::kStepEnd) stage.run(s);
      throw;
    }
    runPhase(s, Phase::kStepEnd);
    if (s.def.enableSleep) {
      updateSleep(s, timeStep);
    } else {
      s.profile.awakeParticles = static_cast<std::uint32_t>(s.particles.size());
    }
  });
  s.time += timeStep;
  if (!slept) ++s.positionsVersion;
  s.profile.particleCount = static_cast<std::uint32_t>(s.particles.size());
  s.profile.totalMilliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace surge::detail
