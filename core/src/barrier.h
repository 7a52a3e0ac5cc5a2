#pragma once
// Barriers (LiquidFun's SolveBarrier): pairs of barrier particles stop other particles from
// passing between them. For each barrier pair (a, b), in creation order, every particle c of
// another group near the segment is tested for crossing the moving segment within
// kBarrierCollisionTime substeps: (1 - s)(p_a + t v_a) + s (p_b + t v_b) = p_c + t v_c,
// a quadratic in t, with 0 <= t < kBarrierCollisionTime dt and 0 <= s <= 1. A particle that
// would cross takes the segment's velocity at the crossing point, v_c += dv with
// dv = v_a + s (v_b - v_a) - v_c, for the move of this substep only: the change is taken
// back after the move (LiquidFun applies the opposite force in the next substep), so the
// barrier neither absorbs momentum nor stores it. Particles of rigid groups move with
// their group's rigid motion here (velocity at the point), as in LiquidFun.

#include <cstdint>
#include <vector>

#include "surge/body_coupling.h"
#include "rigid_groups.h"

namespace surge::detail {

struct SystemState;

/// LiquidFun's b2_barrierCollisionTime: how many substeps ahead a crossing is looked for.
inline constexpr double kBarrierCollisionTime = 2.5;

/// A barrier pair whose particles are more than this many diameters apart along x or y (its
/// group torn apart: pairs are made shorter than one) stops acting as a barrier. LiquidFun has no such limit and scans the
/// cells of the pair's whole box, however long; a pair flung apart then costs a grid row
/// search per row it spans, every substep.
inline constexpr float kMaxBarrierSpanDiameters = 4.0f;

/// A velocity change given for one move: particle index and dv.
struct BarrierHit {
  std::uint32_t particle;
  float dvx, dvy;
};

/// Buffers of the barrier stage, reused across substeps.
struct BarrierScratch {
  std::vector<BarrierHit> hits;  // This substep's, in the order they were given.
  std::vector<IndexRange> ranges;
  std::vector<RigidSums> rigidSums;
  std::vector<RigidMotion> rigidMotions;
  void clear() { hits.clear(); }
};

/// The crossing of c with the moving segment a-b within [0, tMax), relative coordinates
/// (pba = p_b - p_a, pca = p_c - p_a, and the same for velocities): the first root t of
/// cross(pba + t vba, pca + t vca) = 0 with 0 <= s <= 1, s the crossing's place along the
/// segment. False when there is none.
bool barrierCrossing(double pbaX, double pbaY, double vbaX, double vbaY, double pcaX, double pcaY, double vcaX,
                     double vcaY, double tMax, double& s);

/// The barrier stage: gives the velocity changes (recorded in s.barrier.hits).
void solveBarriers(SystemState& s);

/// After the move: takes back the changes solveBarriers gave.
void restoreBarrierHits(SystemState& s);

}  // namespace surge::detail
