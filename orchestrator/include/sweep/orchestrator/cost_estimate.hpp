#pragma once
// What runs cost, in agent-steps (agents x time steps), and the engine's measured speed,
// for the dry run's estimate and for ETAs.

#include "sweep/orchestrator/run_config.hpp"
#include "sweep/orchestrator/run_graph.hpp"

namespace sweep::orchestrator {

struct RunCost {
  double agents = 0;
  double expected_sim_time_s = 0;  ///< steady state met at its first chance, then measured
  double max_sim_time_s = 0;       ///< the steady-state cap reached, then measured
  double dt_s = 0;
  double expected_particle_steps() const { return agents * expected_sim_time_s / dt_s; }
  double max_particle_steps() const { return agents * max_sim_time_s / dt_s; }
};
RunCost run_cost(const RunConfig& config);

/// Agent-steps per second of one engine thread on `config`'s system, measured by running
/// it from its initial state for about `seconds` of wall time.
double measure_throughput(const RunConfig& config, double seconds = 0.3);

}  // namespace sweep::orchestrator
