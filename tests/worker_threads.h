#pragma once
// For tests that need several threads at once. TBB caps its workers process-wide at the
// CPUs the process may use (one under `taskset -c 0`), so without lifting the cap an
// Executor of two threads may get no worker and a test waiting for a second thread times
// out. With the cap lifted the workers exist and take turns on the CPUs there are.

#include <oneapi/tbb/global_control.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>

#include "rendezvous.h"
#include "surge/parallel/executor.h"
#include "surge/parallel/parallel_for.h"

namespace surge::testing {

/// Lets TBB run up to `threads` threads (callers included) while the result is alive.
inline tbb::global_control allowThreads(int threads) {
  return tbb::global_control(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
}

/// True if an Executor of `threads` threads really runs that many at once: one task each,
/// every task waiting until all have started, for `timeout` in all (a thread that runs the
/// tasks one after the other waits once).
inline bool allThreadsMeet(int threads, std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
  parallel::Executor executor(threads);
  Rendezvous rendezvous(threads);
  std::atomic<int> met{0};
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  executor.run([&] {
    parallel::forEachTask(static_cast<std::size_t>(threads), [&](std::size_t) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (rendezvous.arriveAndWait(std::max(left, std::chrono::milliseconds(0)))) met.fetch_add(1);
    });
  });
  return met.load() == threads;
}

}  // namespace surge::testing
