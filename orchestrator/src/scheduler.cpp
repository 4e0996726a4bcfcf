#include "sweep/orchestrator/scheduler.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "sweep/orchestrator/cost_estimate.hpp"
#include "sweep/orchestrator/stop_signal.hpp"

namespace sweep::orchestrator {
namespace {

using clock = std::chrono::steady_clock;

enum class NodeState { pending, in_flight, done, failed, blocked };

struct Completion {
  std::size_t index;
  RunOutcome outcome;
};

// Fixed threads that take runs from a queue; a run with t threads holds one of them and
// lets the engine start t - 1 more, so `jobs` pool threads always suffice.
class WorkerPool {
 public:
  WorkerPool(int workers, RunExecutor& executor) : executor_(executor) {
    for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { work(); });
  }
  ~WorkerPool() {
    {
      std::lock_guard lock(mutex_);
      closing_ = true;
    }
    work_ready_.notify_all();
    for (std::thread& t : threads_) t.join();
  }
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  void submit(std::size_t index, RunTask task, std::shared_ptr<RunActivity> activity) {
    {
      std::lock_guard lock(mutex_);
      queue_.push_back(Job{index, std::move(task), std::move(activity)});
    }
    work_ready_.notify_one();
  }

  std::vector<Completion> wait(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    finished_ready_.wait_for(lock, timeout, [&] { return !finished_.empty(); });
    std::vector<Completion> out;
    out.swap(finished_);
    return out;
  }

 private:
  struct Job {
    std::size_t index;
    RunTask task;
    std::shared_ptr<RunActivity> activity;
  };

  void work() {
    for (;;) {
      Job job;
      {
        std::unique_lock lock(mutex_);
        work_ready_.wait(lock, [&] { return closing_ || !queue_.empty(); });
        if (queue_.empty()) return;
        job = std::move(queue_.front());
        queue_.pop_front();
      }
      RunOutcome outcome;
      try {
        outcome = executor_.execute(job.task, *job.activity);
      } catch (const std::exception& error) {  // executors should not throw; be safe anyway
        outcome.kind = RunOutcome::Kind::failed;
        outcome.error = error.what();
      }
      {
        std::lock_guard lock(mutex_);
        finished_.push_back(Completion{job.index, std::move(outcome)});
      }
      finished_ready_.notify_one();
    }
  }

  RunExecutor& executor_;
  std::mutex mutex_;
  std::condition_variable work_ready_, finished_ready_;
  std::deque<Job> queue_;
  std::vector<Completion> finished_;
  bool closing_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace

std::string Scheduler::label(const RunNode& node) {
  std::string text = node.run_id.substr(0, 8) + " " + node.branch;
  if (!node.point.empty()) text += " " + node.point;
  return text;
}

Scheduler::Scheduler(Study& study, RunGraph& graph, Store& store, RunExecutor& executor,
                     SchedulerOptions options, ProgressDisplay* display)
    : study_(study),
      graph_(graph),
      store_(store),
      executor_(executor),
      options_(options),
      display_(display) {
  if (options_.jobs < 1) options_.jobs = 1;
}

SchedulerReport Scheduler::run() {
  SchedulerReport report;
  const StudyDefinition& def = study_.definition();
  const auto started = clock::now();
  std::vector<NodeState> state;
  std::vector<double> cost;  // estimated agent-steps per node, for the ETA
  std::map<std::size_t, std::shared_ptr<RunActivity>> in_flight;
  std::map<std::size_t, int> slots;
  int used_slots = 0;
  double work_done = 0;  // estimated agent-steps of runs finished this session
  std::exception_ptr fatal;
  bool stopping = false;

  const auto parent_state = [&](std::size_t i) {
    const auto& parent = graph_.node(i).parent;
    return parent ? state[*parent] : NodeState::done;
  };

  // Blocks `i` and, transitively, its dependants that are still waiting.
  const auto block = [&](std::size_t i, const std::string& reason) {
    std::vector<std::size_t> stack = {i};
    while (!stack.empty()) {
      const std::size_t n = stack.back();
      stack.pop_back();
      if (state[n] != NodeState::pending) continue;
      state[n] = NodeState::blocked;
      store_.set_status(graph_.node(n).run_id, RunStatus::blocked, reason);
      study_.on_run_failed(graph_, n);
      for (std::size_t child : graph_.children(n)) stack.push_back(child);
    }
  };

  // Brings nodes [state.size(), graph.size()) in: their status from the store.
  const auto sync = [&] {
    for (std::size_t i = state.size(); i < graph_.size(); ++i) {
      const RunNode& node = graph_.node(i);
      state.push_back(NodeState::pending);
      cost.push_back(node.external ? 0 : run_cost(node.config).expected_particle_steps());
      if (node.external) {
        // Done in another study (checked at expansion): its outcome still matters here.
        state[i] = NodeState::done;
        if (std::optional<RunSummary> summary = store_.summary(node.run_id))
          study_.on_run_done(graph_, i, *summary);
        continue;
      }
      const std::optional<RunStatus> stored = store_.status(node.run_id);
      if (stored == RunStatus::done) {
        if (std::optional<RunSummary> summary = store_.summary(node.run_id)) {
          state[i] = NodeState::done;
          ++report.already_done;
          study_.on_run_done(graph_, i, *summary);
          continue;
        }
      }
      const NodeState parent = parent_state(i);
      if (parent == NodeState::failed || parent == NodeState::blocked) {
        block(i, "starts from run " + graph_.node(*node.parent).run_id + ", which did not finish");
      } else if (stored == RunStatus::failed && !options_.retry_failed) {
        state[i] = NodeState::failed;
        report.failures.push_back(label(node) +
                                  ": failed in an earlier session (--retry-failed "
                                  "runs it again)");
        study_.on_run_failed(graph_, i);
      } else if (stored && stored != RunStatus::pending) {
        store_.set_status(node.run_id, RunStatus::pending);  // e.g. in flight at a crash
      }
    }
  };

  const auto snapshot = [&] {
    ProgressSnapshot s;
    double remaining = 0, progressed = work_done;
    for (std::size_t i = 0; i < state.size(); ++i) {
      if (graph_.node(i).external) continue;
      ++s.total;
      switch (state[i]) {
        case NodeState::done:
          ++s.done;
          break;
        case NodeState::failed:
          ++s.failed;
          break;
        case NodeState::blocked:
          ++s.blocked;
          break;
        case NodeState::pending:
          remaining += cost[i];
          break;
        case NodeState::in_flight: {
          const RunActivity& a = *in_flight.at(i);
          s.running.push_back(
              {label(graph_.node(i)), a.threads.load(), a.fraction.load(), a.sim_time_s.load()});
          remaining += cost[i] * (1 - a.fraction.load());
          progressed += cost[i] * a.fraction.load();
          break;
        }
      }
    }
    s.elapsed_s = std::chrono::duration<double>(clock::now() - started).count();
    if (progressed > 0 && s.elapsed_s > 2) s.eta_s = remaining / (progressed / s.elapsed_s);
    return s;
  };

  WorkerPool pool(options_.jobs, executor_);

  const auto start = [&](std::size_t i, int threads) {
    const RunNode& node = graph_.node(i);
    RunTask task{node, node.parent ? graph_.node(*node.parent).run_id : ""};
    auto activity = std::make_shared<RunActivity>();
    activity->threads = threads;
    store_.mark_running(node.run_id, threads);
    state[i] = NodeState::in_flight;
    in_flight[i] = activity;
    slots[i] = threads;
    used_slots += threads;
    pool.submit(i, std::move(task), activity);
    if (display_) display_->run_started(label(node), threads, snapshot());
  };

  const auto ready_nodes = [&] {
    std::vector<std::size_t> ready;
    for (std::size_t i = 0; i < state.size(); ++i)
      if (state[i] == NodeState::pending && parent_state(i) == NodeState::done) ready.push_back(i);
    return ready;
  };

  const auto dispatch = [&] {
    std::vector<std::size_t> ready = ready_nodes();
    int free = options_.jobs - used_slots;
    if (ready.empty() && free > 0) {
      const std::vector<std::size_t> added = study_.propose(graph_, free);
      if (!added.empty()) {
        store_.add_runs(def, graph_, added);
        sync();
        ready = ready_nodes();
      }
    }
    // Runs waiting while others hold several threads: take threads back one by one.
    while (static_cast<std::size_t>(free) < ready.size()) {
      auto widest = slots.end();
      for (auto it = slots.begin(); it != slots.end(); ++it)
        if (it->second > 1 && (widest == slots.end() || it->second > widest->second)) widest = it;
      if (widest == slots.end()) break;
      --widest->second;
      in_flight.at(widest->first)->threads = widest->second;
      --used_slots;
      ++free;
    }
    if (ready.empty() || free <= 0) return;
    const int n = std::min<int>(static_cast<int>(ready.size()), free);
    for (int k = 0; k < n; ++k) start(ready[k], free / n + (k < free % n ? 1 : 0));
  };

  const auto finish = [&](Completion& c) {
    const std::size_t i = c.index;
    const RunNode& node = graph_.node(i);
    used_slots -= slots.at(i);
    // The threads the engine used, if it said (it may use fewer than it was given).
    const int threads = c.outcome.threads > 0 ? c.outcome.threads : slots.at(i);
    slots.erase(i);
    in_flight.erase(i);
    RunOutcome& outcome = c.outcome;
    std::string text;
    switch (outcome.kind) {
      case RunOutcome::Kind::done: {
        const RunSummary summary = summary_of(outcome.result);
        const std::optional<ProbeOutcome> probe = study_.probe_outcome(graph_, i, summary);
        const bool keep =
            def.output.final_states || node.state_needed || !graph_.children(i).empty();
        store_.record(node, outcome.result, outcome.wall_s, threads, def.output, keep, probe);
        state[i] = NodeState::done;
        ++report.executed;
        work_done += cost[i];
        study_.on_run_done(graph_, i, summary);
        text = describe(outcome.result, outcome.wall_s);
        if (probe) text += probe->transitioned ? ", transitioned" : ", no transition";
        break;
      }
      case RunOutcome::Kind::failed:
        store_.record_failed(node.run_id, outcome.error, outcome.wall_s);
        state[i] = NodeState::failed;
        report.failures.push_back(label(node) + ": " + outcome.error);
        study_.on_run_failed(graph_, i);
        for (std::size_t child : graph_.children(i))
          block(child, "starts from run " + node.run_id + ", which failed");
        text = "FAILED: " + outcome.error;
        break;
      case RunOutcome::Kind::interrupted:
        state[i] = NodeState::pending;
        store_.set_status(node.run_id, RunStatus::pending);
        ++report.interrupted;
        text = "stopped; checkpoint saved, `sweep run` resumes it";
        break;
    }
    if (display_) display_->run_finished(label(node), text, snapshot());
  };

  try {
    sync();
    for (;;) {
      if (stop_requested()) stopping = true;
      if (!stopping) dispatch();
      if (in_flight.empty()) break;  // nothing running and nothing could start
      std::vector<Completion> done = pool.wait(std::chrono::milliseconds(250));
      for (Completion& c : done) finish(c);
      if (display_) display_->tick(snapshot());
    }
  } catch (...) {
    // The store failed: let the runs in flight stop, then report the error.
    fatal = std::current_exception();
    request_stop();
    while (!in_flight.empty()) {
      for (Completion& c : pool.wait(std::chrono::milliseconds(250))) in_flight.erase(c.index);
    }
  }
  if (fatal) std::rethrow_exception(fatal);

  report.stopped = stopping;
  for (std::size_t i = 0; i < state.size(); ++i) {
    if (graph_.node(i).external) continue;
    ++report.total;
    if (state[i] == NodeState::failed) ++report.failed;
    if (state[i] == NodeState::blocked) ++report.blocked;
  }
  if (display_) display_->close(snapshot());
  return report;
}

}  // namespace sweep::orchestrator
