#pragma once
// `sweep run` on MPI ranks: rank 0 expands and schedules the study exactly as with the thread
// pool and is the only process that opens the database; ranks 1..K-1 are workers, one run
// at a time each, with --threads-per-run threads (ARCHITECTURE.md, "Dispatch").
//
// MpiDispatcher is the Dispatcher of rank 0: submit() sends a run's task (its canonical
// config, parent run id and impulse, and the checkpoint to resume from or the parent's
// final state) to an idle worker; collect() receives the workers' checkpoints (stored at
// once), progress and outcomes. A finished run comes back as its last checkpoint, from which
// rank 0 takes the results, series and final state (result_from_checkpoint), so they are
// the engine's own bits. The worker checks that the config it received hashes to the run's
// id (a rank built from other sources fails its runs instead of writing other numbers).

#include <chrono>
#include <cstddef>
#include <iosfwd>
#include <map>
#include <memory>
#include <stop_token>
#include <string>
#include <vector>

#include "sweep/orchestrator/commands/run_command.hpp"
#include "sweep/orchestrator/execution/dispatcher.hpp"
#include "sweep/orchestrator/store/store.hpp"

namespace sweep::orchestrator {

/// True when this process was started by an MPI launcher (mpirun, srun with PMI/PMIx): the
/// environment names a world size. Does not need MPI to be built in.
bool launched_by_mpi();

/// `sweep run` under an MPI launcher: rank 0 runs the study (run_study) on the other
/// ranks, which serve as workers until rank 0 is done; every rank returns its exit code
/// (workers 0). Built without MPI, it says how to get it and returns 2.
int run_study_under_mpi(RunStudyOptions options, std::ostream& out, std::ostream& err,
                        bool terminal);

/// What rank 0 measured over a session, for the benchmark line it prints at the end.
struct MpiDispatchStats {
  int workers = 0;
  std::size_t runs = 0;         ///< outcomes received (done, failed or interrupted)
  double round_trip_s = 0;      ///< summed over runs: submit() to the outcome handed over
  double worker_busy_s = 0;     ///< summed over runs: the workers' time inside the executor
  double session_wall_s = 0;    ///< the dispatcher's lifetime
  std::size_t checkpoints = 0;  ///< streamed checkpoints stored
};

class MpiDispatcher : public Dispatcher {
 public:
  /// Workers are ranks 1..size-1 of MPI_COMM_WORLD; each runs `threads_per_run` threads.
  /// A worker's report that it got a stop signal requests stop on `study_stop`.
  MpiDispatcher(Store& store, double checkpoint_interval_s, std::stop_source study_stop,
                MpiDispatchStats* stats = nullptr);
  ~MpiDispatcher() override;
  MpiDispatcher(const MpiDispatcher&) = delete;
  MpiDispatcher& operator=(const MpiDispatcher&) = delete;

  void submit(std::size_t index, RunTask task, std::shared_ptr<RunActivity> activity,
              std::stop_token stop) override;
  std::vector<RunCompletion> collect(std::chrono::milliseconds timeout) override;

 private:
  struct InFlight {
    std::size_t index = 0;
    RunNode node;
    std::shared_ptr<RunActivity> activity;
    std::stop_token stop;
    bool stop_sent = false;
    int threads_sent = 0;
    std::chrono::steady_clock::time_point submitted;
  };
  void forward_requests();  ///< stop requests and thread changes to the ranks
  void receive(std::vector<RunCompletion>& finished);

  Store& store_;
  double checkpoint_interval_s_;
  std::stop_source study_stop_;
  MpiDispatchStats* stats_;
  std::chrono::steady_clock::time_point created_;
  std::vector<int> idle_;             ///< worker ranks without a run
  std::map<int, InFlight> running_;   ///< by rank
  std::vector<RunCompletion> local_;  ///< runs that failed before reaching a rank
  std::string store_fault_;           ///< set after a checkpoint could not be stored
  bool store_fault_thrown_ = false;
};

}  // namespace sweep::orchestrator
