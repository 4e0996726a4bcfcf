#pragma once
// Runs `node` in sessions stopped the way Ctrl-C stops them: each of the first `stops`
// sessions finds its stop already requested, so it advances one sample, checkpoints and
// returns interrupted; the next resumes from that checkpoint (on alternating thread counts
// when `change_threads`); the last runs to the end. A stop requested before the session
// makes the interruption land on a known sample whatever the machine's load, where a stop
// from another thread races the run.

#include <gtest/gtest.h>

#include <stop_token>

#include "sweep/orchestrator/execution/engine_run_executor.hpp"
#include "sweep/orchestrator/store/store.hpp"

namespace sweep::orchestrator::testing {

inline RunOutcome stop_midway_and_resume(EngineRunExecutor& executor, Store& store,
                                         const RunNode& node, bool change_threads = false,
                                         int stops = 3) {
  double reached = 0;  // each session goes on from where the last one stopped
  for (int session = 0; session < stops; ++session) {
    std::stop_source stop;
    stop.request_stop();
    RunActivity activity;
    if (change_threads) activity.threads = 1 + session % 2;  // a thread change changes nothing
    const RunOutcome stopped = executor.execute({node, ""}, activity, stop.get_token());
    EXPECT_EQ(stopped.kind, RunOutcome::Kind::interrupted) << "session " << session;
    EXPECT_GT(activity.fraction, reached)
        << "session " << session << " went on from its checkpoint";
    reached = activity.fraction;
    EXPECT_LT(activity.fraction, 1) << "session " << session << " stopped before the end";
    EXPECT_TRUE(store.checkpoint(node.run_id));
  }
  RunActivity resumed_activity;
  return executor.execute({node, ""}, resumed_activity, {});
}

}  // namespace sweep::orchestrator::testing
