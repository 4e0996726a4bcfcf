#include "sweep/orchestrator/graph/cost_estimate.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <thread>
#include <vector>

#include "sweep/engine/circular_arena.hpp"
#include "sweep/engine/simulation.hpp"

namespace sweep::orchestrator {

RunCost run_cost(const RunConfig& config) {
  RunCost cost;
  cost.agents = config.particle_count();
  cost.dt_s = config.sim.time_step();
  if (const SlurryConfig* slurry = config.slurry()) {
    // The dam's fixed times; a drum's turns, steady at the rule's first test or its cap.
    const engine::ModelParams& m = config.sim.model;
    cost.expected_sim_time_s = engine::expected_sim_time(slurry->control, slurry->scenario, m);
    cost.max_sim_time_s = engine::max_sim_time(slurry->control, slurry->scenario, m);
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

namespace {

// The agent-steps/s of `simulation` on its threads, run for about `seconds`.
double time_one(engine::Simulation& simulation, double seconds) {
  using clock = std::chrono::steady_clock;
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

}  // namespace

engine::ParticleState crowd_timing_state(const RunConfig& config) {
  engine::ParticleState state = engine::initial_state(config.sim);
  const double U = config.sim.model.characteristic_speed(config.sim.arena.R);
  for (std::size_t i = 0; i < state.n_agents; ++i) {
    const double speed = state.v[i].norm();
    if (speed > 0) state.v[i] *= U / speed;
  }
  return state;
}

namespace {

// Agent-steps/s of each of `copies` runs of `config` at once, on `threads` threads each,
// averaged over the copies.
double timed_rate(const RunConfig& config, int copies, int threads, double seconds) {
  engine::ModelParams model = config.sim.model;
  engine::ParticleState initial;
  double skin = config.sim.skin;
  if (const SlurryConfig* slurry = config.slurry()) {
    model = engine::scenario_model(model, slurry->scenario);  // as SlurryRun runs it
    initial = engine::scenario_state(model, slurry->scenario);
    skin = engine::scenario_skin(model);
  } else {
    initial = crowd_timing_state(config);
  }
  const int crowd_interval = config.crowd_interval();  // a slurry's 1 unless it asks
  copies = std::max(1, copies);
  std::vector<double> rates(static_cast<std::size_t>(copies), 0.0);
  // What a copy threw (a blow-up, bad_alloc), rethrown here: nothing may leave a thread.
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(copies));
  {
    std::vector<std::jthread> workers;
    for (int k = 0; k < copies; ++k)
      workers.emplace_back([&, k] {
        const auto i = static_cast<std::size_t>(k);
        try {
          engine::Simulation simulation(model, config.sim.time_step(), initial,
                                        std::max(1, threads), skin, crowd_interval);
          rates[i] = time_one(simulation, seconds);
        } catch (...) {
          errors[i] = std::current_exception();
        }
      });
  }
  for (const std::exception_ptr& error : errors)
    if (error) std::rethrow_exception(error);
  double sum = 0;
  for (double r : rates) sum += r;
  return sum / copies;
}

}  // namespace

double measure_throughput(const RunConfig& config, int concurrent, double seconds) {
  return timed_rate(config, concurrent, 1, seconds);
}

double measure_lone_throughput(const RunConfig& config, int threads, double seconds) {
  return timed_rate(config, 1, threads, seconds);
}

}  // namespace sweep::orchestrator
