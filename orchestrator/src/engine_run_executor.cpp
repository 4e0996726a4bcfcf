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

    auto last_checkpoint = clock::now();
    const auto save = [&] {
      store_.save_checkpoint(node.run_id, run->checkpoint(), run->time(),
                             earlier_wall_s + seconds_since(started));
      last_checkpoint = clock::now();
    };
    while (!run->advance(1)) {
      activity.fraction = run->fraction_done();
      activity.sim_time_s = run->time();
      if (const int wanted = activity.threads.load(); wanted != threads) {
        threads = wanted;
        run->set_threads(threads);
      }
      if (stop_requested()) {
        save();
        outcome.kind = RunOutcome::Kind::interrupted;
        outcome.wall_s = earlier_wall_s + seconds_since(started);
        return outcome;
      }
      if (seconds_since(last_checkpoint) >= checkpoint_interval_s_) save();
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

    auto last_checkpoint = clock::now();
    const auto save = [&] {
      store_.save_checkpoint(node.run_id, protocol->checkpoint(), protocol->progress().time,
                             earlier_wall_s + seconds_since(started));
      last_checkpoint = clock::now();
    };
    while (!protocol->advance(1)) {
      const engine::RunProgress progress = protocol->progress();
      activity.fraction = progress.fraction;
      activity.sim_time_s = progress.time;
      if (const int wanted = activity.threads.load(); wanted != threads) {
        threads = wanted;
        protocol->set_threads(threads);
      }
      if (stop_requested()) {
        save();
        outcome.kind = RunOutcome::Kind::interrupted;
        outcome.wall_s = earlier_wall_s + seconds_since(started);
        return outcome;
      }
      if (seconds_since(last_checkpoint) >= checkpoint_interval_s_) save();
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
