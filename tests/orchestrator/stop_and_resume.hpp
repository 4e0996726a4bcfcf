#pragma once
// Runs `node` until 40% done, stops it the way Ctrl-C does (optionally changing the thread
// count on the way), checks that it checkpointed, and runs it again from the checkpoint.

#include <gtest/gtest.h>

#include <chrono>
#include <stop_token>
#include <thread>

#include "sweep/orchestrator/execution/engine_run_executor.hpp"
#include "sweep/orchestrator/store/store.hpp"

namespace sweep::orchestrator::testing {

inline RunOutcome stop_midway_and_resume(EngineRunExecutor& executor, Store& store,
                                         const RunNode& node, bool change_threads = false) {
  std::stop_source stop;
  RunActivity activity;
  std::thread stopper([&] {
    while (activity.fraction < 0.4) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (change_threads) activity.threads = 2;  // a thread change on the way changes nothing
    stop.request_stop();
  });
  const RunOutcome stopped = executor.execute({node, ""}, activity, stop.get_token());
  stopper.join();
  EXPECT_EQ(stopped.kind, RunOutcome::Kind::interrupted);
  EXPECT_TRUE(store.checkpoint(node.run_id));
  RunActivity resumed_activity;
  return executor.execute({node, ""}, resumed_activity, {});
}

}  // namespace sweep::orchestrator::testing
