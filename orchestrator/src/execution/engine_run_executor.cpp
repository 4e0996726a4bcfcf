#include "sweep/orchestrator/execution/engine_run_executor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <stop_token>

#include "sweep/engine/circular_arena.hpp"
#include "sweep/engine/impulse.hpp"

namespace sweep::orchestrator {

namespace {

// The store of this process.
class StoreRunStates : public RunStateStore {
 public:
  explicit StoreRunStates(Store& store) : store_(store) {}
  std::optional<InFlightCheckpoint> checkpoint(const std::string& run_id) override {
    return store_.checkpoint(run_id);
  }
  std::optional<engine::ParticleState> final_state(const std::string& run_id) override {
    return store_.final_state(run_id);
  }
  void save_checkpoint(const std::string& run_id, const std::vector<std::uint8_t>& blob,
                       double sim_time_s, double wall_s) override {
    store_.save_checkpoint(run_id, blob, sim_time_s, wall_s);
  }
  void save_frame(const std::string& run_id, std::int64_t index,
                  const engine::ParticleState& state) override {
    store_.save_frame(run_id, index, state);
  }

 private:
  Store& store_;
};

using clock = std::chrono::steady_clock;
double seconds_since(clock::time_point t) {
  return std::chrono::duration<double>(clock::now() - t).count();
}

// When frames are due: frame k is the state at the sample nearest to k x interval (the
// first sample past k x interval - half a sample interval: a run's samples fall a whole
// number of time steps apart, not exactly on the nominal interval); frame 0 is the state
// the run starts from.
class FrameSchedule {
 public:
  // `now`: the run's time when it starts (0) or resumes (the frames due until then are
  // taken: they were, before its checkpoint).
  FrameSchedule(double interval, double sample_interval, double now)
      : interval_(interval),
        half_sample_(sample_interval / 2),
        next_(now > 0 && interval > 0 ? frame_at(now) + 1 : 0) {}
  // The frame to take at time `now`, if one is due.
  std::optional<std::int64_t> due(double now) {
    if (interval_ <= 0) return std::nullopt;
    const std::int64_t k = frame_at(now);
    if (k < next_) return std::nullopt;
    next_ = k + 1;
    return k;
  }

 private:
  std::int64_t frame_at(double now) const {
    return static_cast<std::int64_t>(std::floor((now + half_sample_) / interval_));
  }
  double interval_, half_sample_;
  std::int64_t next_;
};

// Advances a resumable run (crowd or slurry) to its end: reports progress, follows the
// scheduler's thread count, checkpoints every `interval` s and on a stop request. Returns
// false if it was stopped.
bool run_to_end(engine::ResumableRun& run, const std::string& run_id, RunStateStore& store,
                RunActivity& activity, const std::stop_token& stop, int threads, double interval,
                const FrameSchedule& frame_schedule, double earlier_wall_s,
                clock::time_point started, int& most_threads) {
  most_threads = std::max(most_threads, run.threads());
  FrameSchedule frames = frame_schedule;
  // Before any checkpoint: a run resumed from one has taken every frame due until then.
  const auto take_frame = [&] {
    if (const std::optional<std::int64_t> k = frames.due(run.position().time))
      store.save_frame(run_id, *k, run.state());
  };
  take_frame();
  auto last_checkpoint = clock::now();
  const auto save = [&] {
    store.save_checkpoint(run_id, run.checkpoint(), run.position().time,
                          earlier_wall_s + seconds_since(started));
    last_checkpoint = clock::now();
  };
  while (!run.advance(1)) {
    take_frame();
    const engine::RunPosition at = run.position();
    activity.fraction = at.fraction;
    activity.sim_time_s = at.time;
    if (const int wanted = activity.threads.load(); wanted != threads) {
      threads = wanted;
      run.set_threads(threads);
      most_threads = std::max(most_threads, run.threads());
    }
    if (stop.stop_requested()) {
      save();
      return false;
    }
    if (seconds_since(last_checkpoint) >= interval) save();
  }
  take_frame();
  return true;
}

// How to make, resume and conclude a run of one kind.
struct RunKind {
  std::function<std::unique_ptr<engine::ResumableRun>(const std::vector<std::uint8_t>&, int)>
      resume;
  std::function<std::unique_ptr<engine::ResumableRun>(int)> start;
  std::function<AnyRunResult(const engine::ResumableRun&)> result;
};

// A run of either kind: resumed from its checkpoint if the store holds one this engine can
// read, else started afresh; then run to its end (or to a stop request).
RunOutcome drive(const RunNode& node, RunStateStore& store, RunActivity& activity,
                 const std::stop_token& stop, double interval, const RunKind& kind) {
  const SlurryConfig* slurry = node.config.slurry();
  const double frame_interval =
      slurry ? slurry->control.frame_interval : node.config.control().frame_interval;
  const double sample_interval =
      slurry ? engine::sample_interval(slurry->control, slurry->scenario, node.config.sim.model)
             : node.config.control().sample_interval;
  const auto started = clock::now();
  RunOutcome outcome;
  double earlier_wall_s = 0;
  try {
    const int threads = activity.threads.load();
    std::unique_ptr<engine::ResumableRun> run;
    if (std::optional<InFlightCheckpoint> saved = store.checkpoint(node.run_id);
        saved && saved->damage.empty()) {
      try {
        run = kind.resume(saved->blob, threads);
        earlier_wall_s = saved->wall_s;
      } catch (const std::exception&) {
        run.reset();  // a checkpoint this engine cannot read (an older format): start over
      }
    }
    if (!run) run = kind.start(threads);
    const FrameSchedule frames(frame_interval, sample_interval, run->position().time);
    if (run_to_end(*run, node.run_id, store, activity, stop, threads, interval, frames,
                   earlier_wall_s, started, outcome.threads)) {
      outcome.result = kind.result(*run);
      store.finished(node.run_id, *run);
      outcome.kind = RunOutcome::Kind::done;
    } else {
      outcome.kind = RunOutcome::Kind::interrupted;
    }
  } catch (const StoreError& error) {
    outcome.kind = RunOutcome::Kind::store_fault;
    outcome.error = error.what();
  } catch (const DamagedBlobError& error) {
    outcome.kind = RunOutcome::Kind::blocked;
    outcome.error = error.what();
  } catch (const std::exception& error) {
    outcome.kind = RunOutcome::Kind::failed;
    outcome.error = error.what();
  }
  outcome.wall_s = earlier_wall_s + seconds_since(started);
  return outcome;
}

RunKind slurry_kind(const engine::ModelParams& model, const SlurryConfig& slurry) {
  return {[&model, &slurry](const std::vector<std::uint8_t>& blob, int threads) {
            return std::unique_ptr<engine::ResumableRun>(std::make_unique<engine::SlurryRun>(
                engine::SlurryRun::resume(model, slurry.scenario, slurry.control, blob, threads)));
          },
          [&model, &slurry](int threads) {
            return std::unique_ptr<engine::ResumableRun>(std::make_unique<engine::SlurryRun>(
                model, slurry.scenario, slurry.control, engine::ParticleState{}, threads));
          },
          [&slurry](const engine::ResumableRun& run) {
            return slurry_result(slurry.scenario,
                                 static_cast<const engine::SlurryRun&>(run).result());
          }};
}

// `store` gives the parent's final state; it may be null where no run starts (a result is
// read from a checkpoint).
RunKind crowd_kind(const RunTask& task, RunStateStore* store) {
  return {[&task](const std::vector<std::uint8_t>& blob, int threads) {
            const RunConfig& config = task.node.config;
            return std::unique_ptr<engine::ResumableRun>(std::make_unique<engine::RunProtocol>(
                engine::RunProtocol::resume(config.sim, config.control(), blob, threads)));
          },
          [&task, store](int threads) {
            const RunNode& node = task.node;
            const engine::SimulationParams& sim = node.config.sim;
            engine::ParticleState initial;
            if (!task.parent_run_id.empty()) {
              std::optional<engine::ParticleState> parent =
                  store ? store->final_state(task.parent_run_id) : std::nullopt;
              if (!parent)
                throw std::runtime_error("the final state of parent run " + task.parent_run_id +
                                         " is not in the database");
              initial = std::move(*parent);
              // A new run: its own clock, and forces recomputed under its own parameters.
              initial.time = 0;
              initial.step = 0;
              for (engine::Vec2& a : initial.a) a.setZero();
              if (node.impulse)
                engine::apply_impulse(initial, *node.impulse, sim.model, sim.arena.R);
            } else {
              initial = engine::initial_state(sim);
            }
            return std::unique_ptr<engine::ResumableRun>(std::make_unique<engine::RunProtocol>(
                sim, node.config.control(), std::move(initial), threads));
          },
          [](const engine::ResumableRun& run) {
            return AnyRunResult(static_cast<const engine::RunProtocol&>(run).result());
          }};
}

}  // namespace

EngineRunExecutor::EngineRunExecutor(Store& store, double checkpoint_interval_s)
    : own_states_(std::make_unique<StoreRunStates>(store)),
      states_(*own_states_),
      checkpoint_interval_s_(checkpoint_interval_s) {}

EngineRunExecutor::EngineRunExecutor(RunStateStore& states, double checkpoint_interval_s)
    : states_(states), checkpoint_interval_s_(checkpoint_interval_s) {}

EngineRunExecutor::~EngineRunExecutor() = default;

RunOutcome EngineRunExecutor::execute(const RunTask& task, RunActivity& activity,
                                      std::stop_token stop) {
  const RunNode& node = task.node;
  if (const SlurryConfig* slurry = node.config.slurry())
    return drive(node, states_, activity, stop, checkpoint_interval_s_,
                 slurry_kind(node.config.sim.model, *slurry));
  return drive(node, states_, activity, stop, checkpoint_interval_s_, crowd_kind(task, &states_));
}

AnyRunResult result_from_checkpoint(const RunConfig& config,
                                    const std::vector<std::uint8_t>& checkpoint) {
  RunTask task{RunNode{}, ""};
  task.node.config = config;
  const SlurryConfig* slurry = task.node.config.slurry();
  const RunKind kind =
      slurry ? slurry_kind(task.node.config.sim.model, *slurry) : crowd_kind(task, nullptr);
  const std::unique_ptr<engine::ResumableRun> run = kind.resume(checkpoint, 1);
  if (!run->finished()) throw std::runtime_error("the checkpoint is of a run not yet finished");
  return kind.result(*run);
}

}  // namespace sweep::orchestrator
