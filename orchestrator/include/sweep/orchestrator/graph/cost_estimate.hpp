#pragma once
// What runs cost, in agent-steps (agents x time steps), and the engine's measured speed,
// for the dry run's estimate and for ETAs.

#include "sweep/engine/particle_state.hpp"
#include "sweep/orchestrator/config/run_config.hpp"
#include "sweep/orchestrator/graph/run_graph.hpp"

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

/// Agent-steps per second of one engine thread on `config`'s system while `concurrent`
/// copies of it run at once, one thread each (a study's --jobs share the memory bus and the
/// caches), measured for about `seconds` of wall time. A crowd system starts from its initial
/// positions with every agent moving at the speed scale U = sqrt(beta R) in its random
/// direction: a running crowd moves at 0.5-1.2 U, and how often the cell bins are rebuilt
/// (a particle moved skin/2) follows the speed, while the initial v0 is slower.
double measure_throughput(const RunConfig& config, int concurrent = 1, double seconds = 0.3);

/// Agent-steps per second of one run of `config` alone on `threads` threads (the engine's
/// own speed-up, at most one thread per 1000 particles), measured as measure_throughput is:
/// what a study's last chain gets when the thread pool lends it the idle threads.
double measure_lone_throughput(const RunConfig& config, int threads, double seconds = 0.3);

/// The crowd state measure_throughput times: `config`'s initial positions, every agent at
/// speed U = sqrt(beta R) in its initial direction.
engine::ParticleState crowd_timing_state(const RunConfig& config);

}  // namespace sweep::orchestrator
