#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "surge/parallel/executor.h"

namespace surge::parallel {

/// A dependency graph of jobs, built once and run many times (e.g. once per step).
///
/// A job runs only after all of its prerequisites finished; jobs with no unmet
/// prerequisites may run concurrently. Job bodies may themselves use the parallel
/// loops (forEachChunk, ...): they run inside the same executor's arena.
///
/// The underlying tbb::flow::graph is built lazily by the first run() after the
/// last add() or depend(), and then reused. Not thread-safe: one run() at a time,
/// and no add()/depend() during a run().
class JobGraph {
 public:
  /// Index of a job, in the order the jobs were added (0, 1, 2, ...).
  using JobId = std::size_t;

  /// Creates an empty graph.
  JobGraph();
  /// Destroys the jobs and the built flow graph.
  ~JobGraph();
  /// Moves the jobs (and the built flow graph, which stays valid).
  JobGraph(JobGraph&&) noexcept;
  /// Moves the jobs (and the built flow graph, which stays valid).
  JobGraph& operator=(JobGraph&&) noexcept;
  JobGraph(const JobGraph&) = delete;
  JobGraph& operator=(const JobGraph&) = delete;

  /// Adds a job and returns its id. `name` is for diagnostics only.
  /// @throws std::invalid_argument if body is empty.
  JobId add(std::string name, std::function<void()> body);

  /// Makes `job` wait for `prerequisite`. Repeating an existing dependency is a no-op.
  /// @throws std::invalid_argument if either id is unknown, or the dependency would
  ///         close a cycle (including job == prerequisite); the graph is then unchanged.
  void depend(JobId job, JobId prerequisite);

  /// Runs every job once, inside `executor`'s arena, and returns when all are done.
  /// If job bodies throw, the jobs not yet started are skipped, the ones running
  /// finish, and one of the exceptions is rethrown; the graph can be run again.
  void run(Executor& executor);

  /// Number of jobs.
  std::size_t size() const;

  /// The name given to `job` in add().
  /// @throws std::invalid_argument if job is unknown.
  const std::string& name(JobId job) const;

 private:
  struct Job {
    std::string name;
    std::function<void()> body;
    std::vector<JobId> prerequisites;
  };
  struct FlowGraph;  // the built tbb::flow::graph, kept out of this header

  void checkId(JobId job, const char* what) const;
  bool reaches(JobId from, JobId target) const;

  std::vector<Job> jobs_;
  std::unique_ptr<FlowGraph> flow_;  // null when missing or stale
};

}  // namespace surge::parallel
