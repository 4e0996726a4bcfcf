// The thread-sharing rule the scheduler and the dry run both apply, against holdings worked
// out by hand.

#include "sweep/orchestrator/graph/thread_shares.hpp"

#include <gtest/gtest.h>

#include <map>
#include <vector>

namespace sweep::orchestrator {
namespace {

using Held = std::map<std::size_t, int>;

std::vector<std::pair<std::size_t, int>> pairs(const std::vector<ThreadStart>& starts) {
  std::vector<std::pair<std::size_t, int>> out;
  for (const ThreadStart& s : starts) out.emplace_back(s.run, s.threads);
  return out;
}

TEST(ThreadShares, FreeThreadsAreSharedOutTheFirstReadyRunsGettingTheRemainder) {
  Held held;
  // 5 threads, 2 ready runs: 3 + 2, in the order given.
  EXPECT_EQ(pairs(share_threads(held, {7, 4}, 5, 0)),
            (std::vector<std::pair<std::size_t, int>>{{7, 3}, {4, 2}}));
  // More ready runs than threads: one each, the rest wait.
  EXPECT_EQ(pairs(share_threads(held, {7, 4, 9}, 2, 0)),
            (std::vector<std::pair<std::size_t, int>>{{7, 1}, {4, 1}}));
}

TEST(ThreadShares, WaitingRunsTakeThreadsBackWidestFirst) {
  // 6 threads all held (4 + 2); three runs ready: take back from run 1 (4 -> 3 -> 2), then the
  // two runs tie at 2 and the lower index gives the third (run 1: 2 -> 1).
  Held held{{1, 4}, {3, 2}};
  const auto starts = pairs(share_threads(held, {5, 6, 8}, 6, 0));
  EXPECT_EQ(held, (Held{{1, 1}, {3, 2}}));
  EXPECT_EQ(starts, (std::vector<std::pair<std::size_t, int>>{{5, 1}, {6, 1}, {8, 1}}));
}

TEST(ThreadShares, IdleThreadsAreLentToTheNarrowestRunInFlight) {
  // 5 threads, 1 + 2 held, nothing ready: run 3 (1) gets one, then both hold 2 and the lower
  // index (run 2) gets the last.
  Held held{{2, 2}, {3, 1}};
  EXPECT_TRUE(share_threads(held, {}, 5, 0).empty());
  EXPECT_EQ(held, (Held{{2, 3}, {3, 2}}));
  // Nothing in flight and nothing ready: nothing to lend to.
  Held none;
  EXPECT_TRUE(share_threads(none, {}, 4, 0).empty());
  EXPECT_TRUE(none.empty());
}

TEST(ThreadShares, FixedThreadsPerRunStartWholeRunsOnlyAndLendNothing) {
  // 7 threads, 2 held by run 0, 2 per run: two more runs fit (4 of the 5 free), none lent.
  Held held{{0, 2}};
  EXPECT_EQ(pairs(share_threads(held, {3, 4, 5}, 7, 2)),
            (std::vector<std::pair<std::size_t, int>>{{3, 2}, {4, 2}}));
  EXPECT_EQ(held, (Held{{0, 2}}));
  EXPECT_TRUE(share_threads(held, {}, 7, 2).empty());
  EXPECT_EQ(held, (Held{{0, 2}}));
}

}  // namespace
}  // namespace sweep::orchestrator
