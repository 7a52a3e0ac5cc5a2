#include "surge/parallel/job_graph.h"

#include <oneapi/tbb/flow_graph.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "surge/parallel/tsan_sync.h"

namespace surge::parallel {

/// The jobs as a tbb::flow::graph: one continue_node per job, an edge per
/// dependency. A continue_node fires once it has heard from all its predecessors.
struct JobGraph::FlowGraph {
  using Node = tbb::flow::continue_node<tbb::flow::continue_msg>;

  // The graph must outlive its nodes, so it is declared (and constructed) first.
  tbb::flow::graph graph;
  std::vector<std::unique_ptr<Node>> nodes;
  std::vector<Node*> roots;  // jobs without prerequisites: the run starts them
  // The arena the graph attached to when it was constructed; it runs its tasks
  // there, so a graph from another (or a re-initialised) arena must be rebuilt.
  std::uint64_t arenaId;
  // ThreadSanitizer edges (tsan_sync.h): run() releases `start`, each job releases its
  // own token when done and acquires its prerequisites' tokens (or `start`) first.
  char start = 0;
  std::unique_ptr<char[]> done;

  FlowGraph(const std::vector<Job>& jobs, std::uint64_t arena)
      : arenaId(arena), done(std::make_unique<char[]>(jobs.size() + 1)) {
    nodes.reserve(jobs.size());
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      const Job& job = jobs[j];
      // Pointers to the body and prerequisites, not copies: jobs_ does not change
      // while this graph is alive (add() and depend() discard it first).
      const std::function<void()>* body = &job.body;
      const std::vector<JobId>* prerequisites = &job.prerequisites;
      char* tokens = done.get();
      char* startToken = &start;
      nodes.push_back(
          std::make_unique<Node>(graph, [body, prerequisites, tokens, startToken, j](const tbb::flow::continue_msg&) {
            tsanAcquire(startToken);
            for (const JobId p : *prerequisites) tsanAcquire(&tokens[p]);
            (*body)();
            tsanRelease(&tokens[j]);
            return tbb::flow::continue_msg{};
          }));
      if (job.prerequisites.empty()) roots.push_back(nodes.back().get());
    }
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      for (const JobId prerequisite : jobs[j].prerequisites) {
        tbb::flow::make_edge(*nodes[prerequisite], *nodes[j]);
      }
    }
  }
};

JobGraph::JobGraph() = default;
JobGraph::~JobGraph() = default;
JobGraph::JobGraph(JobGraph&&) noexcept = default;
JobGraph& JobGraph::operator=(JobGraph&&) noexcept = default;

JobGraph::JobId JobGraph::add(std::string name, std::function<void()> body) {
  if (!body) throw std::invalid_argument("JobGraph::add: job '" + name + "' has an empty body");
  flow_.reset();
  jobs_.push_back(Job{std::move(name), std::move(body), {}});
  return jobs_.size() - 1;
}

void JobGraph::depend(JobId job, JobId prerequisite) {
  checkId(job, "JobGraph::depend: job");
  checkId(prerequisite, "JobGraph::depend: prerequisite");
  std::vector<JobId>& prerequisites = jobs_[job].prerequisites;
  if (std::find(prerequisites.begin(), prerequisites.end(), prerequisite) != prerequisites.end()) return;
  // The new edge prerequisite -> job closes a cycle iff job already (transitively)
  // comes before prerequisite. Checking here means a built graph is always acyclic.
  if (job == prerequisite || reaches(prerequisite, job)) {
    throw std::invalid_argument("JobGraph::depend: '" + jobs_[job].name + "' after '" + jobs_[prerequisite].name +
                                "' would make a cycle");
  }
  flow_.reset();
  prerequisites.push_back(prerequisite);
}

void JobGraph::run(Executor& executor) {
  executor.run([&] {
    // Built inside the arena: a flow graph attaches to the arena it is created in.
    if (!flow_ || flow_->arenaId != executor.arenaId()) {
      flow_.reset();
      flow_ = std::make_unique<FlowGraph>(jobs_, executor.arenaId());
    }
    tsanRelease(&flow_->start);
    for (FlowGraph::Node* root : flow_->roots) root->try_put(tbb::flow::continue_msg{});
    try {
      flow_->graph.wait_for_all();  // rethrows a job's exception once all tasks ended
      for (std::size_t j = 0; j < jobs_.size(); ++j) tsanAcquire(&flow_->done[j]);
      // A job's last touch of the graph is TBB's release of its wait count, after the
      // job's own token; wait_for_all acquires it inside the uninstrumented library.
      tsanAcquireRange(&flow_->graph, sizeof(flow_->graph));
    } catch (...) {
      tsanAcquireRange(&flow_->graph, sizeof(flow_->graph));
      // Jobs downstream of the failure were skipped, leaving continue_nodes
      // with partial predecessor counts; reset() zeroes them for the next run.
      flow_->graph.reset();
      throw;
    }
  });
}

std::size_t JobGraph::size() const { return jobs_.size(); }

const std::string& JobGraph::name(JobId job) const {
  checkId(job, "JobGraph::name");
  return jobs_[job].name;
}

void JobGraph::checkId(JobId job, const char* what) const {
  if (job >= jobs_.size()) {
    throw std::invalid_argument(std::string(what) + ": unknown id " + std::to_string(job) + " (graph has " +
                                std::to_string(jobs_.size()) + " jobs)");
  }
}

/// True if `target` is `from` or one of its transitive prerequisites.
bool JobGraph::reaches(JobId from, JobId target) const {
  std::vector<bool> visited(jobs_.size(), false);
  std::vector<JobId> pending{from};
  while (!pending.empty()) {
    const JobId current = pending.back();
    pending.pop_back();
    if (current == target) return true;
    if (visited[current]) continue;
    visited[current] = true;
    for (const JobId next : jobs_[current].prerequisites) pending.push_back(next);
  }
  return false;
}

}  // namespace surge::parallel
