#include "sweep/orchestrator/execution/scheduler.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <stop_token>

#include "sweep/orchestrator/graph/cost_estimate.hpp"
#include "sweep/orchestrator/graph/thread_shares.hpp"

namespace sweep::orchestrator {
namespace {

using clock = std::chrono::steady_clock;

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
      own_ledger_(std::make_unique<StoreLedger>(store)),
      own_dispatcher_(std::make_unique<ThreadPoolDispatcher>(std::max(1, options.jobs), executor)),
      ledger_(*own_ledger_),
      dispatcher_(*own_dispatcher_),
      options_(options),
      display_(display) {
  if (options_.jobs < 1) options_.jobs = 1;
  options_.jobs = std::max(options_.jobs, options_.threads_per_run);
}

Scheduler::Scheduler(Study& study, RunGraph& graph, RunLedger& ledger, Dispatcher& dispatcher,
                     SchedulerOptions options, ProgressDisplay* display)
    : study_(study),
      graph_(graph),
      ledger_(ledger),
      dispatcher_(dispatcher),
      options_(options),
      display_(display) {
  if (options_.jobs < 1) options_.jobs = 1;
  options_.jobs = std::max(options_.jobs, options_.threads_per_run);
}

Scheduler::~Scheduler() = default;

void Scheduler::reset() {
  report_ = SchedulerReport{};
  state_.clear();
  cost_.clear();
  in_flight_.clear();
  slots_.clear();
  work_done_ = 0;
  halt_ = std::stop_source{};
  started_ = clock::now();
}

Scheduler::NodeState Scheduler::parent_state(std::size_t i) const {
  const auto& parent = graph_.node(i).parent;
  return parent ? state_[*parent] : NodeState::done;
}

// Blocks `i` and, transitively, its dependants that are still waiting.
void Scheduler::block_dependants(std::size_t i, const std::string& reason) {
  std::vector<std::size_t> stack = {i};
  while (!stack.empty()) {
    const std::size_t n = stack.back();
    stack.pop_back();
    if (state_[n] != NodeState::pending) continue;
    state_[n] = NodeState::blocked;
    ledger_.set_status(graph_.node(n).run_id, RunStatus::blocked, reason);
    study_.on_run_failed(graph_, n);
    for (std::size_t child : graph_.children(n)) stack.push_back(child);
  }
}

// Brings nodes [state_.size(), graph.size()) in: their status from the ledger.
void Scheduler::sync_new_nodes() {
  for (std::size_t i = state_.size(); i < graph_.size(); ++i) {
    const RunNode& node = graph_.node(i);
    state_.push_back(NodeState::pending);
    cost_.push_back(node.external ? 0 : run_cost(node.config).expected_particle_steps());
    if (node.external) {
      // Done in another study (checked at expansion): its outcome still matters here.
      state_[i] = NodeState::done;
      if (std::optional<RunSummary> summary = ledger_.summary(node.run_id))
        study_.on_run_done(graph_, i, *summary);
      continue;
    }
    const std::optional<RunStatus> stored = ledger_.status(node.run_id);
    if (stored == RunStatus::done) {
      if (std::optional<RunSummary> summary = ledger_.summary(node.run_id)) {
        state_[i] = NodeState::done;
        ++report_.already_done;
        study_.on_run_done(graph_, i, *summary);
        continue;
      }
    }
    const NodeState parent = parent_state(i);
    if (parent == NodeState::failed || parent == NodeState::blocked) {
      block_dependants(
          i, "starts from run " + graph_.node(*node.parent).run_id + ", which did not finish");
    } else if (stored == RunStatus::failed && !options_.retry_failed) {
      state_[i] = NodeState::failed;
      report_.failures.push_back(label(node) +
                                 ": failed in an earlier session (--retry-failed "
                                 "runs it again)");
      study_.on_run_failed(graph_, i);
    } else if (stored && stored != RunStatus::pending) {
      ledger_.set_status(node.run_id, RunStatus::pending);  // e.g. in flight at a crash
    }
  }
}

ProgressSnapshot Scheduler::snapshot() const {
  ProgressSnapshot s;
  double remaining = 0, progressed = work_done_;
  for (std::size_t i = 0; i < state_.size(); ++i) {
    if (graph_.node(i).external) continue;
    ++s.total;
    switch (state_[i]) {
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
        remaining += cost_[i];
        break;
      case NodeState::in_flight: {
        const RunActivity& a = *in_flight_.at(i);
        s.running.push_back(
            {label(graph_.node(i)), a.threads.load(), a.fraction.load(), a.sim_time_s.load()});
        remaining += cost_[i] * (1 - a.fraction.load());
        progressed += cost_[i] * a.fraction.load();
        break;
      }
    }
  }
  s.elapsed_s = std::chrono::duration<double>(clock::now() - started_).count();
  if (progressed > 0 && s.elapsed_s > 2) s.eta_s = remaining / (progressed / s.elapsed_s);
  return s;
}

void Scheduler::start(std::size_t i, int threads) {
  const RunNode& node = graph_.node(i);
  RunTask task{node, node.parent ? graph_.node(*node.parent).run_id : ""};
  auto activity = std::make_shared<RunActivity>();
  activity->threads = threads;
  ledger_.mark_running(node.run_id, threads);
  state_[i] = NodeState::in_flight;
  in_flight_[i] = activity;
  slots_[i] = threads;
  dispatcher_.submit(i, std::move(task), activity, halt_.get_token());
  if (display_) display_->run_started(label(node), threads, snapshot());
}

std::vector<std::size_t> Scheduler::take_ready() const {
  std::vector<std::size_t> ready;
  for (std::size_t i = 0; i < state_.size(); ++i)
    if (state_[i] == NodeState::pending && parent_state(i) == NodeState::done) ready.push_back(i);
  // Remaining chain cost of each node: its cost plus that of its costliest line of
  // dependants (children always come after their parent in the graph).
  std::vector<double> chain(state_.size(), 0);
  for (std::size_t i = state_.size(); i-- > 0;) {
    double longest = 0;
    for (std::size_t child : graph_.children(i))
      if (child < chain.size()) longest = std::max(longest, chain[child]);
    chain[i] = cost_[i] + longest;
  }
  std::stable_sort(ready.begin(), ready.end(),
                   [&](std::size_t a, std::size_t b) { return chain[a] > chain[b]; });
  return ready;
}

bool Scheduler::add_generated_runs(int free_slots) {
  const std::vector<std::size_t> added = study_.propose(graph_, free_slots);
  if (added.empty()) return false;
  ledger_.add_runs(study_.definition(), graph_, added);
  sync_new_nodes();
  return true;
}

void Scheduler::dispatch() {
  const int per_run = options_.threads_per_run;
  // Runs that can be in flight at once: one per thread, or one per `per_run` threads.
  const int capacity = per_run > 0 ? options_.jobs / per_run : options_.jobs;
  std::vector<std::size_t> ready = take_ready();
  // Dynamic runs (bisection probes, refinement points) join as soon as a worker would
  // otherwise idle; a proposal found done by an earlier session leads to the next one.
  // A study may add runs that need no idle worker (refinement: one per branch), so it is
  // asked every time; `idle` tells one that splits work by workers (k-section) how many.
  for (;;) {
    const int idle = capacity - static_cast<int>(in_flight_.size() + ready.size());
    if (!add_generated_runs(std::max(idle, 0))) break;
    ready = take_ready();
  }
  // The thread-sharing rule (thread_shares.hpp); a run in flight sees its new share at its
  // next checkpoint boundary or refresh.
  const std::vector<ThreadStart> starts = share_threads(slots_, ready, options_.jobs, per_run);
  for (const auto& [run, threads] : slots_) in_flight_.at(run)->threads = threads;
  for (const ThreadStart& s : starts) start(s.run, s.threads);
}

std::string Scheduler::on_done(std::size_t i, const RunOutcome& outcome, int threads) {
  const StudyDefinition& def = study_.definition();
  const RunNode& node = graph_.node(i);
  const RunSummary summary = summary_of(outcome.result);
  const std::optional<ProbeOutcome> probe = study_.probe_outcome(graph_, i, summary);
  // A run others start from keeps its final state whatever the output options say.
  const bool keep = def.output.final_states || node.state_needed || !graph_.children(i).empty();
  ledger_.record(FinishedRun{.node = node,
                             .wall_s = outcome.wall_s,
                             .threads = threads,
                             .output = def.output,
                             .keep_final_state = keep,
                             .probe = probe},
                 outcome.result);
  state_[i] = NodeState::done;
  ++report_.executed;
  work_done_ += cost_[i];
  study_.on_run_done(graph_, i, summary);
  std::string text = describe(outcome.result, outcome.wall_s);
  if (probe) text += probe->transitioned ? ", transitioned" : ", no transition";
  return text;
}

std::string Scheduler::on_failed(std::size_t i, const RunOutcome& outcome) {
  const RunNode& node = graph_.node(i);
  ledger_.record_failed(node.run_id, outcome.error, outcome.wall_s);
  state_[i] = NodeState::failed;
  report_.failures.push_back(label(node) + ": " + outcome.error);
  study_.on_run_failed(graph_, i);
  for (std::size_t child : graph_.children(i))
    block_dependants(child, "starts from run " + node.run_id + ", which failed");
  return "FAILED: " + outcome.error;
}

std::string Scheduler::on_interrupted(std::size_t i) {
  state_[i] = NodeState::pending;
  ledger_.set_status(graph_.node(i).run_id, RunStatus::pending);
  ++report_.interrupted;
  return "stopped; checkpoint saved, `sweep run` resumes it";
}

void Scheduler::on_finished(RunCompletion& c) {
  const std::size_t i = c.index;
  // The threads the engine used, if it said (it may use fewer than it was given).
  const int threads = c.outcome.threads > 0 ? c.outcome.threads : slots_.at(i);
  slots_.erase(i);
  in_flight_.erase(i);
  std::string text;
  switch (c.outcome.kind) {
    case RunOutcome::Kind::done:
      text = on_done(i, c.outcome, threads);
      break;
    case RunOutcome::Kind::failed:
      text = on_failed(i, c.outcome);
      break;
    case RunOutcome::Kind::interrupted:
      text = on_interrupted(i);
      break;
    case RunOutcome::Kind::store_fault:
      // Not the run's failure: it stays pending (with its last checkpoint) and the session
      // stops as for any store fault (run() catches this).
      throw StoreError(c.outcome.error);
    case RunOutcome::Kind::blocked:
      state_[i] = NodeState::pending;  // block_dependants blocks only waiting runs
      block_dependants(i, c.outcome.error);
      report_.failures.push_back(label(graph_.node(i)) + ": blocked: " + c.outcome.error);
      text = "BLOCKED: " + c.outcome.error;
      break;
  }
  if (display_) display_->run_finished(label(graph_.node(i)), text, snapshot());
}

void Scheduler::drain_in_flight() {
  halt_.request_stop();
  while (!in_flight_.empty()) {
    for (RunCompletion& c : dispatcher_.collect(std::chrono::milliseconds(250)))
      in_flight_.erase(c.index);
  }
  // Nothing was recorded for them (the run whose recording failed included): the next
  // session finds them 'running' in the store and resumes them from their checkpoints.
  slots_.clear();
  for (NodeState& s : state_)
    if (s == NodeState::in_flight) s = NodeState::pending;
}

SchedulerReport Scheduler::final_report() {
  for (std::size_t i = 0; i < state_.size(); ++i) {
    if (graph_.node(i).external) continue;
    ++report_.total;
    if (state_[i] == NodeState::failed) ++report_.failed;
    if (state_[i] == NodeState::blocked) ++report_.blocked;
  }
  return report_;
}

SchedulerReport Scheduler::run(std::stop_token stop) {
  reset();
  // A stop request reaches the runs in flight through halt_, which a fault also requests.
  std::stop_callback forward(stop, [this] { halt_.request_stop(); });
  bool stopping = false;
  try {
    sync_new_nodes();
    for (;;) {
      if (stop.stop_requested()) stopping = true;
      if (!stopping) dispatch();
      if (in_flight_.empty()) break;  // nothing running and nothing could start
      std::vector<RunCompletion> batch = dispatcher_.collect(std::chrono::milliseconds(250));
      for (std::size_t k = 0; k < batch.size(); ++k) {
        try {
          on_finished(batch[k]);
        } catch (...) {
          // The rest of the batch has finished too: drain_in_flight must not wait for it.
          for (std::size_t j = k + 1; j < batch.size(); ++j) in_flight_.erase(batch[j].index);
          throw;
        }
      }
      if (display_) display_->tick(snapshot());
    }
  } catch (const StoreError& error) {
    // The store failed: stop handing out runs, let the runs in flight checkpoint (as far as
    // the store lets them), and report the fault; the command fails loudly.
    drain_in_flight();
    report_.store_fault = error.what();
  } catch (...) {
    drain_in_flight();
    throw;
  }
  report_.stopped = stopping;
  SchedulerReport report = final_report();
  if (display_) display_->close(snapshot());
  return report;
}

}  // namespace sweep::orchestrator
