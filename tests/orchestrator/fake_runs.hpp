#pragma once
// Synthetic run results and a test-double executor: the scheduler and the store are tested
// without the engine, fast and with known outcomes.

#include <chrono>
#include <functional>
#include <mutex>
#include <set>
#include <thread>

#include "sweep/engine/circular_arena.hpp"
#include "sweep/orchestrator/execution/scheduler.hpp"

namespace sweep::orchestrator::testing {

/// A finished run's result with `samples` samples, the given Vavg and sense, and a small
/// final state.
inline engine::RunResult fake_result(double Vavg, int sense = 1, int samples = 5) {
  engine::RunResult r;
  r.Vavg = Vavg;
  r.Vavg_err = 0.01;
  r.G = 0.6;
  r.speed = 0.8;
  r.rotation_sense = sense;
  r.phase = Vavg >= 0.2 ? engine::Phase::rotary : engine::Phase::thermal_like;
  r.converged = true;
  r.steady_time = 3;
  r.measure_start = 3;
  r.measure_end = 5;
  r.steps = 1000;
  for (int i = 0; i < samples; ++i) r.series.push_back({0.5 * i, Vavg, 0, Vavg, 0.8, 0.1});
  r.profile.r_over_R = {0.25, 0.75};
  r.profile.vr = {0, 0};
  r.profile.vtheta = {0.1, 0.2};
  r.profile.speed = {0.5, 0.6};
  r.profile.density = {1, 1};
  r.profile.panic = {0.5, 0.4};
  r.hist_vr.lo = r.hist_vtheta.lo = -1;
  r.hist_vr.hi = r.hist_vtheta.hi = 1;
  r.hist_vr.density = r.hist_vtheta.density = {0.25, 0.75};
  r.msd.lag = {0.5, 1};
  r.msd.msd = {0.01, 0.02};
  r.final_state.r = {{0, 0}, {1, 0}};
  r.final_state.v = {{0, 0}, {0, 0}};
  r.final_state.a = {{0, 0}, {0, 0}};
  r.final_state.n_agents = 1;
  return r;
}

/// Executes nothing: checks that each run's parent finished first, sleeps a little, and
/// answers with `outcome(node)`.
class FakeExecutor : public RunExecutor {
 public:
  using Outcome = std::function<RunOutcome(const RunNode&)>;
  explicit FakeExecutor(Outcome outcome, std::chrono::microseconds sleep = {})
      : outcome_(std::move(outcome)), sleep_(sleep) {}

  RunOutcome execute(const RunTask& task, RunActivity& activity, std::stop_token) override {
    {
      std::lock_guard lock(mutex_);
      if (!task.parent_run_id.empty() && !finished_.count(task.parent_run_id))
        order_violations_.push_back(task.node.run_id);
      ++running_;
      max_running_ = std::max(max_running_, running_);
      started_.push_back(task.node.run_id);
      threads_seen_.push_back(activity.threads.load());
    }
    if (sleep_.count() > 0) std::this_thread::sleep_for(sleep_);
    RunOutcome outcome = outcome_(task.node);
    std::lock_guard lock(mutex_);
    --running_;
    if (outcome.kind == RunOutcome::Kind::done) finished_.insert(task.node.run_id);
    return outcome;
  }

  std::vector<std::string> started() const {
    std::lock_guard lock(mutex_);
    return started_;
  }
  std::vector<std::string> order_violations() const {
    std::lock_guard lock(mutex_);
    return order_violations_;
  }
  std::vector<int> threads_seen() const {
    std::lock_guard lock(mutex_);
    return threads_seen_;
  }
  int max_running() const {
    std::lock_guard lock(mutex_);
    return max_running_;
  }
  /// Runs finished earlier (in another session) count as finished here.
  void already_finished(const std::string& run_id) {
    std::lock_guard lock(mutex_);
    finished_.insert(run_id);
  }

 private:
  Outcome outcome_;
  std::chrono::microseconds sleep_;
  mutable std::mutex mutex_;
  std::set<std::string> finished_;
  std::vector<std::string> started_, order_violations_;
  std::vector<int> threads_seen_;
  int running_ = 0, max_running_ = 0;
};

inline RunOutcome done_with(double Vavg, int sense = 1) {
  RunOutcome o;
  o.kind = RunOutcome::Kind::done;
  o.result = fake_result(Vavg, sense);
  o.wall_s = 0.01;
  return o;
}

}  // namespace sweep::orchestrator::testing
