#pragma once
/// @file step_profile.h
/// Per-step profile: which stages ran, how often, and for how long.

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "surge/export.h"

namespace surge {

/// The names of every stage of a step, in pipeline order (e.g. "cellKeys", "sort",
/// "contacts" ...; docs/architecture.md describes each). Stages are added as the engine
/// grows: look them up by name, do not store positions.
SURGE_API std::span<const std::string_view> stageNames();

/// One stage's figures in the last step.
struct StageFigures {
  std::string_view name;
  double milliseconds = 0.0;  ///< Wall time (ms), summed over the step's substeps.
  std::uint32_t runs = 0;     ///< Times it ran (a stage the scene does not need runs 0 times).
};

/// Figures of the last step.
struct SURGE_API StepProfile {
  std::vector<StageFigures> stages;  ///< Every stage, in the order of stageNames().
  double totalMilliseconds = 0.0;    ///< Whole step (ms).
  std::uint32_t substeps = 0;
  std::uint64_t contactCount = 0;      ///< Contacts in the last substep (see ParticleSystem::contacts).
  std::uint64_t bodyContactCount = 0;  ///< Particle-body contacts in the last substep.
  std::uint32_t tileCount = 0;         ///< Tiles in the last substep.
  /// Substeps of this step whose sort only placed the particles that changed cell (the
  /// others ran a full radix sort, or none when the keys were already in order).
  std::uint32_t incrementalSorts = 0;
  std::uint32_t particleCount = 0;
  /// The most particles in one substep of this step whose contact search hit its bound (at
  /// most 64 contacts found per particle, 256 candidates scanned per neighbour range, so a
  /// pile of particles on one spot costs memory and time linear in its size; see
  /// docs/architecture.md, "Cells and contacts"). 0 in every ordinary scene.
  std::uint64_t cappedContactParticles = 0;
  /// Particles this step carried beyond kGridExtent diameters (surge/limits.h) and stopped
  /// at it, summed over substeps. 0 in every ordinary scene.
  std::uint64_t particlesStoppedAtGridEdge = 0;
  /// Substeps of this step whose springs were solved beside the elastic triads, on a
  /// second task (no particle is in both, so the order between the two changes no bit);
  /// the spring stage then found them done.
  std::uint32_t springsBesideElastic = 0;
  /// Sleep (ParticleSystemDef::enableSleep): the particles awake and asleep after this step
  /// (without sleep, all awake). A step of a sleeping system runs no stage: every stage's
  /// runs are 0 and its particles are the work skipped.
  std::uint32_t awakeParticles = 0;
  std::uint32_t sleepingParticles = 0;

  /// The figures of the stage named `name`; throws surge::Error(kInvalidArgument) for a
  /// name that is not in stageNames().
  const StageFigures& stage(std::string_view name) const;
  double milliseconds(std::string_view name) const { return stage(name).milliseconds; }
  std::uint32_t runs(std::string_view name) const { return stage(name).runs; }
};

}  // namespace surge
