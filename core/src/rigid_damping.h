#pragma once
// LiquidFun's SolveRigidDamping: damping between rigid groups and what they touch, with the
// group's mass and inertia on its side. For a body contact of a rigid group's particle, and
// for a particle contact between two groups of which one at least is rigid, where the two
// sides close in along the normal (vn < 0, velocities at the contact point: a rigid group's
// from its rigid motion, the middle of the two particles for a particle contact):
//   f = dampingStrength x w x vn / (1/M_a + t_a^2 / I_a + 1/M_b + t_b^2 / I_b),  t = cross(p - c, n)
// (w at most 1 for body contacts), +f n on a, -f n on b. A rigid group takes it as a whole
// (its V and Omega change; the change is then given to its particles), a particle alone
// (wall particles are infinitely massive), a body through its impulse. Serial, body
// contacts first, then particle contacts in contact order: impulses on shared groups and
// bodies add up in a fixed order.

namespace surge::detail {

struct SystemState;

/// Each particle's rigid group (or -1) into s.rigidDamping.rigidOf, for the material
/// listing, which lists rigid damping's particle contacts, and for the stage.
void markRigidParticles(SystemState& s);

/// The rigid-damping stage (after markRigidParticles and the material listing of this
/// substep); false when it changed nothing.
bool solveRigidDamping(SystemState& s);

}  // namespace surge::detail
