// Executor and the deterministic loops of parallel_for.h.

#include "surge/parallel/parallel_for.h"

#include <gtest/gtest.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include "rendezvous.h"
#include "surge/parallel/executor.h"
#include "worker_threads.h"

namespace {

using surge::parallel::chunkCount;
using surge::parallel::Executor;
using surge::parallel::forEachChunk;
using surge::parallel::forEachTask;
using surge::parallel::reduceChunks;

using surge::testing::allowThreads;
using surge::testing::Rendezvous;

TEST(Executor, RejectsThreadCountsOutOfRange) {
  EXPECT_THROW(Executor(0), std::invalid_argument);
  EXPECT_THROW(Executor(-3), std::invalid_argument);
  EXPECT_THROW(Executor(257), std::invalid_argument);
  Executor executor(2);
  EXPECT_THROW(executor.setThreadCount(0), std::invalid_argument);
  EXPECT_THROW(executor.setThreadCount(257), std::invalid_argument);
  EXPECT_EQ(executor.threadCount(), 2);  // unchanged by the failed calls
}

TEST(Executor, ArenaHasExactlyTheRequestedConcurrency) {
  for (int threads : {1, 2, 3, 8, 256}) {
    Executor executor(threads);
    EXPECT_EQ(executor.threadCount(), threads);
    EXPECT_EQ(executor.arena().max_concurrency(), threads);
    EXPECT_EQ(executor.run([] { return tbb::this_task_arena::max_concurrency(); }), threads);
  }
}

TEST(Executor, SetThreadCountReinitialisesTheArena) {
  Executor executor(1);
  const std::uint64_t firstId = executor.arenaId();
  executor.setThreadCount(3);
  EXPECT_EQ(executor.threadCount(), 3);
  EXPECT_EQ(executor.run([] { return tbb::this_task_arena::max_concurrency(); }), 3);
  EXPECT_NE(executor.arenaId(), firstId);
  const std::uint64_t secondId = executor.arenaId();
  executor.setThreadCount(3);
  EXPECT_NE(executor.arenaId(), secondId);
  EXPECT_NE(Executor(3).arenaId(), executor.arenaId());
}

TEST(Executor, RunReturnsResultsAndPropagatesExceptions) {
  Executor executor(2);
  EXPECT_EQ(executor.run([] { return 42; }), 42);
  int target = 0;
  int& ref = executor.run([&]() -> int& { return target; });
  EXPECT_EQ(&ref, &target);
  EXPECT_THROW(executor.run([]() -> int { throw std::runtime_error("boom"); }), std::runtime_error);
  EXPECT_EQ(executor.run([] { return 7; }), 7);  // still usable
}

TEST(ChunkCount, RoundsUpAndRejectsZeroChunkSize) {
  EXPECT_EQ(chunkCount(0, 4), 0u);
  EXPECT_EQ(chunkCount(1, 4), 1u);
  EXPECT_EQ(chunkCount(4, 4), 1u);
  EXPECT_EQ(chunkCount(5, 4), 2u);
  EXPECT_EQ(chunkCount(1000, 1), 1000u);
  EXPECT_THROW(chunkCount(10, 0), std::invalid_argument);
}

TEST(ForEachChunk, CoversEveryIndexExactlyOnceWithFixedBoundaries) {
  Executor executor(2);
  for (std::size_t n : {1u, 2u, 7u, 64u, 1000u, 1001u, 100'000u}) {
    for (std::size_t chunkSize : {1u, 3u, 64u, 1000u, 4096u}) {
      std::vector<std::atomic<int>> hits(n);
      const std::size_t chunks = chunkCount(n, chunkSize);
      std::vector<std::size_t> begins(chunks, ~std::size_t{0});
      std::vector<std::size_t> ends(chunks, ~std::size_t{0});
      std::vector<std::atomic<int>> calls(chunks);
      executor.run([&] {
        forEachChunk(n, chunkSize, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
          ASSERT_LT(chunk, chunks);
          calls[chunk].fetch_add(1, std::memory_order_relaxed);
          begins[chunk] = begin;
          ends[chunk] = end;
          for (std::size_t i = begin; i < end; ++i) hits[i].fetch_add(1, std::memory_order_relaxed);
        });
      });
      for (std::size_t c = 0; c < chunks; ++c) {
        ASSERT_EQ(calls[c].load(), 1) << "n=" << n << " chunkSize=" << chunkSize << " chunk=" << c;
        ASSERT_EQ(begins[c], c * chunkSize);
        ASSERT_EQ(ends[c], std::min(n, (c + 1) * chunkSize));
      }
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(hits[i].load(), 1) << "n=" << n << " i=" << i;
    }
  }
}

TEST(ForEachChunk, EmptyRangeCallsNothing) {
  int calls = 0;
  forEachChunk(0, 16, [&](std::size_t, std::size_t, std::size_t) { ++calls; });
  forEachTask(0, [&](std::size_t) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(ForEachChunk, SingleChunkRunsInlineOnTheCaller) {
  Executor executor(2);
  executor.run([] {
    const auto caller = std::this_thread::get_id();
    std::thread::id ranOn;
    forEachChunk(10, 16, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
      EXPECT_EQ(begin, 0u);
      EXPECT_EQ(end, 10u);
      EXPECT_EQ(chunk, 0u);
      ranOn = std::this_thread::get_id();
    });
    EXPECT_EQ(ranOn, caller);
  });
}

TEST(ForEachChunk, PropagatesExceptions) {
  Executor executor(2);
  EXPECT_THROW(executor.run([] {
    forEachChunk(1000, 10, [](std::size_t begin, std::size_t, std::size_t) {
      if (begin == 500) throw std::runtime_error("chunk failed");
    });
  }),
               std::runtime_error);
}

TEST(ForEachTask, CallsEveryTaskOnce) {
  Executor executor(3);
  std::vector<std::atomic<int>> calls(37);
  executor.run([&] { forEachTask(calls.size(), [&](std::size_t task) { calls[task].fetch_add(1); }); });
  for (auto& c : calls) EXPECT_EQ(c.load(), 1);
}

TEST(ForEachTask, TasksRunConcurrently) {
  // Two tasks that each wait for the other only both succeed if they overlap. The second
  // thread exists even on one CPU (worker_threads.h).
  const auto control = allowThreads(2);
  Executor executor(2);
  Rendezvous rendezvous(2);
  std::atomic<int> met{0};
  executor.run([&] {
    forEachTask(2, [&](std::size_t) {
      if (rendezvous.arriveAndWait(std::chrono::seconds(10))) met.fetch_add(1);
    });
  });
  EXPECT_EQ(met.load(), 2);
}

// --- Stack reuse after a loop (a ThreadSanitizer check) ------------------------------
// The worker that finishes a tbb::parallel_for last reads TBB's wait object in the
// caller's stack after Surge's join release; tsanAcquireWaitFrames (tsan_sync.h) gives
// TSan that edge. This test stages the case where TSan has lost the worker's history, so
// it cannot blame TBB: without that acquire, the TSan build reports a race here and the
// run fails. In other builds it checks that the staging ran as planned.

using Clock = std::chrono::steady_clock;

/// Spins on a relaxed load, which gives TSan no happens-before edge (on purpose).
bool waitRelaxed(const std::atomic<int>& flag, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (flag.load(std::memory_order_relaxed) == 0) {
    if (Clock::now() > deadline) return false;
    std::this_thread::yield();
  }
  return true;
}

/// Runs a two-task loop from a frame 64 KB deep, so TBB's wait object lies inside the
/// region scribbleStack writes later. The task on the worker sleeps after the two meet, so
/// the worker finishes last and reads the wait object (a pause, not a rendezvous: nothing
/// the caller's task can signal comes after its own end inside TBB). True if the tasks met.
[[gnu::noinline]] bool loopFinishedByTheWorker(std::thread::id caller) {
  volatile char depth[64 * 1024];
  depth[0] = 0;
  Rendezvous rendezvous(2);
  std::atomic<int> met{0};
  forEachTask(2, [&](std::size_t) {
    if (rendezvous.arriveAndWait(std::chrono::seconds(10))) met.fetch_add(1);
    if (std::this_thread::get_id() != caller) std::this_thread::sleep_for(std::chrono::milliseconds(200));
  });
  return met.load() == 2 && depth[0] == 0;
}

/// Writes 128 KB of the calling thread's stack.
[[gnu::noinline]] char scribbleStack() {
  char bytes[128 * 1024];
  std::memset(bytes, 7, sizeof(bytes));
  asm volatile("" : : "r"(bytes) : "memory");  // keeps the writes
  return bytes[1000];
}

TEST(ForEachChunk, CallerMayReuseItsStackAfterAWorkerFinishedTheLoop) {
  const auto control = allowThreads(2);
  Executor executor(2);
  bool twoThreads = false, workerFlooded = false, floodWritten = false, scribbled = false;
  executor.run([&] {
    const auto caller = std::this_thread::get_id();
    twoThreads = loopFinishedByTheWorker(caller);
    if (!twoThreads) return;
    // One task floods the worker's access history (TSan's default keeps the last 128K
    // accesses per thread); then the caller writes its stack while the worker is still in
    // its task, so nothing has synchronised the two since the first loop.
    std::atomic<int> historyFlooded{0}, stackWritten{0};
    std::vector<int> flood(std::size_t{8} << 20);
    forEachTask(2, [&](std::size_t) {
      if (std::this_thread::get_id() == caller) {
        if (stackWritten.load(std::memory_order_relaxed) != 0) return;  // both tasks came here
        workerFlooded = waitRelaxed(historyFlooded, std::chrono::seconds(20));
        if (workerFlooded) scribbled = scribbleStack() == 7;
        stackWritten.store(1, std::memory_order_relaxed);
      } else {
        for (std::size_t i = 0; i < flood.size(); ++i) flood[i] = static_cast<int>(i);
        historyFlooded.store(1, std::memory_order_relaxed);
        waitRelaxed(stackWritten, std::chrono::seconds(20));
      }
    });
    floodWritten = flood.back() == static_cast<int>(flood.size() - 1);
  });
  if (!twoThreads || !workerFlooded) GTEST_SKIP() << "the loops did not get two threads";
  EXPECT_TRUE(floodWritten);
  EXPECT_TRUE(scribbled);
}

TEST(ReduceChunks, FloatSumIsBitwiseIdenticalForAnyThreadCount) {
  const auto control = allowThreads(8);
  // Magnitudes spread over many octaves make float addition visibly order-dependent.
  std::mt19937 rng(11);
  std::vector<float> data(1'000'003);
  for (float& x : data)
    x = std::ldexp(std::uniform_real_distribution<float>(-1, 1)(rng), static_cast<int>(rng() % 40) - 20);
  constexpr std::size_t kChunk = 4096;
  const auto sumRange = [&](std::size_t begin, std::size_t end) {
    float s = 0;
    for (std::size_t i = begin; i < end; ++i) s += data[i];
    return s;
  };
  const auto add = [](float a, float b) { return a + b; };

  // The same chunk-then-fold order, computed serially, is the expected bit pattern.
  float expected = 0;
  for (std::size_t begin = 0; begin < data.size(); begin += kChunk) {
    expected = expected + sumRange(begin, std::min(data.size(), begin + kChunk));
  }
  for (int threads : {1, 2, 3, 8}) {
    Executor executor(threads);
    for (int repeat = 0; repeat < 5; ++repeat) {
      const float sum = executor.run([&] { return reduceChunks(data.size(), kChunk, 0.0f, sumRange, add); });
      EXPECT_EQ(std::bit_cast<std::uint32_t>(sum), std::bit_cast<std::uint32_t>(expected))
          << threads << " threads: " << sum << " vs " << expected;
    }
  }
}

TEST(ReduceChunks, EmptyRangeGivesIdentityAndCombinesInChunkOrder) {
  EXPECT_EQ(reduceChunks(
                0, 8, 5, [](std::size_t, std::size_t) { return 1; }, [](int a, int b) { return a + b; }),
            5);
  // A non-commutative combine shows the fold order: chunk 0 first.
  Executor executor(2);
  const std::vector<int> order = executor.run([] {
    return reduceChunks(
        10, 3, std::vector<int>{},
        [](std::size_t begin, std::size_t) { return std::vector<int>{static_cast<int>(begin)}; },
        [](std::vector<int> a, std::vector<int> b) {
          a.insert(a.end(), b.begin(), b.end());
          return a;
        });
  });
  EXPECT_EQ(order, (std::vector<int>{0, 3, 6, 9}));
}

}  // namespace
