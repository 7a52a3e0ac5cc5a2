#pragma once
// Sleep (ParticleSystemDef::enableSleep): the whole system falls asleep once its particles
// have stayed still for timeToSleep, and a step of a sleeping system runs no stage. Any
// change through the API wakes it (SleepState::wakeUp, called where the API changes
// particles, groups or settings); a pending force, a finite lifetime or a moving body
// wakes it at the next step, before any stage runs, so that step is an ordinary one.

#include <vector>

namespace surge::detail {

struct SystemState;

struct SleepState {
  bool asleep = false;
  double stillTime = 0.0;  // Seconds the particles have been still, up to the last step.
  // The bodies' centres when the system fell asleep: a body moved by its engine without a
  // velocity (a teleport), added or removed, wakes it too.
  std::vector<float> bodyX, bodyY;
  void wakeUp() {
    asleep = false;
    stillTime = 0.0;
  }
};

/// At the start of a step of a sleeping system, after the coupling's beginStep: true when
/// the system stays asleep (the step is then done: time advances, nothing else changes);
/// false when something woke it (the step then runs as usual).
bool stayAsleep(SystemState& s);

/// After an ordinary step with sleep on: whether the particles were still, and once they
/// have been for timeToSleep, falls asleep (every velocity to zero).
void updateSleep(SystemState& s, float timeStep);

}  // namespace surge::detail
