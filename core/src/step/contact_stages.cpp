// Contacts: the tiled search for particle pairs closer than a diameter, and the weights.

#include "contacts.h"
#include "body_solve.h"
#include "stage_helpers.h"
#include "stage_table.h"
#include "surge/parallel/tsan_sync.h"

namespace surge::detail {
namespace {

// Contact room per particle reserved ahead of the search: settled water has about 4.8, a
// flowing scene's densest tiles a little more. The room grows with headroom when a tile
// needs more, so a steady state reallocates nothing.
constexpr std::size_t kReservedContactsPerParticle = 5;

}  // namespace

bool stageContacts(SystemState& s) {
  ParticleStore& p = s.particles;
  const std::uint32_t* wallFlags = (s.features & kWallParticle) ? p.flags.data() : nullptr;
  ContactInputs inputs{p.positionX.data(), p.positionY.data(), s.substep.diameter, wallFlags};
  // Colour mixing and tension act on wall-wall contacts too, so those keep them.
  inputs.skipWallPairs =
      wallFlags != nullptr && s.wallWeights.valid && !(s.features & (kColorMixingParticle | kTensileParticle));
  s.wallWeights.skippedThisSubstep = inputs.skipWallPairs;
  // The search output is scratch: one buffer per worker is enough (with the room of the
  // largest tile), and which worker searches a tile does not change the tile's result.
  std::size_t largestTileRoom = 0;
  for (const Tile& tile : s.tiles)
    largestTileRoom = std::max<std::size_t>(largestTileRoom, kReservedContactsPerParticle * (tile.end - tile.begin));
  reserveWorkerScratch(s.workers.search, static_cast<std::size_t>(s.executor.threadCount()), largestTileRoom);
  parallel::forEachTask(s.tiles.size(), [&](std::size_t t) {
    SearchHits& scratch = s.workers.search[currentWorker()];
    const parallel::TsanSlotScratch slotScratch(&scratch);
    // A tile's own room: rows move between tiles as the flow changes, and a buffer grows
    // (with headroom) only past its largest tile so far.
    const std::size_t room = kReservedContactsPerParticle * (s.tiles[t].end - s.tiles[t].begin);
    s.tileContacts[t].reserve(room);
    if (wallFlags != nullptr) s.tileContacts[t].reserveWallBits(room);
    s.kernels->findTileContacts(s.grid, s.keys, inputs, s.tiles[t], scratch, s.tileContacts[t]);
  });
  std::uint64_t total = 0, capped = 0;
  for (std::size_t t = 0; t < s.tiles.size(); ++t) {
    total += s.tileContacts[t].realCount;
    capped += s.tileContacts[t].cappedParticles;
  }
  s.profile.contactCount = total;
  s.profile.cappedContactParticles = std::max(s.profile.cappedContactParticles, capped);
  return true;
}

// The user's should-collide filter, between the search and the weights, on this thread in
// contact order. A refused contact becomes padding (a == b, zero weight and normal), which
// every pass adds nothing for. Handles come through the step's composed order (the slots are
// cold data).
bool stageContactFilter(SystemState& s) {
  if (!s.particleContactFilter) return false;
  const ParticleStore& p = s.particles;
  const std::uint32_t* coldIndex = s.cold.pending ? s.cold.order.data() : nullptr;
  const auto handleOf = [&](std::uint32_t i) {
    const std::uint32_t slot = p.slot[coldIndex != nullptr ? coldIndex[i] : i];
    return ParticleHandle{slot, s.particleHandles.generation(slot)};
  };
  const std::uint32_t* flags = p.flags.data();
  std::uint64_t dropped = 0;
  for (std::size_t t = 0; t < s.tiles.size(); ++t) {  // Buffers past the tiles are stale.
    ContactBuffer& c = s.tileContacts[t];
    for (std::size_t k = 0; k < c.size(); ++k) {
      const std::uint32_t a = c.a[k], b = c.b[k];
      if (isPaddingContact(a, b) || !((flags[a] | flags[b]) & kParticleContactFilterParticle)) continue;
      if ((flags[a] & flags[b]) & kWallParticle) continue;  // Two walls exchange nothing.
      if (s.particleContactFilter(handleOf(a), handleOf(b))) continue;
      c.b[k] = a, c.weight[k] = 0.0f, c.normalX[k] = 0.0f, c.normalY[k] = 0.0f;
      if (c.wallBits.size() > 0) {
        std::uint32_t& word = c.wallBits[k / kSolveBatch];
        word = (word & ~wallBit(k, true)) | ((word & wallBit(k, false)) ? wallBit(k, true) : 0u);
      }
      --c.realCount;
      ++dropped;
    }
  }
  s.profile.contactCount -= dropped;
  return true;
}

bool stageWeights(SystemState& s) {
  ParticleStore& p = s.particles;
  float* weight = p.weight.data();
  // When the search skipped wall-wall pairs, their stored weights are the starting point
  // (not otherwise: colour mixing and tension keep those pairs, which would count twice).
  const float* start = s.wallWeights.skippedThisSubstep ? p.staticWeight.data() : nullptr;
  forEachParticleChunk(p.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) weight[i] = start != nullptr ? start[i] : 0.0f;
  });
  forEachTileByParity(s.tiles.size(), [&](std::size_t t) { accumulateWeights(s.tileContacts[t], weight); });
  if (s.features & kFeatureBodies) addBodyContactWeights(s.bodyContacts, weight);
  if ((s.features & kWallParticle) && !s.wallWeights.valid) {
    // This substep still found wall-wall pairs: keep their weights for the next ones.
    float* fixed = p.staticWeight.data();
    forEachParticleChunk(p.size(), [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) fixed[i] = 0.0f;
    });
    forEachTileByParity(s.tiles.size(),
                        [&](std::size_t t) { accumulateWallPairWeights(s.tileContacts[t], p.flags.data(), fixed); });
    s.wallWeights.valid = true;
  }
  return true;
}

}  // namespace surge::detail
