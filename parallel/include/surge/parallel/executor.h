#pragma once

#include <oneapi/tbb/task_arena.h>

#include <cstdint>
#include <memory>
#include <type_traits>
#include <utility>

namespace surge::parallel {

/// Owns the worker threads that Surge's parallel loops run on.
///
/// Wraps a `tbb::task_arena` whose concurrency is exactly `threadCount()` (the
/// calling thread counts as one of them). Everything that must respect the chosen
/// thread count — `forEachChunk`, `RadixSorter::sort`, `JobGraph::run` — is called
/// inside `run()`. Not copyable or movable: cached state (a JobGraph's flow graph)
/// is bound to the arena.
///
/// Note: TBB caps the number of worker threads process-wide (by default at the
/// hardware concurrency), so an arena wider than the machine gets at most that many
/// threads unless the application raises `tbb::global_control::max_allowed_parallelism`.
class Executor {
 public:
  /// Smallest accepted thread count.
  static constexpr int kMinThreads = 1;
  /// Largest accepted thread count.
  static constexpr int kMaxThreads = 256;

  /// Creates an arena of exactly `threadCount` threads.
  /// @throws std::invalid_argument if threadCount is outside [kMinThreads, kMaxThreads].
  explicit Executor(int threadCount);

  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  /// Re-initialises the arena with `n` threads. Must not be called from inside
  /// `run()` or while another thread is inside `run()`.
  /// @throws std::invalid_argument if n is outside [kMinThreads, kMaxThreads]; the
  ///         executor is then unchanged.
  void setThreadCount(int n);

  /// The arena's concurrency, as last requested.
  int threadCount() const;

  /// Identifies the current arena: unique in the process and changed by every
  /// `setThreadCount`, so state bound to an arena can tell when it went stale.
  std::uint64_t arenaId() const;

  /// Runs `f()` inside the arena and returns its result; an exception thrown by f
  /// propagates to the caller.
  template <class F>
  decltype(auto) run(F&& f) {
    using Result = std::invoke_result_t<F&>;
    if constexpr (std::is_reference_v<Result>) {
      // task_arena::execute cannot return a reference; pass its address through.
      auto* result = arena_.execute([&f] { return std::addressof(f()); });
      return static_cast<Result>(*result);
    } else {
      return arena_.execute(std::forward<F>(f));
    }
  }

  /// The underlying arena, for direct TBB use.
  tbb::task_arena& arena();

 private:
  int threadCount_;
  std::uint64_t arenaId_;
  tbb::task_arena arena_;
};

}  // namespace surge::parallel
