#pragma once
// Where runs execute. The scheduler decides which run starts and with how many threads; a
// Dispatcher only carries a run to something that executes it and brings the outcome back.
//
// The seam: ThreadPoolDispatcher (below) executes runs on this process's threads;
// MpiDispatcher (mpi_dispatcher.hpp) sends each run to an MPI worker rank. Both implement
// the same calls:
//   - submit(): start the task (RunTask holds everything a run needs; the checkpoint and the
//     parent's final state are in the store: the MPI dispatcher reads them on rank 0 and
//     sends them with the task);
//   - collect(): receive finished runs' outcomes, waiting at most `timeout`;
//   - the shared RunActivity and the stop token, which a thread pool shares by memory, are
//     messages for the MPI dispatcher: thread-count changes and stop requests go to the
//     rank, progress (fraction, simulated time) comes back; collect() applies them.
// The scheduler never touches a worker directly, so nothing else changes.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include "sweep/orchestrator/graph/run_graph.hpp"
#include "sweep/orchestrator/graph/run_result.hpp"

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
  /// failed: the physics (a blow-up, an agent out of the arena, a run that cannot start);
  /// store_fault: the store failed under the run (a StoreError: disk full, a read-only or
  /// vanished file), which is not the run's fault: it stays pending with its last
  /// checkpoint and the session stops; blocked: what it starts from cannot be used (a
  /// parent's final state that is damaged).
  enum class Kind { done, failed, interrupted, store_fault, blocked };
  Kind kind = Kind::failed;
  AnyRunResult result;  ///< when done: a crowd's, a drum's or an incline dam's results
  std::string error;    ///< when failed, store_fault or blocked: why
  double wall_s = 0;    ///< wall time of the run, earlier sessions included
  int threads = 0;      ///< most threads the engine used (it uses at most one per 1000 particles)
};

/// Executes one run. Never throws: failures are outcomes. Returns `interrupted` (after
/// checkpointing) once `stop` is requested.
class RunExecutor {
 public:
  virtual ~RunExecutor() = default;
  virtual RunOutcome execute(const RunTask& task, RunActivity& activity, std::stop_token stop) = 0;
};

/// A finished run, named by its index in the run graph.
struct RunCompletion {
  std::size_t index;
  RunOutcome outcome;
};

/// Carries runs to their executors and their outcomes back (see the top of this file).
/// Called from the scheduler's thread only. It runs whatever it is given at once: the
/// scheduler never submits more threads' worth of runs than SchedulerOptions::jobs.
class Dispatcher {
 public:
  virtual ~Dispatcher() = default;
  /// Starts `task` (graph node `index`) and returns at once. `activity` is shared with the
  /// scheduler until the run's completion is collected; `stop` asks the run to checkpoint
  /// and return `interrupted`.
  virtual void submit(std::size_t index, RunTask task, std::shared_ptr<RunActivity> activity,
                      std::stop_token stop) = 0;
  /// The runs finished since the last call; waits up to `timeout` for the first one.
  virtual std::vector<RunCompletion> collect(std::chrono::milliseconds timeout) = 0;
};

/// Fixed threads that take runs from a queue; a run with t threads holds one of them and
/// lets the engine start t - 1 more, so `workers` (= jobs) pool threads always suffice.
class ThreadPoolDispatcher : public Dispatcher {
 public:
  ThreadPoolDispatcher(int workers, RunExecutor& executor);
  ~ThreadPoolDispatcher() override;
  ThreadPoolDispatcher(const ThreadPoolDispatcher&) = delete;
  ThreadPoolDispatcher& operator=(const ThreadPoolDispatcher&) = delete;

  void submit(std::size_t index, RunTask task, std::shared_ptr<RunActivity> activity,
              std::stop_token stop) override;
  std::vector<RunCompletion> collect(std::chrono::milliseconds timeout) override;

 private:
  struct Job {
    std::size_t index;
    RunTask task;
    std::shared_ptr<RunActivity> activity;
    std::stop_token stop;
  };
  void work();

  RunExecutor& executor_;
  std::mutex mutex_;
  std::condition_variable work_ready_, finished_ready_;
  std::deque<Job> queue_;
  std::vector<RunCompletion> finished_;
  bool closing_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace sweep::orchestrator
