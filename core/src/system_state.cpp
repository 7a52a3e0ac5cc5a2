#include "system_state.h"

#include <string>

#include "surge/error.h"

namespace surge::detail {

SystemState::SystemState(const ParticleSystemDef& d) : def(d), executor(d.threadCount) {
  for (std::string_view name : stageNames()) profile.stages.push_back({name});
}

void requireBetweenSteps(const SystemState& s, const char* where) {
  if (s.stepping) throw Error(ErrorCode::kInvalidState, std::string(where) + ": not allowed during a step");
}

void invalidateCaches(SystemState& s, Change change) {
  if (change == Change::kParticlesAdded || change == Change::kParticlesRemoved || change == Change::kPositionsSet ||
      change == Change::kSettingsSet)
    ++s.positionsVersion;  // The queries' grid (a radius change resizes its cells).
  if (change != Change::kNoWallsThisStep && change != Change::kNoStaticPressureThisStep)
    s.sleep.wakeUp();  // A user's change: the particles must answer it.
  switch (change) {
    case Change::kParticlesAdded:
      // The new particles have no sorted key yet, and any of them may be a wall.
      s.sortCache.invalidate();
      s.wallWeights.invalidate();
      break;
    case Change::kParticlesRemoved:
      // Compaction moves the survivors: the last sort's keys do not line up with them, and
      // the last substep's contacts name indices that compaction gave to other particles.
      s.sortCache.invalidate();
      s.wallWeights.invalidate();
      s.tiles.clear();
      for (ContactBuffer& contacts : s.tileContacts) contacts.clear();
      break;
    case Change::kPositionsSet:  // A wall may have moved (the sort finds changed keys itself).
    case Change::kFlagsSet:      // A particle may have become, or stopped being, a wall.
    case Change::kSettingsSet:   // The radius sets every weight.
      s.wallWeights.invalidate();
      break;
    case Change::kNoWallsThisStep:
      // The reorder moves staticWeight only in steps with walls.
      s.wallWeights.invalidate();
      break;
    case Change::kNoStaticPressureThisStep:
      // The reorder moves staticPressure only in steps with the flag.
      s.staticPressure.invalidate();
      break;
  }
}

}  // namespace surge::detail
