#pragma once
// Executes a run on the engine: from its checkpoint if one is stored (resume), else from the
// parent's final state (with the impulse, if any) or a fresh initial state; checkpoints to
// the store every few minutes of wall time and when `stop` is requested. A config with a
// slurry scenario runs engine::SlurryRun the same way (resume, checkpoints, threads).

#include "sweep/orchestrator/scheduler.hpp"
#include "sweep/orchestrator/store.hpp"

namespace sweep::orchestrator {

class EngineRunExecutor : public RunExecutor {
 public:
  /// `checkpoint_interval_s`: wall seconds between checkpoints of a run in flight.
  EngineRunExecutor(Store& store, double checkpoint_interval_s = 300);
  RunOutcome execute(const RunTask& task, RunActivity& activity, std::stop_token stop) override;

 private:
  Store& store_;
  double checkpoint_interval_s_;
};

}  // namespace sweep::orchestrator
