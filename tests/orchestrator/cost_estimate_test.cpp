// What a run costs, against numbers worked out by hand from the definition: agent-steps =
// agents x simulated time / dt, the simulated time being the steady-state rule's earliest
// pass (or its cap) plus the measurement window.

#include "sweep/orchestrator/graph/cost_estimate.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sweep/engine/circular_arena.hpp"

namespace sweep::orchestrator {
namespace {

RunConfig crowd(int agents, double dt) {
  RunConfig config;
  config.sim.arena.N = agents;
  config.sim.dt = dt;
  config.control().steady.min_time = 2;
  config.control().steady.window = 3;
  config.control().steady.max_time = 20;
  config.control().measurement_time = 5;
  return config;
}

TEST(CostEstimate, CrowdRunWaitingForASteadyState) {
  const RunCost cost = run_cost(crowd(100, 1e-3));
  EXPECT_EQ(cost.agents, 100);
  EXPECT_DOUBLE_EQ(cost.dt_s, 1e-3);
  // Two 3 s windows after 2 s: the rule passes at 6 s at the earliest; 5 s measured.
  EXPECT_DOUBLE_EQ(cost.expected_sim_time_s, 11);
  EXPECT_DOUBLE_EQ(cost.max_sim_time_s, 25);  // the 20 s cap, then 5 s measured
  EXPECT_DOUBLE_EQ(cost.expected_particle_steps(), 100 * 11 / 1e-3);  // 1.1e6
  EXPECT_DOUBLE_EQ(cost.max_particle_steps(), 100 * 25 / 1e-3);       // 2.5e6

  RunConfig late = crowd(100, 1e-3);
  late.control().steady.min_time = 10;  // later than two windows: min_time decides
  EXPECT_DOUBLE_EQ(run_cost(late).expected_sim_time_s, 15);
  late.control().steady.max_time = 4;  // a cap before the windows fill: they decide
  EXPECT_DOUBLE_EQ(run_cost(late).max_sim_time_s, 15);
}

TEST(CostEstimate, FixedEquilibrationAndSlurryRuns) {
  RunConfig fixed = crowd(50, 2e-3);
  fixed.control().wait_for_steady = false;
  fixed.control().equilibration_time = 1;
  const RunCost cost = run_cost(fixed);
  EXPECT_DOUBLE_EQ(cost.expected_sim_time_s, 6);
  EXPECT_DOUBLE_EQ(cost.max_sim_time_s, 6);
  EXPECT_DOUBLE_EQ(cost.expected_particle_steps(), 50 * 6 / 2e-3);  // 1.5e5

  RunConfig slurry = crowd(200, 1e-4);
  SlurryConfig grains_config;
  engine::DrumParams drum;
  drum.N = 200;   // grains, as the scenario gives them
  drum.rpm = 30;  // a turn in 2 s
  grains_config.scenario = drum;
  grains_config.control.steady.min_turns = 0.5;
  grains_config.control.steady.window_turns = 0.5;  // first test after two windows: 1 turn
  grains_config.control.steady.max_turns = 3;
  grains_config.control.measurement_turns = 2.5;
  slurry.scenario = grains_config;
  const RunCost grains = run_cost(slurry);
  EXPECT_DOUBLE_EQ(grains.expected_sim_time_s, 7);                     // (1 + 2.5) turns
  EXPECT_DOUBLE_EQ(grains.max_sim_time_s, 11);                         // (3 + 2.5) turns
  EXPECT_DOUBLE_EQ(grains.expected_particle_steps(), 200 * 7 / 1e-4);  // 1.4e7
}

// The dry run times a crowd moving as a running one does (0.5-1.2 U), not at the slow
// initial v0: how often the bins are rebuilt follows the speed.
TEST(CostEstimate, TheTimedCrowdMovesAtItsSpeedScale) {
  RunConfig config = crowd(300, 1e-3);
  config.sim.arena.R = 5;
  config.sim.model.beta = 0.04;  // U = sqrt(beta R) = sqrt(0.2) m/s
  const engine::ParticleState initial = engine::initial_state(config.sim);
  const engine::ParticleState timed = crowd_timing_state(config);
  ASSERT_EQ(timed.size(), initial.size());
  for (std::size_t i = 0; i < timed.n_agents; ++i) {
    EXPECT_NEAR(timed.v[i].norm(), std::sqrt(0.2), 1e-12) << i;
    EXPECT_NEAR(timed.v[i].normalized().dot(initial.v[i].normalized()), 1, 1e-12) << i;
    EXPECT_EQ(timed.r[i], initial.r[i]);
  }
  for (std::size_t i = timed.n_agents; i < timed.size(); ++i) EXPECT_EQ(timed.v[i].norm(), 0);
  // Two copies at once, one thread each: a rate per thread.
  const double rate = measure_throughput(config, 2, 0.05);
  EXPECT_GT(rate, 1e4);
  EXPECT_LT(rate, 1e10);
}

}  // namespace
}  // namespace sweep::orchestrator
