#include "sweep/orchestrator/graph/schedule_estimate.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <stdexcept>

#include "sweep/orchestrator/graph/thread_shares.hpp"

namespace sweep::orchestrator {
namespace {

enum class Stage { pending, in_flight, done };

// One simulated session: the scheduler's dispatch (Scheduler::dispatch) on simulated time.
class ScheduleSimulation {
 public:
  ScheduleSimulation(const std::vector<ScheduledRun>& runs, const ScheduleOptions& options,
                     const RunSeconds& seconds)
      : runs_(runs),
        options_(options),
        seconds_(seconds),
        stage_(runs.size(), Stage::pending),
        left_(runs.size(), 1.0),
        chain_(runs.size(), 0.0) {
    if (options.jobs < 1) throw std::invalid_argument("simulate_schedule: jobs must be >= 1");
    // Remaining chain cost, as the scheduler ranks ready runs: a run's one-thread time plus
    // its costliest line of dependants (a child comes after its parent).
    for (std::size_t i = runs.size(); i-- > 0;) {
      chain_[i] += seconds_(i, 1);
      if (const auto parent = runs[i].parent) {
        if (*parent >= i) throw std::invalid_argument("simulate_schedule: parent after its run");
        chain_[*parent] = std::max(chain_[*parent], chain_[i]);
      }
    }
  }

  double run() {
    double now = 0;
    for (;;) {
      dispatch();
      std::size_t next = runs_.size();
      double soonest = std::numeric_limits<double>::infinity();
      for (const auto& [i, threads] : held_)
        if (left_[i] * seconds_(i, threads) < soonest)
          soonest = left_[i] * seconds_(i, threads), next = i;
      if (next == runs_.size()) return now;  // nothing in flight: all done
      std::vector<std::size_t> finished;
      for (const auto& [i, threads] : held_) {
        left_[i] -= soonest / seconds_(i, threads);
        if (i == next || left_[i] <= 1e-12) finished.push_back(i);
      }
      now += soonest;
      for (std::size_t i : finished) finish(i);
    }
  }

 private:
  std::vector<std::size_t> ready() const {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < runs_.size(); ++i)
      if (stage_[i] == Stage::pending &&
          (!runs_[i].parent || stage_[*runs_[i].parent] == Stage::done))
        out.push_back(i);
    std::stable_sort(out.begin(), out.end(),
                     [&](std::size_t a, std::size_t b) { return chain_[a] > chain_[b]; });
    return out;
  }

  void start(std::size_t i, int threads) {
    stage_[i] = Stage::in_flight;
    held_[i] = threads;
  }

  void finish(std::size_t i) {
    stage_[i] = Stage::done;
    held_.erase(i);
  }

  // The thread-sharing rule, the scheduler's own (thread_shares.hpp).
  void dispatch() {
    const std::vector<ThreadStart> starts =
        share_threads(held_, ready(), options_.jobs, options_.threads_per_run);
    for (const ThreadStart& s : starts) start(s.run, s.threads);
  }

  const std::vector<ScheduledRun>& runs_;
  const ScheduleOptions& options_;
  const RunSeconds& seconds_;
  std::vector<Stage> stage_;
  std::vector<double> left_;         ///< fraction of each run still to do
  std::map<std::size_t, int> held_;  ///< the runs in flight: the threads each holds
  std::vector<double> chain_;
};

}  // namespace

double simulate_schedule(const std::vector<ScheduledRun>& runs, const ScheduleOptions& options,
                         const RunSeconds& seconds) {
  return ScheduleSimulation(runs, options, seconds).run();
}

}  // namespace sweep::orchestrator
