#pragma once
// Tiled contact generation over cell-sorted particles.
//
// Particle a (in cell k) is tested against two contiguous index ranges of the sorted arrays:
// the rest of its own cell plus the cell to its right (keys k .. k+1, indices after a), and
// the three cells of the next row (keys k+rowStride-1 .. k+rowStride+1). Every pair closer
// than a diameter is found exactly once, with a < b (wall-wall pairs are left out once
// their weights are stored, see ContactInputs::skipWallPairs). Within a tile the range ends
// only move forward, so finding them is a linear walk, not a search per particle.

#include <cstdint>
#include <span>
#include <vector>

#include "cell_grid.h"
#include "contact_buffer.h"

namespace surge::detail {

/// Particles per tile the splitter aims for (tiles hold whole rows, so they vary).
inline constexpr std::uint32_t kTileTargetParticles = 2048;

/// Bounds on one particle's contact search, so that memory and time grow with the particle
/// count, not its square, when particles pile up (thousands created on one point would
/// otherwise make every pair a contact). A particle scans at most kMaxCandidatesPerRange
/// candidates in each of its two ranges (its cell and the next, the three cells below) and
/// keeps at most kMaxContactsPerParticle of the contacts it finds (in search order, so the
/// same ones for every kernel width and thread count); the particles of a pile still push
/// each other apart and it spreads out. No ordinary scene comes near: settled water has a few
/// contacts per particle, each found once (PileUp.OrdinaryWaterNeverReachesTheBounds).
inline constexpr std::uint32_t kMaxCandidatesPerRange = 256;
inline constexpr std::uint32_t kMaxContactsPerParticle = 64;

/// Splits sorted particles into tiles of whole grid rows, about `target` particles each.
/// Depends only on the keys, never on the thread count.
void buildTiles(const CellGrid& grid, const CellKeys& keys, std::size_t count, std::uint32_t target,
                std::vector<Tile>& tiles);

struct ContactInputs {
  const float* x = nullptr;
  const float* y = nullptr;
  float diameter = 1.0f;
  const std::uint32_t* wallFlags = nullptr;  // Particle flags when the scene has wall particles.
  bool skipWallPairs = false;                // Wall-wall weights are known (staticWeight).
};

/// Finds the contacts of one tile: emitted into `scratch` by a, then by b; written to `out`
/// in the batched solve layout (contact_buffer.h), with weight and unit normal. Writes only
/// the two buffers, so all tiles can run at once.
template <class Lanes>
void findTileContacts(const CellGrid& grid, const CellKeys& keys, const ContactInputs& in, Tile tile,
                      SearchHits& scratch, ContactBuffer& out);

/// Fills contacts.wallBits from the particles' wall flags (what the contact stage does
/// wide for scenes with wall particles), for any size of buffer.
void computeWallBits(ContactBuffer& contacts, const std::uint32_t* flags);

/// Adds the weight of each contact between two wall particles to both, in contact order
/// (the wall-wall part of their weight, constant while walls do not change). Same parity
/// rule as accumulateWeights.
void accumulateWallPairWeights(const ContactBuffer& contacts, const std::uint32_t* flags, float* weight);

/// Adds each contact's weight to both of its particles, in contact order. Writes the tile's
/// particles and the next tile's first row: run even tiles in parallel, then odd ones.
void accumulateWeights(const ContactBuffer& contacts, float* weight);

}  // namespace surge::detail
