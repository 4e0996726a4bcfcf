#include "mpi_worker.hpp"

#include <atomic>
#include <chrono>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <stop_token>
#include <thread>

#include "mpi_wire.hpp"
#include "sweep/engine/state_io.hpp"
#include "sweep/orchestrator/execution/engine_run_executor.hpp"
#include "sweep/orchestrator/execution/stop_signal.hpp"
#include "sweep/orchestrator/mpi/task_identity.hpp"

namespace sweep::orchestrator {
namespace {

using clock = std::chrono::steady_clock;
using mpi_wire::Tag;
constexpr int kRankZero = 0;

// The run's states as the task brought them; its checkpoints queued for the main thread,
// which alone talks MPI.
class TaskRunStates : public RunStateStore {
 public:
  TaskRunStates(std::optional<InFlightCheckpoint> checkpoint,
                std::optional<engine::ParticleState> parent_state)
      : checkpoint_(std::move(checkpoint)), parent_state_(std::move(parent_state)) {}

  std::optional<InFlightCheckpoint> checkpoint(const std::string&) override { return checkpoint_; }
  std::optional<engine::ParticleState> final_state(const std::string&) override {
    return parent_state_;
  }
  void save_checkpoint(const std::string&, const std::vector<std::uint8_t>& blob, double sim_time_s,
                       double wall_s) override {
    std::lock_guard lock(mutex_);
    outbox_.push_back(
        {{"blob", mpi_wire::bytes(blob)}, {"sim_time_s", sim_time_s}, {"wall_s", wall_s}});
  }
  void save_frame(const std::string&, std::int64_t, const engine::ParticleState&) override {
    // Not carried back to rank 0 yet: fail the run loudly rather than drop its frames.
    throw std::runtime_error(
        "frames (run.frame_interval) are not sent back from MPI worker ranks yet; run this "
        "study without mpirun, or without frame_interval");
  }
  void finished(const std::string&, const engine::ResumableRun& run) override {
    std::lock_guard lock(mutex_);
    final_ = run.checkpoint();
  }

  std::deque<nlohmann::json> take_checkpoints() {
    std::lock_guard lock(mutex_);
    return std::exchange(outbox_, {});
  }
  std::vector<std::uint8_t> final_checkpoint() {
    std::lock_guard lock(mutex_);
    return final_;
  }

 private:
  std::optional<InFlightCheckpoint> checkpoint_;
  std::optional<engine::ParticleState> parent_state_;
  std::mutex mutex_;
  std::deque<nlohmann::json> outbox_;
  std::vector<std::uint8_t> final_;
};

// The run this rank holds, executing on its own thread.
struct CurrentRun {
  std::size_t index = 0;
  RunTask task;
  RunActivity activity;
  std::stop_source stop;
  std::unique_ptr<TaskRunStates> states;
  std::unique_ptr<EngineRunExecutor> executor;
  std::thread thread;
  std::atomic<bool> done{false};
  RunOutcome outcome;
  double busy_s = 0;

  ~CurrentRun() {
    if (thread.joinable()) {
      stop.request_stop();
      thread.join();
    }
  }
};

void send_outcome(std::size_t index, const RunOutcome& outcome, double busy_s,
                  const std::vector<std::uint8_t>& final_checkpoint) {
  const char* kind = outcome.kind == RunOutcome::Kind::done          ? "done"
                     : outcome.kind == RunOutcome::Kind::interrupted ? "interrupted"
                                                                     : "failed";
  nlohmann::json body = {{"index", index},
                         {"kind", kind},
                         {"error", outcome.error},
                         {"wall_s", outcome.wall_s},
                         {"threads", outcome.threads},
                         {"busy_s", busy_s}};
  if (outcome.kind == RunOutcome::Kind::done) body["final"] = mpi_wire::bytes(final_checkpoint);
  mpi_wire::send(kRankZero, Tag::outcome, body);
}

// The task's run, started on its thread; nullptr (after sending the failure) if the task
// cannot be run here.
std::unique_ptr<CurrentRun> start(const nlohmann::json& body, bool stop_at_once) {
  const std::size_t index = body.at("index").get<std::size_t>();
  try {
    auto run = std::make_unique<CurrentRun>();
    run->index = index;
    RunNode& node = run->task.node;
    node.run_id = body.at("run_id").get<std::string>();
    node.config = parse_canonical_config(body.at("config"), "the task rank 0 sent", "/config");
    if (body.contains("impulse")) node.impulse = mpi_wire::impulse_from_message(body["impulse"]);
    run->task.parent_run_id = body.at("parent_run_id").get<std::string>();
    // Same id from what arrived, or this rank would compute other numbers.
    check_task_identity(node, run->task.parent_run_id);
    std::optional<InFlightCheckpoint> checkpoint;
    if (body.contains("checkpoint"))
      checkpoint = InFlightCheckpoint{mpi_wire::bytes_of(body["checkpoint"]),
                                      body.at("checkpoint_wall_s").get<double>(), ""};
    std::optional<engine::ParticleState> parent;
    if (body.contains("parent_state"))
      parent = engine::decode_checkpoint(mpi_wire::bytes_of(body["parent_state"]));
    run->states = std::make_unique<TaskRunStates>(std::move(checkpoint), std::move(parent));
    run->executor = std::make_unique<EngineRunExecutor>(
        *run->states, body.at("checkpoint_interval_s").get<double>());
    run->activity.threads = body.at("threads").get<int>();
    if (stop_at_once) run->stop.request_stop();
    run->thread = std::thread([r = run.get()] {
      const auto started = clock::now();
      try {
        r->outcome = r->executor->execute(r->task, r->activity, r->stop.get_token());
      } catch (const std::exception& error) {  // executors should not throw; nothing may
        r->outcome = RunOutcome{};             // leave a thread either way
        r->outcome.kind = RunOutcome::Kind::failed;
        r->outcome.error = error.what();
      } catch (...) {
        r->outcome = RunOutcome{};
        r->outcome.kind = RunOutcome::Kind::failed;
        r->outcome.error = "the run threw an exception that is no std::exception";
      }
      r->busy_s = std::chrono::duration<double>(clock::now() - started).count();
      r->done = true;
    });
    return run;
  } catch (const std::exception& error) {
    RunOutcome failed;
    failed.kind = RunOutcome::Kind::failed;
    failed.error = error.what();
    send_outcome(index, failed, 0, {});
    return nullptr;
  }
}

void send_checkpoints(CurrentRun& run) {
  for (nlohmann::json& body : run.states->take_checkpoints()) {
    body["index"] = run.index;
    mpi_wire::send(kRankZero, Tag::checkpoint, body);
  }
}

}  // namespace

int serve_as_worker() {
  // SIGINT/SIGTERM here (Slurm signals every task): checkpoint the run, tell rank 0.
  std::stop_source signalled;
  StopSignalHandlers handlers(signalled);
  bool signal_reported = false;
  std::unique_ptr<CurrentRun> run;
  auto last_progress = clock::now();
  for (;;) {
    while (std::optional<mpi_wire::Message> message = mpi_wire::poll(kRankZero)) {
      const nlohmann::json& body = message->body;
      const bool for_this_run =
          run && body.contains("index") && body["index"].get<std::size_t>() == run->index;
      switch (message->tag) {
        case Tag::task:
          if (!run) run = start(body, signalled.stop_requested());
          break;
        case Tag::stop:
          if (for_this_run) run->stop.request_stop();
          break;
        case Tag::threads:
          if (for_this_run) run->activity.threads = body.at("threads").get<int>();
          break;
        case Tag::exit:
          return 0;  // a run still held is stopped and joined by ~CurrentRun
        default:
          break;
      }
    }
    if (signalled.stop_requested()) {
      if (!signal_reported) mpi_wire::send(kRankZero, Tag::signalled, nlohmann::json::object());
      signal_reported = true;
      if (run) run->stop.request_stop();
    }
    if (run) {
      send_checkpoints(*run);
      if (run->done) {
        run->thread.join();
        send_checkpoints(*run);
        send_outcome(run->index, run->outcome, run->busy_s, run->states->final_checkpoint());
        run.reset();
      } else if (clock::now() - last_progress > std::chrono::milliseconds(500)) {
        mpi_wire::send(kRankZero, Tag::progress,
                       {{"index", run->index},
                        {"fraction", run->activity.fraction.load()},
                        {"sim_time_s", run->activity.sim_time_s.load()}});
        last_progress = clock::now();
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

}  // namespace sweep::orchestrator
