#include "sweep/orchestrator/engine_run_executor.hpp"

#include <chrono>
#include <optional>

#include "sweep/engine/circular_arena.hpp"
#include "sweep/engine/impulse.hpp"
#include "sweep/orchestrator/stop_signal.hpp"

namespace sweep::orchestrator {

EngineRunExecutor::EngineRunExecutor(Store& store, double checkpoint_interval_s)
    : store_(store), checkpoint_interval_s_(checkpoint_interval_s) {}

namespace {
using clock = std::chrono::steady_clock;
double seconds_since(clock::time_point t) {
  return std::chrono::duration<double>(clock::now() - t).count();
}

struct RunPosition {
  double fraction, time;
};
RunPosition position(const engine::RunProtocol& run) {
  const engine::RunProgress progress = run.progress();
  return {progress.fraction, progress.time};
}
RunPosition position(const engine::SlurryRun& run) {
  return {run.fraction_done(), run.time()};
}

// Advances a resumable run (crowd or slurry) to its end: reports progress, follows the
// scheduler's thread count, checkpoints every `interval` s and on a stop request. Returns
// false if it was stopped.
template <typename Run>
bool run_to_end(Run& run, const std::string& run_id, Store& store, RunActivity& activity,
                int threads, double interval, double earlier_wall_s, clock::time_point started) {
  auto last_checkpoint = clock::now();
  const auto save = [&] {
    store.save_checkpoint(run_id, run.checkpoint(), position(run).time,
                          earlier_wall_s + seconds_since(started));
    last_checkpoint = clock::now();
  };
  while (!run.advance(1)) {
    const RunPosition at = position(run);
    activity.fraction = at.fraction;
    activity.sim_time_s = at.time;
    if (const int wanted = activity.threads.load(); wanted != threads) {
      threads = wanted;
      run.set_threads(threads);
    }
    if (stop_requested()) {
      save();
      return false;
    }
    if (seconds_since(last_checkpoint) >= interval) save();
  }
  return true;
}
}  // namespace

RunOutcome EngineRunExecutor::execute_slurry(const RunTask& task, RunActivity& activity) {
  const auto started = clock::now();
  const RunNode& node = task.node;
  const engine::ModelParams& model = node.config.sim.model;
  const SlurryConfig& slurry = *node.config.slurry;
  RunOutcome outcome;
  double earlier_wall_s = 0;
  try {
    int threads = activity.threads.load();
    std::optional<engine::SlurryRun> run;
    if (std::optional<InFlightCheckpoint> saved = store_.checkpoint(node.run_id)) {
      try {
        run.emplace(engine::SlurryRun::resume(model, slurry.scenario, slurry.control, saved->blob,
                                              threads));
        earlier_wall_s = saved->wall_s;
      } catch (const std::exception&) {
        run.reset();  // a checkpoint this engine cannot read: start over
      }
    }
    if (!run) run.emplace(model, slurry.scenario, slurry.control, engine::ParticleState{}, threads);

    if (!run_to_end(*run, node.run_id, store_, activity, threads, checkpoint_interval_s_,
                    earlier_wall_s, started)) {
      outcome.kind = RunOutcome::Kind::interrupted;
      outcome.wall_s = earlier_wall_s + seconds_since(started);
      return outcome;
    }
    outcome.slurry = run->result();
    outcome.kind = RunOutcome::Kind::done;
  } catch (const std::exception& error) {
    outcome.kind = RunOutcome::Kind::failed;
    outcome.error = error.what();
  }
  outcome.wall_s = earlier_wall_s + seconds_since(started);
  return outcome;
}

RunOutcome EngineRunExecutor::execute(const RunTask& task, RunActivity& activity) {
  if (task.node.config.slurry) return execute_slurry(task, activity);
  const auto started = clock::now();
  const RunNode& node = task.node;
  const engine::SimulationParams& sim = node.config.sim;
  RunOutcome outcome;
  double earlier_wall_s = 0;
  try {
    int threads = activity.threads.load();
    std::optional<engine::RunProtocol> protocol;
    if (std::optional<InFlightCheckpoint> saved = store_.checkpoint(node.run_id)) {
      try {
        protocol.emplace(
            engine::RunProtocol::resume(sim, node.config.control, saved->blob, threads));
        earlier_wall_s = saved->wall_s;
      } catch (const std::exception&) {
        // A checkpoint this engine cannot read (an older format): start the run over.
        protocol.reset();
      }
    }
    if (!protocol) {
      engine::ParticleState initial;
      if (!task.parent_run_id.empty()) {
        std::optional<engine::ParticleState> parent = store_.final_state(task.parent_run_id);
        if (!parent)
          throw std::runtime_error("the final state of parent run " + task.parent_run_id +
                                   " is not in the database");
        initial = std::move(*parent);
        // A new run: its own clock, and forces recomputed under its own parameters.
        initial.time = 0;
        initial.step = 0;
        for (engine::Vec2& a : initial.a) a.setZero();
        if (node.impulse) engine::apply_impulse(initial, *node.impulse, sim.model, sim.arena.R);
      } else {
        initial = engine::initial_state(sim);
      }
      protocol.emplace(sim, node.config.control, std::move(initial), threads);
    }

    if (!run_to_end(*protocol, node.run_id, store_, activity, threads, checkpoint_interval_s_,
                    earlier_wall_s, started)) {
      outcome.kind = RunOutcome::Kind::interrupted;
      outcome.wall_s = earlier_wall_s + seconds_since(started);
      return outcome;
    }
    outcome.result = protocol->result();
    outcome.kind = RunOutcome::Kind::done;
  } catch (const std::exception& error) {
    outcome.kind = RunOutcome::Kind::failed;
    outcome.error = error.what();
  }
  outcome.wall_s = earlier_wall_s + seconds_since(started);
  return outcome;
}

}  // namespace sweep::orchestrator
