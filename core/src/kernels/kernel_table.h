#pragma once
// The engine's vector kernels as a table of functions, one table per lane set.
//
// Every kernel is a template over a lane set (surge/simd/wide.h); a table holds one
// instantiation of each. The scalar table is always built. With SURGE_SIMD on x86-64 there
// is one table per instruction set (SSE2, AVX2, AVX-512), each compiled on its own with
// that set's flags (kernels/arch_kernels.cpp), so one library runs on any x86-64 and uses
// the widest the CPU has. Elsewhere one table is built for the compiler's target. The
// kernels use only lane-wise IEEE operations, so every table gives the same bits.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace surge::detail {

struct CellGrid;
struct CellKeys;
struct ContactInputs;
struct Tile;
struct SearchHits;
struct ContactBuffer;
struct ResortScratch;
struct ResortChunk;
struct PressureFieldParams;
struct ContactSolveParams;
struct MaterialContacts;
struct ParticleTriads;
struct ParticlePairs;
template <class T>
class AlignedArray;

struct KernelTable {
  const char* name;   ///< "scalar", "sse2", "avx2", "avx512" or "wide".
  std::size_t width;  ///< Float lanes.
  void (*narrowCellKeys)(const CellGrid&, const float* x, const float* y, std::size_t begin, std::size_t end,
                         std::uint32_t* out);
  void (*splitResortChunk)(const std::uint32_t* keys, const std::uint32_t* previous, std::size_t begin,
                           std::size_t end, ResortScratch&, ResortChunk&);
  void (*mergeResortChunk)(std::size_t begin, const ResortChunk&, ResortScratch&, std::uint32_t* order);
  void (*findTileContacts)(const CellGrid&, const CellKeys&, const ContactInputs&, Tile, SearchHits& scratch,
                           ContactBuffer& out);
  void (*computePressureField)(std::size_t begin, std::size_t end, const float* weight, float* pressure, float* vx,
                               float* vy, const PressureFieldParams&);
  void (*solvePressureAndDampingPairs)(const ContactBuffer&, const float* pressure, float* velocityPairs,
                                       const ContactSolveParams&, bool wallShares, AlignedArray<float>& scratch);
  void (*listMaterialContacts)(const ContactBuffer&, const std::uint32_t* words, const std::int32_t* wholeGroups,
                               std::uint32_t lists, MaterialContacts& out);
  void (*solveElasticWaves)(const ParticleTriads&, std::span<const std::uint32_t> waveEnds, const float* x,
                            const float* y, float* vx, float* vy, float dt, float elasticStrength);
  void (*solveSpringWaves)(const ParticlePairs&, std::span<const std::uint32_t> order,
                           std::span<const std::uint32_t> waveEnds, const float* x, const float* y, float* vx,
                           float* vy, float dt, float springStrength);
  void (*limitVelocity)(std::size_t begin, std::size_t end, float* vx, float* vy, float maxSpeed);
  void (*move)(std::size_t begin, std::size_t end, float* x, float* y, const float* vx, const float* vy, float dt);
  void (*limitVelocityAndMove)(std::size_t begin, std::size_t end, float* x, float* y, float* vx, float* vy,
                               float dt, float maxSpeed);
};

/// The one-lane table (the plain path every other table is tested against).
const KernelTable& scalarKernels();

/// The tables this build holds and this CPU can run, narrowest first; the first is the
/// scalar one.
std::span<const KernelTable* const> availableKernels();

/// The widest available table.
const KernelTable& widestKernels();

/// The available widths for messages: "1, 4, 8, 16".
std::string kernelWidthList();

/// The available table of `width` lanes, or nullptr.
const KernelTable* kernelsOfWidth(std::size_t width);

/// What a new particle system runs: the table of the width in the environment variable
/// SURGE_SIMD_WIDTH when it is set (an error when this build and CPU have no such width),
/// else the widest.
const KernelTable& defaultKernels();

}  // namespace surge::detail
