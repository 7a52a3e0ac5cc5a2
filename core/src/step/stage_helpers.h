#pragma once
// What the stage functions share: the particle chunking, the tile parity
// loop and per-worker scratch sizing. Every loop uses fixed chunks or tiles that depend on
// the data only, and every sum runs in a fixed order, so a step gives the same bits for
// any thread count.

#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <cstddef>

#include "surge/parallel/parallel_for.h"
#include "system_state.h"

namespace surge::detail {

/// Particles per chunk of the per-particle loops (fixed, never from the thread count).
inline constexpr std::size_t kParticleChunk = 16384;

/// f(begin, end) over the particles [0, count) in chunks of kParticleChunk.
template <class F>
void forEachParticleChunk(std::size_t count, F&& f) {
  parallel::forEachChunk(count, kParticleChunk, [&](std::size_t begin, std::size_t end, std::size_t) { f(begin, end); });
}

/// Even tiles in parallel, then odd tiles: tiles of one parity share no particle.
template <class F>
void forEachTileByParity(std::size_t tileCount, F&& f) {
  for (std::size_t parity = 0; parity < 2; ++parity) {
    const std::size_t tasks = (tileCount + 1 - parity) / 2;
    parallel::forEachTask(tasks, [&](std::size_t task) { f(2 * task + parity); });
  }
}

/// Index of the worker running the calling task (for per-worker scratch).
inline std::size_t currentWorker() { return static_cast<std::size_t>(tbb::this_task_arena::current_thread_index()); }

/// One scratch buffer per worker, each with room for `needed` elements: all keep the same
/// capacity, so whether one grows never depends on which worker took which tile.
template <class Buffer>
void reserveWorkerScratch(std::vector<Buffer>& scratch, std::size_t workers, std::size_t needed) {
  if (scratch.size() < workers) scratch.resize(workers);
  std::size_t room = 0;
  for (const Buffer& buffer : scratch) room = std::max(room, buffer.capacity());
  if (needed > room) room = std::max(needed + needed / 4, room + room / 2);  // Headroom, as AlignedArray::reserve.
  for (Buffer& buffer : scratch) buffer.reserveExact(room);
}

}  // namespace surge::detail
