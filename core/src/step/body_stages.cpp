// Bodies: the particle side of the exchange with a BodyCoupling (contacts, pressure,
// damping, continuous collision). The coupling does the body side.

#include <algorithm>

#include "body_solve.h"
#include "pressure.h"
#include "stage_helpers.h"
#include "stage_table.h"

namespace surge::detail {
namespace {

// The view of the particles a BodyCoupling gets in this substep.
SubstepParticles substepParticles(SystemState& s) {
  ParticleStore& p = s.particles;
  const std::size_t n = p.size();
  SubstepParticles view = SubstepParticlesAccess::make(s);
  view.positionX = std::span<const float>(p.positionX.data(), n);
  view.positionY = std::span<const float>(p.positionY.data(), n);
  view.velocityX = std::span<float>(p.velocityX.data(), n);
  view.velocityY = std::span<float>(p.velocityY.data(), n);
  view.flags = std::span<const std::uint32_t>(p.flags.data(), n);
  view.dt = s.substep.dt;
  view.diameter = s.substep.diameter;
  view.particleMass = s.substep.particleMass;
  view.substep = s.substepIndex;
  return view;
}

BodySolveParams bodySolveParams(const SystemState& s) {
  const SubstepConstants& c = s.substep;
  BodySolveParams params;
  params.velocityPerPressure = c.velocityPerPressure;
  params.pressurePerWeight = s.def.pressureStrength * c.criticalPressure;
  params.linearDamping = stableDampingStrength(s.def.dampingStrength);
  params.quadraticDamping = 1.0f / c.criticalVelocity;
  params.particleInverseMass = 1.0f / c.particleMass;
  return params;
}

ParticleArrays particleArrays(SystemState& s) {
  ParticleStore& p = s.particles;
  return {p.positionX.data(), p.positionY.data(), p.velocityX.data(), p.velocityY.data(), p.flags.data()};
}

}  // namespace

// Beside the particle contact search: both only read the sorted positions.
bool stageBodyContacts(SystemState& s) {
  s.coupling->findContacts(substepParticles(s), s.bodies, s.bodyContacts);
  // After the coupling's own use of the weights (they give it the distances).
  if (const float offset = s.def.bodyContactOffset; offset > 0.0f) {
    for (float& w : s.bodyContacts.weight) w = std::max(0.0f, w - offset);
  }
  s.profile.bodyContactCount = s.bodyContacts.size();
  return true;
}

bool stageBodyPressure(SystemState& s) {
  solveBodyPressure(s.bodyContacts, s.pressure.data(), particleArrays(s), s.bodies, bodySolveParams(s));
  return true;
}

bool stageBodyDamping(SystemState& s) {
  solveBodyDamping(s.bodyContacts, particleArrays(s), s.bodies, bodySolveParams(s));
  return true;
}

// The body sides of materials, just before the particle side (LiquidFun's order).
bool stageBodyViscous(SystemState& s) {
  solveBodyViscous(s.bodyContacts, particleArrays(s), s.bodies, s.def.viscousStrength, 1.0f / s.substep.particleMass);
  return true;
}

bool stageBodyPowder(SystemState& s) {
  solveBodyPowder(s.bodyContacts, particleArrays(s), s.bodies, s.def.powderStrength * s.substep.criticalVelocity,
                  1.0f / s.substep.particleMass);
  return true;
}

bool stageBodyExtraDamping(SystemState& s) {
  solveBodyExtraDamping(s.bodyContacts, particleArrays(s), s.bodies, 1.0f / s.substep.particleMass);
  return true;
}

// LiquidFun's DetectStuckParticle, per handle slot (reached through the step's composed
// order): a particle touching two or more fixtures in more than `threshold` consecutive
// substeps is a candidate; a substep without any body contact starts its count again.
bool stageStuckParticles(SystemState& s) {
  StuckCounts& stuck = s.stuck;
  if (stuck.threshold <= 0) return false;
  const ParticleStore& p = s.particles;
  const std::size_t slots = s.particleHandles.slotCount();
  if (stuck.contacts.size() < slots) {
    stuck.contacts.resize(slots, 0), stuck.consecutive.resize(slots, 0);
    stuck.countedIn.resize(slots, 0), stuck.lastTouched.resize(slots, 0);
  }
  const std::uint32_t* coldIndex = s.cold.pending ? s.cold.order.data() : nullptr;
  const std::uint64_t now = s.substepCount;
  stuck.candidates.clear();
  for (const std::uint32_t i : s.bodyContacts.particle) {
    const std::uint32_t slot = p.slot[coldIndex != nullptr ? coldIndex[i] : i];
    if (stuck.countedIn[slot] != now) {
      stuck.countedIn[slot] = now, stuck.contacts[slot] = 0;
      if (now > stuck.lastTouched[slot] + 1) stuck.consecutive[slot] = 0;
    }
    if (++stuck.contacts[slot] == 2 && ++stuck.consecutive[slot] > static_cast<std::uint32_t>(stuck.threshold))
      stuck.candidates.push_back({slot, s.particleHandles.generation(slot)});
    stuck.lastTouched[slot] = now;
  }
  std::sort(stuck.candidates.begin(), stuck.candidates.end(),
            [](ParticleHandle a, ParticleHandle b) { return a.slot < b.slot; });
  return true;
}

// After the velocity limit, so a particle moves at most D per substep (what bounds the
// coupling's search boxes).
bool stageBodyCollision(SystemState& s) {
  SubstepParticles view = substepParticles(s);
  s.coupling->collide(view, s.bodies);
  return true;
}

}  // namespace surge::detail
