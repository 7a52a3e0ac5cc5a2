#pragma once
// Particle pairs (springs) and triads (elastic triangles): made once at group creation,
// kept across steps, rewritten after every reorder and compaction, and solved with the
// bits of a serial sweep in creation order (Gauss-Seidel, like LiquidFun) on predicted
// positions p + dt v: here serially; the stages run the same sweep by waves (link_waves.h).
//
//   creation          appendSpringPairs / appendElasticTriads  (group range, positions)
//   reorder/compact   remapPairs / remapTriads                 (newIndexOfOld)
//   step stages       solveElastic, then solveSprings          (velocities in place)
//
// All particles have the same mass, so both solves conserve linear momentum exactly in
// exact arithmetic (equal and opposite for pairs, zero-sum corrections for triads).

#include <cstdint>
#include <span>

#include "aligned_array.h"
#include "surge/particle_flags.h"

namespace surge::detail {

/// Index value of a removed particle in a remap table.
inline constexpr std::uint32_t kRemovedIndex = 0xffffffffu;

struct ParticlePairs {  // SoA, in creation order
  AlignedArray<std::uint32_t> a, b;   // current particle indices
  AlignedArray<std::uint32_t> flags;  // flags[a] | flags[b] at creation
  AlignedArray<float> strength;       // pair strength (group strength)
  AlignedArray<float> restLength;     // distance at creation, metres
  std::size_t size() const { return a.size(); }
  void clear();
};

struct ParticleTriads {  // SoA, in creation order, or sorted by wave once the elastic stage ran
  AlignedArray<std::uint32_t> a, b, c;  // counter-clockwise at creation
  AlignedArray<std::uint32_t> flags;    // flags[a] | flags[b] | flags[c] at creation
  AlignedArray<float> strength;         // triad strength (group strength)
  AlignedArray<float> restAX, restAY, restBX, restBY, restCX, restCY;  // rest positions relative to the triangle's centroid, metres
  std::size_t size() const { return a.size(); }
  void clear();
};

/// Particles [first, first + count), contiguous just after creation.
struct GroupRange {
  std::uint32_t first, count;
  float strength;
};

/// The flags that make pairs (springs and barriers), and the flags with which a particle can
/// be paired (LiquidFun's k_pairFlags and ParticleCanBeConnected; rigid groups also connect).
inline constexpr std::uint32_t kPairFlags = kSpringParticle | kBarrierParticle;
inline constexpr std::uint32_t kConnectableFlags = kWallParticle | kSpringParticle | kElasticParticle;

/// LiquidFun's maxTriadDistance: a triad's edges are shorter than this many diameters.
inline constexpr float kMaxTriadDiameters = 2.0f;

/// The most pairs one particle may get from one appendPairs call that bounds them. A square
/// lattice pairs each particle with 4 others at LiquidFun's stride (0.75 D), 8 at 0.5 D and
/// 36 at 0.3 D; without a bound, a group packed far denser (or piled on one spot) pairs all
/// N^2 / 2 of its particles, and the barrier stage then scans the pile for every pair.
inline constexpr std::uint32_t kMaxPairsPerParticle = 32;
inline constexpr std::uint32_t kUnboundedPairs = 0xffffffffu;

/// Pairs between particles of the range closer than `diameter` (strictly d < D, tested as
/// d^2 < D^2 in float) whose flags[a] | flags[b] has one of `pairFlags`; appended sorted by
/// (a, b) with a < b. A grid of cells of one diameter over the range, O(n log n).
/// x, y, flags are indexed by particle index (the range's entries are read).
/// Returns false, appending nothing, as soon as a particle would get more than
/// `maxPairsPerParticle` pairs (so the work and memory stay O(n * bound)).
bool appendPairs(const float* x, const float* y, const std::uint32_t* flags, GroupRange range, float diameter,
                 std::uint32_t pairFlags, ParticlePairs& out, std::uint32_t maxPairsPerParticle = kUnboundedPairs);

/// Triangles flatter than this are no triads: height over longest side (twice the area over
/// the longest side squared). Float rounding makes the collinear boundary rows of a rotated
/// lattice slightly convex, and Qhull then adds slivers along them (height ~1e-7 of their
/// side); a lattice's own triangles have 0.5, a hexagonal packing's 0.87.
inline constexpr double kMinTriadHeightRatio = 0.01;

/// Triads from a Delaunay triangulation (Qhull) of the particles of the range, keeping
/// triangles whose three edges are all shorter than maxTriadDistance (strictly, squared, in
/// float), that are not flatter than kMinTriadHeightRatio, and whose flags union has
/// kElasticParticle. Vertices counter-clockwise; appended in the canonical order of
/// delaunayTriangles (sorted vertex triples), so deterministic. A range with fewer than
/// three particles, or all on one line, makes no triads.
void appendElasticTriads(const float* x, const float* y, const std::uint32_t* flags, GroupRange range,
                         float maxTriadDistance, ParticleTriads& out);

/// After particles are reordered (newIndexOfOld[old] = new) or compacted (removed ->
/// kRemovedIndex): rewrites the indices in place; entries touching a removed particle (or
/// an index outside the table, which is a caller bug) are dropped, the rest keep their order.
void remapPairs(ParticlePairs& pairs, std::span<const std::uint32_t> newIndexOfOld);
void remapTriads(ParticleTriads& triads, std::span<const std::uint32_t> newIndexOfOld);

/// After a reorder that removed nothing (newIndexOfOld a permutation of its indices):
/// the same rewrite without the checks and moves, in parallel chunks.
void permutePairsAndTriads(ParticlePairs& pairs, ParticleTriads& triads, std::span<const std::uint32_t> newIndexOfOld);

/// Springs, serially in creation order, for pairs whose flags have kSpringParticle:
/// d = (p_b + dt v_b) - (p_a + dt v_a), r = |d|, f = (springStrength / dt) * strength *
/// (restLength - r) * d / r; v_a -= f, v_b += f. A pair whose predicted particles coincide
/// (r == 0) has no direction and is skipped. dt <= 0 does nothing.
void solveSprings(const ParticlePairs& pairs, const float* x, const float* y, float* vx, float* vy, float dt,
                  float springStrength);

/// Elastic triads, serially in creation order, for triads whose flags have kElasticParticle:
/// predicted positions minus their centroid, best rotation R of the rest offsets onto them
/// (sin = sum cross(o, p), cos = sum dot(o, p), normalised; identity when both are 0), then
/// v += (elasticStrength / dt) * strength * (R o - p) for each vertex. dt <= 0 does nothing.
void solveElastic(const ParticleTriads& triads, const float* x, const float* y, float* vx, float* vy, float dt,
                  float elasticStrength);

/// Puts the triads in `order` (order[j] = the triad moved to j, a permutation); the scratch
/// arrays swap in and out of the triads' arrays (buffers are kept, not reallocated).
void permuteTriads(ParticleTriads& triads, std::span<const std::uint32_t> order,
                   AlignedArray<std::uint32_t>& indexScratch, AlignedArray<float>& valueScratch);

/// Whether no particle is in both a pair with kSpringParticle and a triad with
/// kElasticParticle (the pairs and triads solveSprings and solveElastic move), so the two
/// solves touch disjoint velocities. `marks` is scratch, resized to particleCount.
bool springsAndElasticDisjoint(const ParticlePairs& pairs, const ParticleTriads& triads, std::size_t particleCount,
                               AlignedArray<std::uint8_t>& marks);

}  // namespace surge::detail
