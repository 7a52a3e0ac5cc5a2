// JobGraph: ordering, concurrency, re-runs, rejected graphs, exceptions, nesting.

#include "surge/parallel/job_graph.h"

#include <gtest/gtest.h>
#include <oneapi/tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "rendezvous.h"
#include "surge/parallel/executor.h"
#include "surge/parallel/parallel_for.h"
#include "worker_threads.h"

namespace {

using surge::parallel::Executor;
using surge::parallel::forEachChunk;
using surge::parallel::JobGraph;
using surge::parallel::reduceChunks;

using surge::testing::allowThreads;
using surge::testing::Rendezvous;

/// Records, per job and per run, when it started and ended on one shared clock
/// (an atomic tick), so "B started after A ended" is a plain comparison.
struct Timeline {
  explicit Timeline(std::size_t jobs) : started(jobs), ended(jobs), runs(jobs) {}

  std::function<void()> job(std::size_t id) {
    return [this, id] {
      started[id].store(clock.fetch_add(1));
      runs[id].fetch_add(1);
      ended[id].store(clock.fetch_add(1));
    };
  }
  bool before(std::size_t first, std::size_t second) const { return ended[first].load() < started[second].load(); }

  std::atomic<std::int64_t> clock{0};
  std::vector<std::atomic<std::int64_t>> started;
  std::vector<std::atomic<std::int64_t>> ended;
  std::vector<std::atomic<int>> runs;
};

TEST(JobGraph, ChainRunsInOrder) {
  Executor executor(2);
  Timeline timeline(5);
  JobGraph graph;
  for (std::size_t j = 0; j < 5; ++j) graph.add("step" + std::to_string(j), timeline.job(j));
  // Added in reverse to show the order comes from the edges, not from add().
  for (std::size_t j = 4; j > 0; --j) graph.depend(j, j - 1);
  graph.run(executor);
  for (std::size_t j = 1; j < 5; ++j) EXPECT_TRUE(timeline.before(j - 1, j)) << j;
  for (auto& r : timeline.runs) EXPECT_EQ(r.load(), 1);
}

TEST(JobGraph, DiamondRespectsAllEdgesOverManyRuns) {
  // Let the 4-thread executor really get its threads on a small machine.
  const auto control = allowThreads(4);
  for (int threads : {1, 2, 4}) {
    Executor executor(threads);
    Timeline timeline(4);
    JobGraph graph;
    const auto top = graph.add("top", timeline.job(0));
    const auto left = graph.add("left", timeline.job(1));
    const auto right = graph.add("right", timeline.job(2));
    const auto bottom = graph.add("bottom", timeline.job(3));
    graph.depend(left, top);
    graph.depend(right, top);
    graph.depend(bottom, left);
    graph.depend(bottom, right);
    graph.depend(bottom, right);  // repeated: no effect
    for (int run = 1; run <= 100; ++run) {
      graph.run(executor);
      ASSERT_TRUE(timeline.before(top, left));
      ASSERT_TRUE(timeline.before(top, right));
      ASSERT_TRUE(timeline.before(left, bottom));
      ASSERT_TRUE(timeline.before(right, bottom));
      for (auto& r : timeline.runs) ASSERT_EQ(r.load(), run) << threads << " threads";
    }
  }
}

TEST(JobGraph, IndependentJobsRunConcurrently) {
  // Each job waits for the other: only possible if both run at the same time. The second
  // thread exists even on one CPU (worker_threads.h).
  const auto control = allowThreads(2);
  Executor executor(2);
  Rendezvous rendezvous(2);
  std::atomic<int> met{0};
  JobGraph graph;
  for (const char* name : {"a", "b"}) {
    graph.add(name, [&] {
      if (rendezvous.arriveAndWait(std::chrono::seconds(10))) met.fetch_add(1);
    });
  }
  graph.run(executor);
  EXPECT_EQ(met.load(), 2);
}

TEST(JobGraph, JobsRunInsideTheExecutorsArenaEvenAfterItChanges) {
  JobGraph graph;
  std::atomic<int> concurrency{0};
  graph.add("probe", [&] { concurrency.store(tbb::this_task_arena::max_concurrency()); });
  Executor executor(1);
  graph.run(executor);
  EXPECT_EQ(concurrency.load(), 1);
  executor.setThreadCount(3);
  graph.run(executor);
  EXPECT_EQ(concurrency.load(), 3);
  Executor other(2);
  graph.run(other);
  EXPECT_EQ(concurrency.load(), 2);
}

TEST(JobGraph, RejectsCyclesAndBadIds) {
  JobGraph graph;
  std::atomic<int> calls{0};
  const auto a = graph.add("a", [&] { calls.fetch_add(1); });
  const auto b = graph.add("b", [&] { calls.fetch_add(1); });
  const auto c = graph.add("c", [&] { calls.fetch_add(1); });
  EXPECT_THROW(graph.depend(a, a), std::invalid_argument);
  graph.depend(b, a);
  graph.depend(c, b);
  EXPECT_THROW(graph.depend(a, c), std::invalid_argument);  // a -> b -> c -> a
  EXPECT_THROW(graph.depend(a, b), std::invalid_argument);  // a -> b -> a
  EXPECT_THROW(graph.depend(3, a), std::invalid_argument);
  EXPECT_THROW(graph.depend(a, 99), std::invalid_argument);
  EXPECT_THROW(graph.name(3), std::invalid_argument);
  EXPECT_THROW(graph.add("empty", std::function<void()>{}), std::invalid_argument);
  EXPECT_EQ(graph.size(), 3u);
  EXPECT_EQ(graph.name(b), "b");
  // The rejected calls left a runnable graph behind.
  Executor executor(2);
  graph.run(executor);
  EXPECT_EQ(calls.load(), 3);
}

TEST(JobGraph, MovedGraphKeepsItsJobsAndBuiltFlowGraph) {
  Executor executor(2);
  Timeline timeline(2);
  JobGraph graph;
  graph.add("first", timeline.job(0));
  graph.add("second", timeline.job(1));
  graph.depend(1, 0);
  graph.run(executor);  // builds the flow graph, which the moves carry along
  JobGraph moved(std::move(graph));
  moved.run(executor);
  JobGraph assigned;
  assigned = std::move(moved);
  assigned.run(executor);
  EXPECT_EQ(assigned.size(), 2u);
  EXPECT_EQ(assigned.name(1), "second");
  EXPECT_TRUE(timeline.before(0, 1));
  for (auto& r : timeline.runs) EXPECT_EQ(r.load(), 3);
}

TEST(JobGraph, EmptyGraphRuns) {
  Executor executor(2);
  JobGraph graph;
  EXPECT_NO_THROW(graph.run(executor));
  EXPECT_EQ(graph.size(), 0u);
}

TEST(JobGraph, ExceptionPropagatesAndTheGraphRunsCorrectlyAfterwards) {
  // first -> failing -> last, plus first -> last. When `failing` throws, `last` has already
  // heard from `first`; unless that partial count is cleared, the next run makes `last`
  // ready as soon as `first` ends, together with `failing`. On one thread two ready jobs run
  // one after the other in an order set by the order of the edges, so the graph is built
  // both ways round (`failing` added before `last`, and after): in one of them a premature
  // `last` runs before `failing`, with no timing involved. Two threads run it too.
  for (int threads : {1, 2}) {
    for (bool failingAddedFirst : {true, false}) {
      SCOPED_TRACE("threads " + std::to_string(threads) +
                   (failingAddedFirst ? ", failing added first" : ", last added first"));
      Executor executor(threads);
      Timeline timeline(3);
      std::atomic<bool> shouldThrow{true};
      JobGraph graph;
      const auto failingJob = [&] {
        if (shouldThrow.load()) throw std::runtime_error("job failed");
        timeline.job(1)();
      };
      const auto first = graph.add("first", timeline.job(0));
      JobGraph::JobId failing = 0, last = 0;
      if (failingAddedFirst) {
        failing = graph.add("failing", failingJob);
        last = graph.add("last", timeline.job(2));
      } else {
        last = graph.add("last", timeline.job(2));
        failing = graph.add("failing", failingJob);
      }
      graph.depend(failing, first);
      graph.depend(last, failing);
      graph.depend(last, first);

      try {
        graph.run(executor);
        FAIL() << "run() should have thrown";
      } catch (const std::runtime_error& error) {
        EXPECT_STREQ(error.what(), "job failed");
      }
      EXPECT_EQ(timeline.runs[0].load(), 1);
      EXPECT_EQ(timeline.runs[2].load(), 0);  // downstream of the failure: skipped

      shouldThrow.store(false);
      for (int run = 1; run <= 3; ++run) {
        graph.run(executor);
        EXPECT_TRUE(timeline.before(0, 1));  // The timeline's ids: first, failing, last.
        EXPECT_TRUE(timeline.before(1, 2)) << "run " << run;
        EXPECT_EQ(timeline.runs[1].load(), run);
        EXPECT_EQ(timeline.runs[2].load(), run);
      }
    }
  }
}

TEST(JobGraph, JobsMayUseNestedParallelLoops) {
  Executor executor(2);
  constexpr std::size_t kCount = 200'000;
  std::vector<std::uint32_t> data(kCount);
  std::iota(data.begin(), data.end(), 0u);
  const std::uint64_t expected = std::uint64_t{kCount} * (kCount - 1) / 2;
  std::vector<std::uint64_t> sums(3, 0);
  std::vector<std::uint32_t> doubled(kCount, 0);
  JobGraph graph;
  for (std::size_t j = 0; j < 3; ++j) {
    graph.add("sum" + std::to_string(j), [&, j] {
      sums[j] = reduceChunks(
          kCount, 1024, std::uint64_t{0},
          [&](std::size_t begin, std::size_t end) {
            std::uint64_t s = 0;
            for (std::size_t i = begin; i < end; ++i) s += data[i];
            return s;
          },
          [](std::uint64_t a, std::uint64_t b) { return a + b; });
    });
  }
  const auto scale = graph.add("scale", [&] {
    forEachChunk(kCount, 1000, [&](std::size_t begin, std::size_t end, std::size_t) {
      for (std::size_t i = begin; i < end; ++i) doubled[i] = 2 * data[i];
    });
  });
  graph.depend(scale, 0);
  for (int run = 0; run < 5; ++run) {
    std::fill(sums.begin(), sums.end(), 0);
    graph.run(executor);
    for (std::uint64_t s : sums) EXPECT_EQ(s, expected);
    for (std::size_t i = 0; i < kCount; i += 997) ASSERT_EQ(doubled[i], 2 * i);
  }
}

}  // namespace
