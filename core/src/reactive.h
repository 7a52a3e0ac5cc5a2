#pragma once
// Reactive particles (LiquidFun's UpdatePairsAndTriadsWithReactiveParticles): in the first
// substep after a particle gets kReactiveParticle, it is paired with the particles it
// touches and joined in triads with its neighbours, as createGroup would (pairs where the
// two have spring or barrier, triads where the three have elastic; all of them connectable:
// wall, spring or elastic, or of a rigid group), and then loses the flag. Pairs already
// there are kept, not doubled.
//
// New pairs come from this substep's contacts (rest length: the current distance; strength: the
// smaller of the two groups', 1 without a group), sorted by index pair; new triads from a
// Delaunay triangulation of the connectable particles within 4 D of a reactive one (a triad's
// edges are shorter than 2 D, so its empty circle lies inside), each with a reactive vertex.
// Serial: it runs in one substep each time particles are made reactive.

namespace surge::detail {

struct SystemState;

/// The reactive stage: false when no particle has the flag (nothing to do).
bool updateReactivePairsAndTriads(SystemState& s);

}  // namespace surge::detail
