#include "surge/parallel/executor.h"

#include <atomic>
#include <stdexcept>
#include <string>

namespace surge::parallel {
namespace {

int validatedThreadCount(int n) {
  if (n < Executor::kMinThreads || n > Executor::kMaxThreads) {
    throw std::invalid_argument("Executor: thread count " + std::to_string(n) + " is outside [" +
                                std::to_string(Executor::kMinThreads) + ", " + std::to_string(Executor::kMaxThreads) +
                                "]");
  }
  return n;
}

std::uint64_t nextArenaId() {
  // Process-wide so that two executors (or one executor before and after
  // setThreadCount) never share an id, even if one reuses another's address.
  static std::atomic<std::uint64_t> counter{0};
  return counter.fetch_add(1, std::memory_order_relaxed) + 1;
}

}  // namespace

Executor::Executor(int threadCount)
    : threadCount_(validatedThreadCount(threadCount)), arenaId_(nextArenaId()), arena_(threadCount_) {
  // Initialise now rather than on first use so construction is where any
  // resource failure shows up, not the first parallel call.
  arena_.initialize();
}

void Executor::setThreadCount(int n) {
  validatedThreadCount(n);
  arena_.terminate();
  arena_.initialize(n);
  threadCount_ = n;
  arenaId_ = nextArenaId();
}

int Executor::threadCount() const { return threadCount_; }

std::uint64_t Executor::arenaId() const { return arenaId_; }

tbb::task_arena& Executor::arena() { return arena_; }

}  // namespace surge::parallel
