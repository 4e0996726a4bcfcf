// The dry run's simulated schedule against wall times worked out by hand, with a known cost
// model: run i does work[i] seconds' worth on one thread, and k threads go speedup[k] times
// as fast (1.6x on two, not a perfect 2x).

#include "sweep/orchestrator/graph/schedule_estimate.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace sweep::orchestrator {
namespace {

struct CostModel {
  std::vector<double> work;
  std::vector<double> speedup{0, 1, 1.6, 2.1};  ///< by threads held
  RunSeconds seconds() const {
    return [this](std::size_t i, int threads) { return work.at(i) / speedup.at(threads); };
  }
};

std::vector<ScheduledRun> chain(std::size_t length) {
  std::vector<ScheduledRun> runs(length);
  for (std::size_t i = 1; i < length; ++i) runs[i].parent = i - 1;
  return runs;
}

TEST(ScheduleEstimate, OneLongChainOnTwoWorkersTakesTheTwoThreadTime) {
  const CostModel model{.work = {10, 20, 30}};
  // Each run of the chain starts alone and holds both threads: 60 s / 1.6.
  EXPECT_DOUBLE_EQ(simulate_schedule(chain(3), {.jobs = 2}, model.seconds()), 60 / 1.6);
  // One worker, or one thread per run (MPI ranks): the one-thread time.
  EXPECT_DOUBLE_EQ(simulate_schedule(chain(3), {.jobs = 1}, model.seconds()), 60);
  EXPECT_DOUBLE_EQ(simulate_schedule(chain(3), {.jobs = 2, .threads_per_run = 1}, model.seconds()),
                   60);
}

TEST(ScheduleEstimate, TheLastChainGetsTheIdleThreadWhenTheOtherEnds) {
  // Two chains at once: 0 -> 1 (8 + 4 s) and 2 (2 s). Both start on one thread; at 2 s run 2
  // ends and run 0, 6 s of work left, is lent the idle thread: 6 / 1.6 = 3.75 s more; then
  // run 1 starts alone on both: 4 / 1.6 = 2.5 s.
  const CostModel model{.work = {8, 4, 2}};
  std::vector<ScheduledRun> runs(3);
  runs[1].parent = 0;
  EXPECT_NEAR(simulate_schedule(runs, {.jobs = 2}, model.seconds()), 2 + 3.75 + 2.5, 1e-9);
  // Without lending (one thread per run), run 0 goes on alone on its one thread.
  EXPECT_DOUBLE_EQ(simulate_schedule(runs, {.jobs = 2, .threads_per_run = 1}, model.seconds()), 12);
  // Independent runs as many as workers: one thread each, the longest decides.
  const CostModel pair{.work = {5, 3}};
  EXPECT_DOUBLE_EQ(simulate_schedule(std::vector<ScheduledRun>(2), {.jobs = 2}, pair.seconds()),
                   3 + 2 / 1.6);
}

TEST(ScheduleEstimate, LentThreadsAreTakenBackWhenRunsBecomeReady) {
  // Three threads: runs 0 (long, 21 s) and 1 (1 s) are ready; the longest chain first gets
  // the remainder: 0 on two threads, 1 on one. At 1 s run 1 ends (0 has done 1.6 s) and its
  // two children become ready with one thread free: one is taken back from run 0, and each
  // child runs 2 s on one thread (0 goes on at 1x). At 3 s both end: 0 has 21 - 1.6 - 2 =
  // 17.4 s left and is lent the two idle threads: 17.4 / 2.1 s more.
  const CostModel model{.work = {21, 1, 2, 2}};
  std::vector<ScheduledRun> runs(4);
  runs[2].parent = 1;
  runs[3].parent = 1;
  EXPECT_NEAR(simulate_schedule(runs, {.jobs = 3}, model.seconds()), 3 + 17.4 / 2.1, 1e-9);
}

TEST(ScheduleEstimate, ReadyRunsStartLongestRemainingChainFirst) {
  // Two slots of one thread, three runs of 2 s ready, the last one with a 4 s child: run 2
  // (its chain 6 s) starts first, with run 0; at 2 s its child and run 1 start: 6 s in all.
  // Taken in index order, runs 0 and 1 would go first and the chain end at 8 s.
  const CostModel model{.work = {2, 2, 2, 4}};
  std::vector<ScheduledRun> runs(4);
  runs[3].parent = 2;
  EXPECT_DOUBLE_EQ(simulate_schedule(runs, {.jobs = 2, .threads_per_run = 1}, model.seconds()), 6);
  EXPECT_DOUBLE_EQ(simulate_schedule(runs, {.jobs = 1}, model.seconds()), 10);
}

TEST(ScheduleEstimate, NothingToRunTakesNoTime) {
  const CostModel model;
  EXPECT_DOUBLE_EQ(simulate_schedule({}, {.jobs = 2}, model.seconds()), 0);
}

}  // namespace
}  // namespace sweep::orchestrator
