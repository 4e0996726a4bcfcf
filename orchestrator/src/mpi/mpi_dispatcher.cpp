#include "sweep/orchestrator/mpi/mpi_dispatcher.hpp"

#include <mpi.h>

#include <stdexcept>
#include <thread>

#include "mpi_wire.hpp"
#include "sweep/engine/state_io.hpp"
#include "sweep/orchestrator/execution/engine_run_executor.hpp"

namespace sweep::orchestrator {
namespace {

using clock = std::chrono::steady_clock;
using mpi_wire::Tag;

double seconds_between(clock::time_point a, clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

RunOutcome failed_outcome(const std::string& error) {
  RunOutcome outcome;
  outcome.kind = RunOutcome::Kind::failed;
  outcome.error = error;
  return outcome;
}

}  // namespace

MpiDispatcher::MpiDispatcher(Store& store, double checkpoint_interval_s,
                             std::stop_source study_stop, MpiDispatchStats* stats)
    : store_(store),
      checkpoint_interval_s_(checkpoint_interval_s),
      study_stop_(std::move(study_stop)),
      stats_(stats),
      created_(clock::now()) {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  for (int rank = size - 1; rank >= 1; --rank) idle_.push_back(rank);  // rank 1 first
  if (stats_) stats_->workers = size - 1;
}

MpiDispatcher::~MpiDispatcher() {
  if (stats_) stats_->session_wall_s = seconds_between(created_, clock::now());
}

void MpiDispatcher::submit(std::size_t index, RunTask task, std::shared_ptr<RunActivity> activity,
                           std::stop_token stop) {
  if (idle_.empty())
    throw std::logic_error("MpiDispatcher: a run was submitted with every worker rank busy");
  const RunNode& node = task.node;
  nlohmann::json message = {{"index", index},
                            {"run_id", node.run_id},
                            {"parent_run_id", task.parent_run_id},
                            {"config", canonical_json(node.config)},
                            {"threads", activity->threads.load()},
                            {"checkpoint_interval_s", checkpoint_interval_s_}};
  if (node.impulse) message["impulse"] = mpi_wire::impulse_message(*node.impulse);
  // What the executor would read from the store, read here: the worker has no database.
  try {
    if (std::optional<InFlightCheckpoint> saved = store_.checkpoint(node.run_id);
        saved && saved->damage.empty()) {  // a damaged checkpoint: the run starts over
      message["checkpoint"] = mpi_wire::bytes(saved->blob);
      message["checkpoint_wall_s"] = saved->wall_s;
    }
    if (!task.parent_run_id.empty()) {
      if (std::optional<engine::ParticleState> parent = store_.final_state(task.parent_run_id))
        message["parent_state"] = mpi_wire::bytes(engine::encode_checkpoint(*parent));
    }
  } catch (const std::exception& error) {  // as the executor would: the run fails
    local_.push_back(RunCompletion{index, failed_outcome(error.what())});
    return;
  }
  const int rank = idle_.back();
  idle_.pop_back();
  InFlight& run = running_[rank];
  run.index = index;
  run.node = node;
  run.activity = std::move(activity);
  run.stop = std::move(stop);
  run.threads_sent = run.activity->threads.load();
  run.submitted = clock::now();
  mpi_wire::send(rank, Tag::task, message);
}

void MpiDispatcher::forward_requests() {
  for (auto& [rank, run] : running_) {
    if (!run.stop_sent && run.stop.stop_requested()) {
      mpi_wire::send(rank, Tag::stop, {{"index", run.index}});
      run.stop_sent = true;
    }
    if (const int wanted = run.activity->threads.load(); wanted != run.threads_sent) {
      mpi_wire::send(rank, Tag::threads, {{"index", run.index}, {"threads", wanted}});
      run.threads_sent = wanted;
    }
  }
}

void MpiDispatcher::receive(std::vector<RunCompletion>& finished) {
  while (std::optional<mpi_wire::Message> message = mpi_wire::poll(MPI_ANY_SOURCE)) {
    const nlohmann::json& body = message->body;
    if (message->tag == Tag::signalled) {
      study_stop_.request_stop();
      continue;
    }
    auto found = running_.find(message->source);
    if (found == running_.end() || body.at("index").get<std::size_t>() != found->second.index)
      continue;  // not about the run this rank holds (cannot happen: one run per rank)
    InFlight& run = found->second;
    switch (message->tag) {
      case Tag::progress:
        run.activity->fraction = body.at("fraction").get<double>();
        run.activity->sim_time_s = body.at("sim_time_s").get<double>();
        break;
      case Tag::checkpoint:
        // After a store fault nothing more is written; the scheduler is winding down.
        if (!store_fault_.empty()) break;
        try {
          store_.save_checkpoint(run.node.run_id, mpi_wire::bytes_of(body.at("blob")),
                                 body.at("sim_time_s").get<double>(),
                                 body.at("wall_s").get<double>());
          if (stats_) ++stats_->checkpoints;
        } catch (const StoreError& error) {
          store_fault_ = error.what();  // thrown from collect() once this batch is kept
        }
        break;
      case Tag::outcome: {
        RunOutcome outcome;
        const std::string kind = body.at("kind").get<std::string>();
        outcome.kind = kind == "done"          ? RunOutcome::Kind::done
                       : kind == "interrupted" ? RunOutcome::Kind::interrupted
                                               : RunOutcome::Kind::failed;
        outcome.error = body.at("error").get<std::string>();
        outcome.wall_s = body.at("wall_s").get<double>();
        outcome.threads = body.at("threads").get<int>();
        if (outcome.kind == RunOutcome::Kind::done) {
          try {
            outcome.result =
                result_from_checkpoint(run.node.config, mpi_wire::bytes_of(body.at("final")));
          } catch (const std::exception& error) {
            outcome.kind = RunOutcome::Kind::failed;
            outcome.error = "the results rank " + std::to_string(message->source) +
                            " sent cannot be read: " + error.what();
          }
        }
        if (stats_) {
          ++stats_->runs;
          stats_->round_trip_s += seconds_between(run.submitted, clock::now());
          stats_->worker_busy_s += body.at("busy_s").get<double>();
        }
        finished.push_back(RunCompletion{run.index, std::move(outcome)});
        running_.erase(found);
        idle_.push_back(message->source);
        break;
      }
      default:
        break;
    }
  }
}

std::vector<RunCompletion> MpiDispatcher::collect(std::chrono::milliseconds timeout) {
  const auto deadline = clock::now() + timeout;
  std::vector<RunCompletion> finished;
  finished.swap(local_);
  for (;;) {
    forward_requests();
    receive(finished);
    if (!store_fault_.empty() && !store_fault_thrown_) {
      // A store fault is the scheduler's to handle (it stops and drains); the outcomes
      // received with it come with the next collect().
      store_fault_thrown_ = true;
      local_ = std::move(finished);
      throw StoreError(store_fault_);
    }
    if (!finished.empty() || clock::now() >= deadline) return finished;
    // MPI has no wait-with-timeout; a short sleep keeps rank 0 off a core the workers use.
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

}  // namespace sweep::orchestrator
