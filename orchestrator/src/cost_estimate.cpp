#include "sweep/orchestrator/cost_estimate.hpp"

#include <algorithm>
#include <chrono>

#include "sweep/engine/circular_arena.hpp"
#include "sweep/engine/simulation.hpp"

namespace sweep::orchestrator {

RunCost run_cost(const RunConfig& config) {
  RunCost cost;
  cost.agents = config.particle_count();
  cost.dt_s = config.sim.time_step();
  if (const SlurryConfig* slurry = config.slurry()) {
    // A fixed window: equilibrate, then measure.
    const engine::SlurryControl& s = slurry->control;
    cost.expected_sim_time_s = cost.max_sim_time_s = s.equilibration_time + s.measurement_time;
    return cost;
  }
  const engine::RunControl& c = config.control();
  if (c.wait_for_steady) {
    // The rule compares two windows after min_time: the earliest it can pass.
    cost.expected_sim_time_s =
        std::max(c.steady.min_time, 2 * c.steady.window) + c.measurement_time;
    cost.max_sim_time_s =
        std::max(c.steady.max_time, cost.expected_sim_time_s - c.measurement_time) +
        c.measurement_time;
  } else {
    cost.expected_sim_time_s = cost.max_sim_time_s = c.equilibration_time + c.measurement_time;
  }
  return cost;
}

double measure_throughput(const RunConfig& config, double seconds) {
  using clock = std::chrono::steady_clock;
  engine::ModelParams model = config.sim.model;
  engine::ParticleState initial;
  double skin = config.sim.skin;
  if (const SlurryConfig* slurry = config.slurry()) {
    // The scenario's own initial state and moving walls or tilted gravity, as SlurryRun
    // sets them; the skin scales with the grains.
    skin = model.d;
    if (const auto* drum = std::get_if<engine::DrumParams>(&slurry->scenario)) {
      model.wall_omega = drum->omega(model);
      initial = engine::drum_state(model, *drum);
    } else {
      const auto& dam = std::get<engine::InclineDamParams>(slurry->scenario);
      engine::set_incline_gravity(model, dam.angle_deg);
      initial = engine::incline_dam_state(model, dam);
    }
  } else {
    initial = engine::initial_state(config.sim);
  }
  // Slurry runs refresh v_c every step (SlurryRun); crowd runs on their own interval.
  const int crowd_interval = config.slurry() ? 1 : config.sim.crowd_interval;
  engine::Simulation simulation(model, config.sim.time_step(), std::move(initial), 1, skin,
                                crowd_interval);
  simulation.advance(5);  // first force evaluation and cell build out of the timing
  const auto start = clock::now();
  long steps = 0;
  double elapsed = 0;
  long chunk = 10;
  while (elapsed < seconds) {
    simulation.advance(chunk);
    steps += chunk;
    elapsed = std::chrono::duration<double>(clock::now() - start).count();
    if (elapsed < seconds / 10) chunk *= 2;
  }
  return static_cast<double>(simulation.n_agents()) * static_cast<double>(steps) / elapsed;
}

}  // namespace sweep::orchestrator
