#pragma once
// Runs a study's graph on a pool of worker threads: a node is ready once the run it starts
// from is done; runs already done (same run_id in the store) are never run again; a failed
// run blocks its dependants and the rest go on. Dynamic studies (bisection) add nodes as
// outcomes arrive. With fewer ready runs than workers, a run gets several threads.

#include <atomic>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "sweep/engine/run_protocol.hpp"
#include "sweep/engine/slurry.hpp"
#include "sweep/orchestrator/progress_display.hpp"
#include "sweep/orchestrator/run_graph.hpp"
#include "sweep/orchestrator/run_result.hpp"
#include "sweep/orchestrator/store.hpp"
#include "sweep/orchestrator/study.hpp"

namespace sweep::orchestrator {

/// A run handed to a worker: a copy (the graph may grow meanwhile).
struct RunTask {
  RunNode node;
  std::string parent_run_id;  ///< "" when it starts fresh
};

/// Shared between a running run's worker and the scheduler.
struct RunActivity {
  std::atomic<int> threads{1};      ///< threads the run may use; the scheduler may lower it
  std::atomic<double> fraction{0};  ///< rough fraction done
  std::atomic<double> sim_time_s{0};
};

struct RunOutcome {
  enum class Kind { done, failed, interrupted };
  Kind kind = Kind::failed;
  AnyRunResult result;  ///< when done: a crowd's, a drum's or an incline dam's results
  std::string error;    ///< when failed
  double wall_s = 0;    ///< wall time of the run, earlier sessions included
  int threads = 0;      ///< most threads the engine used (it uses at most one per 1000 particles)
};

/// Executes one run. Never throws: failures are outcomes. Returns `interrupted` (after
/// checkpointing) once stop_requested() is true.
class RunExecutor {
 public:
  virtual ~RunExecutor() = default;
  virtual RunOutcome execute(const RunTask& task, RunActivity& activity) = 0;
};

struct SchedulerOptions {
  int jobs = 1;
  bool retry_failed = false;  ///< run failed (and so blocked) runs again
};

struct SchedulerReport {
  std::size_t total = 0;         ///< runs in the graph at the end (external ones excluded)
  std::size_t already_done = 0;  ///< done before this session
  std::size_t executed = 0;      ///< done in this session
  std::size_t failed = 0, blocked = 0, interrupted = 0;
  bool stopped = false;               ///< a stop was requested
  std::vector<std::string> failures;  ///< "run_id label: reason"
};

class Scheduler {
 public:
  Scheduler(Study& study, RunGraph& graph, Store& store, RunExecutor& executor,
            SchedulerOptions options, ProgressDisplay* display = nullptr);
  SchedulerReport run();

  /// Human label of a run: its branch and Cv.
  static std::string label(const RunNode& node);

 private:
  Study& study_;
  RunGraph& graph_;
  Store& store_;
  RunExecutor& executor_;
  SchedulerOptions options_;
  ProgressDisplay* display_;
};

}  // namespace sweep::orchestrator
