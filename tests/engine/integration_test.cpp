// The integrator: energy conservation without thrust and drag, confinement, determinism,
// thread-count independence and bitwise continuation.

#include <gtest/gtest.h>

#include <cmath>

#include "reference_forces.hpp"
#include "sweep/engine/circular_arena.hpp"
#include "sweep/engine/simulation.hpp"

namespace {

using sweep::engine::ModelParams;
using sweep::engine::ParticleState;
using sweep::engine::Simulation;
using sweep::engine::SimulationParams;
using sweep::engine::Vec2;

SimulationParams small_arena(double R_over_d, double v0) {
  SimulationParams p;
  p.arena.R = R_over_d * p.model.d;
  p.arena.v0 = v0;
  return p;
}

TEST(VelocityVerlet, ConservesEnergyWithoutThrustAndDragOver1e5Steps) {
  SimulationParams p = small_arena(6, 1.0);
  p.model.beta = 0;
  p.model.Cv = 0;
  p.dt_per_contact = 40;
  Simulation sim(p.model, p.time_step(), sweep::engine::initial_state(p));
  auto energy = [&](const ParticleState& s) {
    return sweep::test::kinetic_energy(p.model, s) + sweep::test::contact_energy(p.model, s);
  };
  const double e0 = energy(sim.state());
  double worst = 0;
  for (int block = 0; block < 100; ++block) {
    sim.advance(1000);
    worst = std::max(worst, std::abs(energy(sim.state()) - e0) / e0);
  }
  EXPECT_EQ(sim.step(), 100000);
  // At dt = t_contact/40 a contact's energy error is O((pi/40)^2) ~ 0.6% of what is stored
  // in it; the errors of successive collisions wander but do not add up to a drift. (Seeds
  // and round-off orders give 0.15..0.2% here; at t_contact/20 they give 0.6..2.6%.)
  EXPECT_LT(worst, 6e-3) << "largest relative energy error over 1e5 steps";
}

TEST(VelocityVerlet, EnergyErrorShrinksAsDtSquared) {
  // Over a short time (before chaos lets the trajectories part), summed over seeds.
  SimulationParams p = small_arena(5, 2.0);
  p.arena.density = 3.5;
  p.model.beta = 0;
  p.model.Cv = 0;
  auto error_at = [&](double dt) {
    double total = 0;
    for (std::uint64_t seed : {1, 2, 3}) {
      p.arena.seed = seed;
      Simulation sim(p.model, dt, sweep::engine::initial_state(p));
      const auto e = [&](const ParticleState& s) {
        return sweep::test::kinetic_energy(p.model, s) + sweep::test::contact_energy(p.model, s);
      };
      const double e0 = e(sim.state());
      double worst = 0;
      const long steps = std::lround(0.3 / dt);
      for (long k = 0; k < steps; k += 10) {
        sim.advance(10);
        worst = std::max(worst, std::abs(e(sim.state()) - e0) / e0);
      }
      total += worst;
    }
    return total;
  };
  // A quarter of the step: 16x smaller if second order, 4x if only first order.
  const double coarse = error_at(1e-3), fine = error_at(2.5e-4);
  EXPECT_GT(coarse / fine, 9.0);
  EXPECT_LT(coarse / fine, 25.0);
}

TEST(Confinement, NoAgentLeavesTheArenaAtHighSpeed) {
  SimulationParams p = small_arena(6, 15.0);  // 15 m/s into a wall of soft disks
  p.model.Cv = 0;
  Simulation sim(p.model, p.time_step(), sweep::engine::initial_state(p));
  for (int k = 0; k < 40; ++k) {
    ASSERT_NO_THROW(sim.advance(500));
    const ParticleState s = sim.state();
    for (std::size_t i = 0; i < s.n_agents; ++i)
      ASSERT_LT(s.r[i].norm(), p.arena.R) << "agent " << i << " at step " << sim.step();
  }
}

TEST(Determinism, SameSeedSameRunAndThreadCountDoesNotMatter) {
  // Large enough (6,900 particles) that three threads are really used.
  SimulationParams p = small_arena(45, 0.3);
  p.model.Cv = 0.5;
  Simulation one(p.model, p.time_step(), sweep::engine::initial_state(p), 1);
  Simulation again(p.model, p.time_step(), sweep::engine::initial_state(p), 1);
  Simulation two(p.model, p.time_step(), sweep::engine::initial_state(p), 2);
  Simulation three(p.model, p.time_step(), sweep::engine::initial_state(p), 3);
  ASSERT_EQ(two.threads(), 2);
  ASSERT_EQ(three.threads(), 3);
  for (Simulation* sim : {&one, &again, &two, &three}) sim->advance(1000);
  EXPECT_EQ(one.state(), again.state());
  EXPECT_EQ(one.state(), two.state());
  EXPECT_EQ(one.state(), three.state());
  EXPECT_GT(one.rebuilds(), 1);  // the bins were rebuilt along the way
}

TEST(Determinism, SmallSystemsUseFewerThreadsThanAsked) {
  SimulationParams p = small_arena(10, 0.3);  // ~450 particles: a hand-off costs more
  Simulation sim(p.model, p.time_step(), sweep::engine::initial_state(p), 4);
  EXPECT_EQ(sim.threads(), 1);
}

TEST(Determinism, ContinuingFromAStateCopyIsBitwiseIdentical) {
  SimulationParams p = small_arena(8, 0.5);
  Simulation straight(p.model, p.time_step(), sweep::engine::initial_state(p));
  straight.advance(1500);
  Simulation resumed(p.model, p.time_step(), straight.state());
  straight.advance(2500);
  resumed.advance(2500);
  EXPECT_EQ(straight.state(), resumed.state());
}

TEST(Simulation, BlowUpIsReportedNotHidden) {
  SimulationParams p = small_arena(4, 5.0);
  // dt twice the contact time: the integration is unstable and agents burst through.
  Simulation sim(p.model, 2 * p.model.contact_time(), sweep::engine::initial_state(p));
  EXPECT_THROW(sim.advance(5000), std::runtime_error);
}

TEST(Simulation, ANonFinitePositionStopsTheRunAtOnce) {
  SimulationParams p = small_arena(4, 5.0);
  ParticleState state = sweep::engine::initial_state(p);
  state.a.assign(state.size(), Vec2::Zero());
  state.a[0] = Vec2(std::nan(""), 0.0);  // as if the last force evaluation had failed
  Simulation sim(p.model, p.time_step(), state);
  // The NaN reaches the position in the first drift and must trigger the check then, not
  // whenever the other agents next move far enough for a rebuild.
  EXPECT_THROW(sim.advance(1), sweep::engine::BlowUpError);
}

}  // namespace
