#pragma once
// Runs a study's graph: a node is ready once the run it starts from is done; runs already
// done (same run_id in the store) are never run again; a failed run blocks its dependants
// and the rest go on. Dynamic studies (bisection, refinement) add nodes as outcomes arrive.
// Ready runs start longest remaining chain first (its own cost plus its longest line of
// dependants), so that the chain that bounds the study's wall time is never left waiting.
// With fewer ready runs than slots (--jobs), a run gets several threads.
//
// The scheduler decides; a Dispatcher (dispatcher.hpp) carries runs to executors, on this
// process's threads (ThreadPoolDispatcher) or on MPI ranks (MpiDispatcher); a RunLedger
// (run_ledger.hpp) records them. One session, Scheduler::run, repeats these steps:
//   take_ready -> add_generated_runs (while workers would idle) -> share_threads -> start
//   collect -> on_finished: on_done / on_failed (-> block_dependants) / on_interrupted
// A stop request (the token handed to run()) ends dispatching; runs in flight checkpoint
// and the report says `stopped`. A store fault (StoreError) does the same but the report
// carries `store_fault` instead: the two are told apart by the command's exit code.

#include <cstddef>
#include <map>
#include <memory>
#include <stop_token>
#include <string>
#include <vector>

#include "sweep/orchestrator/execution/dispatcher.hpp"
#include "sweep/orchestrator/execution/progress_display.hpp"
#include "sweep/orchestrator/execution/run_ledger.hpp"
#include "sweep/orchestrator/graph/run_graph.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "sweep/orchestrator/studies/study.hpp"

namespace sweep::orchestrator {

struct SchedulerOptions {
  int jobs = 1;
  bool retry_failed = false;  ///< run failed (and so blocked) runs again
  /// > 0: every run gets exactly this many threads and none are taken back (an MPI worker
  /// rank's cores), so at most jobs / threads_per_run runs are in flight; 0: the jobs'
  /// threads are shared out among the ready runs.
  int threads_per_run = 0;
};

struct SchedulerReport {
  std::size_t total = 0;         ///< runs in the graph at the end (external ones excluded)
  std::size_t already_done = 0;  ///< done before this session
  std::size_t executed = 0;      ///< done in this session
  std::size_t failed = 0, blocked = 0, interrupted = 0;
  bool stopped = false;               ///< a stop was requested
  std::vector<std::string> failures;  ///< "run_id label: reason"
  /// Non-empty when the store failed (e.g. an SQLite I/O error recording a finished run):
  /// the StoreError's text, which names the database. Runs in flight were asked to stop.
  std::string store_fault;
};

class Scheduler {
 public:
  /// Runs on `options.jobs` threads of this process, recording into `store`.
  Scheduler(Study& study, RunGraph& graph, Store& store, RunExecutor& executor,
            SchedulerOptions options, ProgressDisplay* display = nullptr);
  /// Runs wherever `dispatcher` sends them (it must run `options.jobs` threads' worth at
  /// once), recording into `ledger`.
  Scheduler(Study& study, RunGraph& graph, RunLedger& ledger, Dispatcher& dispatcher,
            SchedulerOptions options, ProgressDisplay* display = nullptr);
  ~Scheduler();
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;

  /// One session: runs until nothing more can start and nothing is in flight, or until
  /// `stop` is requested (then in-flight runs checkpoint and return).
  SchedulerReport run(std::stop_token stop = {});

  /// Human label of a run: its branch and Cv.
  static std::string label(const RunNode& node);

 private:
  enum class NodeState { pending, in_flight, done, failed, blocked };

  // ---- the steps of a session ----
  void reset();
  void sync_new_nodes();  ///< brings nodes the graph gained in, their status from the ledger
  NodeState parent_state(std::size_t i) const;
  void block_dependants(std::size_t i, const std::string& reason);
  std::vector<std::size_t> take_ready() const;  ///< longest remaining chain first
  bool add_generated_runs(int free_slots);      ///< asks the study for more (bisection rounds)
  void dispatch();
  void start(std::size_t i, int threads);
  void on_finished(RunCompletion& completion);
  std::string on_done(std::size_t i, const RunOutcome& outcome, int threads);
  std::string on_failed(std::size_t i, const RunOutcome& outcome);
  std::string on_interrupted(std::size_t i);
  void drain_in_flight();  ///< after a fault: waits for the runs in flight, records nothing
  ProgressSnapshot snapshot() const;
  SchedulerReport final_report();

  Study& study_;
  RunGraph& graph_;
  std::unique_ptr<RunLedger> own_ledger_;
  std::unique_ptr<Dispatcher> own_dispatcher_;
  RunLedger& ledger_;
  Dispatcher& dispatcher_;
  SchedulerOptions options_;
  ProgressDisplay* display_;

  // ---- one session's state ----
  SchedulerReport report_;
  std::vector<NodeState> state_;
  std::vector<double> cost_;  ///< estimated agent-steps per node, for the ETA
  std::map<std::size_t, std::shared_ptr<RunActivity>> in_flight_;
  std::map<std::size_t, int> slots_;  ///< threads given to each run in flight
  double work_done_ = 0;              ///< estimated agent-steps of runs finished this session
  std::stop_source halt_;             ///< what runs in flight observe: a stop request or a fault
  std::chrono::steady_clock::time_point started_;
};

}  // namespace sweep::orchestrator
