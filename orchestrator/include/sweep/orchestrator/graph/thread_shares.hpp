#pragma once
// How the thread pool shares its threads at each dispatch, as one rule for the scheduler
// (execution/scheduler.hpp) and the dry run's simulated schedule (schedule_estimate.hpp):
// runs waiting while others hold several threads take threads back one by one, widest run
// first; the free threads are shared out among the ready runs (the first ones getting the
// remainder); with none ready, the idle threads are lent one at a time to the run in flight
// holding the fewest, so that a study's last chains do not run on one core while the others
// idle. Among equals the lowest run index comes first. A run's numbers do not depend on its
// thread count, so the rule changes only when runs end.

#include <cstddef>
#include <map>
#include <vector>

namespace sweep::orchestrator {

struct ThreadStart {
  std::size_t run;  ///< a ready run to start
  int threads;      ///< the threads it starts with
};

/// `held`: the threads each run in flight holds, by run index; taken back and lent in place.
/// `ready`: the runs that may start, in the order they should. `jobs`: threads in all.
/// `threads_per_run` > 0: every run holds exactly that many, none taken back or lent (MPI
/// worker ranks). Returns the runs to start now.
std::vector<ThreadStart> share_threads(std::map<std::size_t, int>& held,
                                       const std::vector<std::size_t>& ready, int jobs,
                                       int threads_per_run);

}  // namespace sweep::orchestrator
