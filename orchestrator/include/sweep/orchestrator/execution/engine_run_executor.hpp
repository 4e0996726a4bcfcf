#pragma once
// Executes a run on the engine: from its checkpoint if one is stored (resume), else from the
// parent's final state (with the impulse, if any) or a fresh initial state; checkpoints to
// the store every few minutes of wall time and when `stop` is requested. A config with a
// slurry scenario runs engine::SlurryRun the same way (resume, checkpoints, threads).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sweep/engine/resumable_run.hpp"
#include "sweep/orchestrator/execution/scheduler.hpp"
#include "sweep/orchestrator/store/store.hpp"

namespace sweep::orchestrator {

/// Where an executor reads a run's checkpoint and its parent's final state, and where it
/// writes checkpoints: the Store in a `sweep run` process; on an MPI worker rank, the task's
/// message and messages to rank 0 (mpi_worker.cpp).
class RunStateStore {
 public:
  virtual ~RunStateStore() = default;
  virtual std::optional<InFlightCheckpoint> checkpoint(const std::string& run_id) = 0;
  virtual std::optional<engine::ParticleState> final_state(const std::string& run_id) = 0;
  virtual void save_checkpoint(const std::string& run_id, const std::vector<std::uint8_t>& blob,
                               double sim_time_s, double wall_s) = 0;
  /// Frame `index` of a run that asks for frames (run.frame_interval).
  virtual void save_frame(const std::string& run_id, std::int64_t index,
                          const engine::ParticleState& state) = 0;
  /// Called once a run has finished, before its outcome is returned (a worker rank sends
  /// the finished run's checkpoint, from which rank 0 takes its results).
  virtual void finished(const std::string& /*run_id*/, const engine::ResumableRun& /*run*/) {}
};

class EngineRunExecutor : public RunExecutor {
 public:
  /// `checkpoint_interval_s`: wall seconds between checkpoints of a run in flight.
  EngineRunExecutor(Store& store, double checkpoint_interval_s = 300);
  EngineRunExecutor(RunStateStore& states, double checkpoint_interval_s);
  ~EngineRunExecutor() override;
  RunOutcome execute(const RunTask& task, RunActivity& activity, std::stop_token stop) override;

 private:
  std::unique_ptr<RunStateStore> own_states_;
  RunStateStore& states_;
  double checkpoint_interval_s_;
};

/// The results of a finished run of `config`, from the checkpoint it wrote after its last
/// step (bit-identical to what the run's own result() gave). Throws on a blob that is not
/// a finished run of that config.
AnyRunResult result_from_checkpoint(const RunConfig& config,
                                    const std::vector<std::uint8_t>& checkpoint);

}  // namespace sweep::orchestrator
