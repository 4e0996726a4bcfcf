#pragma once
// The wall time of a run graph, by playing the scheduler's rules (execution/scheduler.hpp)
// on the runs' estimated times: a run is ready once the run it starts from is done; ready
// runs start longest remaining chain first, the free threads shared out among them; with
// none ready, the idle threads are lent to the runs in flight (the one with the fewest
// first), and taken back, widest run first, when runs become ready. For the dry run's
// estimate (`sweep run --dry-run`), with the engine's measured speed at each thread count.

#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

namespace sweep::orchestrator {

struct ScheduledRun {
  std::optional<std::size_t> parent;  ///< the run it starts from: an earlier index
};

/// Seconds run `i` takes if it holds `threads` threads from its start to its end. A run
/// whose threads change goes on at the new speed from where it is.
using RunSeconds = std::function<double(std::size_t i, int threads)>;

struct ScheduleOptions {
  int jobs = 1;  ///< threads (or worker slots) in all
  /// > 0: every run holds exactly this many and none are lent (MPI worker ranks); 0: the
  /// jobs' threads shared out among the ready runs, idle ones lent (the thread pool).
  int threads_per_run = 0;
};

/// Seconds from the first run's start to the last one's end.
double simulate_schedule(const std::vector<ScheduledRun>& runs, const ScheduleOptions& options,
                         const RunSeconds& seconds);

}  // namespace sweep::orchestrator
