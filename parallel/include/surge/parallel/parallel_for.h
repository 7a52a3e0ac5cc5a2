#pragma once

// Deterministic parallel loops. Work is cut into chunks whose boundaries depend only
// on the problem size and the chunk size — never on the thread count — so code that
// keeps one result per chunk and combines them in chunk order gets bitwise identical
// results on any number of threads. Call these inside Executor::run to choose the
// thread count; outside, they use TBB's default arena.

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/partitioner.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#include "surge/parallel/tsan_sync.h"

namespace surge::parallel {

/// Number of chunks of `chunkSize` items needed to cover `n` items (the last chunk
/// may be shorter).
/// @throws std::invalid_argument if chunkSize is 0.
inline std::size_t chunkCount(std::size_t n, std::size_t chunkSize) {
  if (chunkSize == 0) throw std::invalid_argument("chunkCount: chunkSize must be positive");
  return n / chunkSize + (n % chunkSize != 0 ? 1 : 0);
}

namespace detail {

/// Runs `task(c)` for c in [0, chunks) as TBB tasks, one chunk each. Out of line, so that
/// TBB's wait object lies below `callerLocal` (see tsanAcquireWaitFrames).
template <class Task>
[[gnu::noinline]] void runChunkTasks(std::size_t chunks, const Task& task, const void* callerLocal) {
  struct AcquireWaitFrames {
    const void* callerLocal;
    ~AcquireWaitFrames() { tsanAcquireWaitFrames(callerLocal); }  // also when a chunk threw
  } acquireOnExit{callerLocal};
  // simple_partitioner with grain 1 hands out single chunks, so a chunk is the
  // unit of both work and load balancing.
  tbb::parallel_for(std::size_t{0}, chunks, task, tbb::simple_partitioner());
}

}  // namespace detail

/// Calls `f(begin, end, chunkIndex)` once for every chunk
/// c = [c*chunkSize, min(n, (c+1)*chunkSize)), possibly concurrently and in any
/// order. Zero or one chunk runs inline on the calling thread, without tasks.
/// Exceptions thrown by f propagate (remaining chunks may be skipped).
/// @throws std::invalid_argument if chunkSize is 0.
template <class F>
void forEachChunk(std::size_t n, std::size_t chunkSize, F&& f) {
  const std::size_t chunks = chunkCount(n, chunkSize);
  if (chunks == 0) return;
  if (chunks == 1) {
    f(std::size_t{0}, n, std::size_t{0});
    return;
  }
  // Fork/join edges for ThreadSanitizer (tsan_sync.h); no code in other builds.
  char forkToken = 0, joinToken = 0;
  tsanRelease(&forkToken);
  const TsanAcquireOnExit join(&joinToken);
  // The index form hands each task its chunk by value, so Surge's code never reads the
  // range objects TBB passes between threads.
  detail::runChunkTasks(
      chunks,
      [&](std::size_t c) {
        tsanAcquire(&forkToken);
        const std::size_t begin = c * chunkSize;
        f(begin, std::min(n, begin + chunkSize), c);
        tsanRelease(&joinToken);
      },
      &joinToken);
}

/// Calls `f(task)` for every task in [0, taskCount); each call is a separate TBB
/// task, so tasks can run concurrently (but are not guaranteed to). A single task
/// runs inline. Exceptions thrown by f propagate.
template <class F>
void forEachTask(std::size_t taskCount, F&& f) {
  forEachChunk(taskCount, 1, [&](std::size_t task, std::size_t, std::size_t) { f(task); });
}

/// Stack bytes that reduceChunks keeps for its per-chunk results of trivial types.
inline constexpr std::size_t kInlineReductionBytes = 16384;

/// Deterministic reduction over [0, n): `map(begin, end)` produces one T per chunk
/// (chunks as in forEachChunk), and the per-chunk results are folded serially in
/// chunk order, starting from `identity`, with `combine(accumulated, chunkResult)`.
/// Because the chunking and the fold order ignore the thread count, floating-point
/// results are bitwise identical on any number of threads.
/// @throws std::invalid_argument if chunkSize is 0.
template <class T, class Map, class Combine>
T reduceChunks(std::size_t n, std::size_t chunkSize, T identity, Map map, Combine combine) {
  // Chunk results live on the stack while they fit, so a reduction inside a simulation
  // step allocates nothing: up to kInlineReductionBytes of them when T needs no
  // initialising (the step's reductions, 4 to 16 bytes per chunk of 16k particles: 16M
  // particles or more), else 64. An array of T (never std::vector<bool>, whose packed
  // bits would make concurrent writes to neighbouring chunks a data race).
  constexpr std::size_t kInlinePartials =
      std::is_trivially_default_constructible_v<T> ? std::max<std::size_t>(64, kInlineReductionBytes / sizeof(T)) : 64;
  const std::size_t chunks = chunkCount(n, chunkSize);
  std::array<T, kInlinePartials> inlinePartials;
  std::unique_ptr<T[]> heapPartials;
  T* partials = inlinePartials.data();
  if (chunks > kInlinePartials) {
    heapPartials = std::make_unique<T[]>(chunks);
    partials = heapPartials.get();
  }
  forEachChunk(n, chunkSize,
               [&](std::size_t begin, std::size_t end, std::size_t chunk) { partials[chunk] = map(begin, end); });
  T result = std::move(identity);
  for (std::size_t c = 0; c < chunks; ++c) result = combine(std::move(result), std::move(partials[c]));
  return result;
}

}  // namespace surge::parallel
