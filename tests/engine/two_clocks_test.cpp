// The crowd velocity on its own clock (docs/model.md "Two clocks"): crowd_interval 1 is the
// exact engine bit for bit; with k > 1 the steps between refreshes hold v_c, find every
// contact on the short list, and keep the engine's determinism (threads, resume).

#include <gtest/gtest.h>

#include <cmath>

#include "reference_forces.hpp"
#include "sweep/engine/circular_arena.hpp"
#include "sweep/engine/simulation.hpp"
#include "sweep/engine/state_io.hpp"

namespace {

using sweep::engine::ForceField;
using sweep::engine::ModelParams;
using sweep::engine::ParticleState;
using sweep::engine::Simulation;
using sweep::engine::SimulationParams;
using sweep::engine::Vec2;

SimulationParams crowd(double R_over_d, double Cv) {
  SimulationParams p;
  p.arena.R = R_over_d * p.model.d;
  p.arena.v0 = 0.5;
  p.model.Cv = Cv;
  return p;
}

Simulation start(const SimulationParams& p, int k, int threads = 1) {
  return Simulation(p.model, p.time_step(), sweep::engine::initial_state(p), threads, p.skin, k);
}

// Numbers written by the exact engine for this run, printed with %a: crowd_interval 1 must
// reproduce them bit for bit. First committed from engine v3 before the second clock existed
// (commit 80e06ed's kernel) and matched by k = 1; re-pinned once, for engine v4, whose own
// random draws (random_stream.hpp) place the agents differently.
TEST(TwoClocks, IntervalOneIsTheExactEngineBitForBit) {
  Simulation sim = start(crowd(6, 3), 1);
  sim.advance(3000);
  const ParticleState s = sim.state();
  ASSERT_EQ(s.n_agents, 113u);
  double sx = 0, sy = 0, svx = 0, svy = 0;
  for (std::size_t i = 0; i < s.n_agents; ++i)
    sx += s.r[i].x(), sy += s.r[i].y(), svx += s.v[i].x(), svy += s.v[i].y();
  EXPECT_EQ(sx, 0x1.5d521ad6a73e6p-1);
  EXPECT_EQ(sy, -0x1.899fe92405bap-5);
  EXPECT_EQ(svx, -0x1.07fd3a960f72p+1);
  EXPECT_EQ(svy, 0x1.7a7f42d62aab7p-2);
  EXPECT_EQ(s.r[57], Vec2(0x1.7d6a9381ae395p+0, 0x1.279a2cce055f4p+1));
  EXPECT_EQ(s.v[57], Vec2(-0x1.2029877c36746p-3, 0x1.8b57dbbdfa344p-3));
  EXPECT_EQ(s.r[112], Vec2(0x1.de3af6660a34dp+0, -0x1.4ce5ef0489dcfp+0));
  EXPECT_EQ(s.v[112], Vec2(0x1.5b05d896a3a87p-5, 0x1.ae463641b7af2p-5));
  EXPECT_TRUE(s.vc.empty()) << "an exact run holds no v_c in its state";
}

// Between refreshes the force is the brute-force law with v_c replaced by the last
// refresh's: contacts from the current positions (all of them, after drift), thrust and
// drag from the current velocity.
TEST(TwoClocks, BetweenRefreshesTheDragUsesTheLastRefreshesCrowdVelocity) {
  SimulationParams p = crowd(8, 3);
  const int k = 10;
  Simulation sim = start(p, k);
  sim.advance(2 * k);  // step 20: a refresh
  const ForceField refreshed = sim.last_forces();
  sim.advance(7);  // step 27: held since step 20
  const ForceField held = sim.last_forces();
  ASSERT_EQ(held.crowd_velocity.size(), refreshed.crowd_velocity.size());
  for (std::size_t i = 0; i < held.crowd_velocity.size(); ++i) {
    EXPECT_EQ(held.crowd_velocity[i], refreshed.crowd_velocity[i]) << "agent " << i;
    EXPECT_EQ(held.neighbours[i], refreshed.neighbours[i]) << "agent " << i;
  }
  // The acceleration of step 27 came from the positions of step 27 and the half-step
  // velocity v(t) - a dt/2 that the forces saw.
  ParticleState s = sim.state();
  for (std::size_t i = 0; i < s.n_agents; ++i) s.v[i] -= 0.5 * sim.dt() * s.a[i];
  ModelParams no_drag = p.model;
  no_drag.Cv = 0;
  const ForceField plain = sweep::test::brute_force_forces(no_drag, s);
  double worst = 0, scale = 0;
  for (std::size_t i = 0; i < s.n_agents; ++i) {
    const Vec2 drag = -p.model.Cv * p.model.d * (s.v[i] - refreshed.crowd_velocity[i]);
    worst = std::max(worst, (plain.force[i] + drag - held.force[i]).norm());
    scale = std::max(scale, plain.force[i].norm());
  }
  EXPECT_GT(scale, 10.0) << "the state has contacts";
  EXPECT_LT(worst, 1e-9 * scale);
}

// A refresh recomputes v_c: after the next multiple of k it differs from the held one.
TEST(TwoClocks, TheCrowdVelocityIsRefreshedEveryKSteps) {
  Simulation sim = start(crowd(8, 3), 5);
  sim.advance(5);
  const ForceField a = sim.last_forces();
  sim.advance(4);
  EXPECT_EQ(sim.last_forces().crowd_velocity, a.crowd_velocity);
  sim.advance(1);  // step 10
  const ForceField b = sim.last_forces();
  std::size_t changed = 0;
  for (std::size_t i = 0; i < a.crowd_velocity.size(); ++i)
    changed += a.crowd_velocity[i] != b.crowd_velocity[i];
  EXPECT_GT(changed, a.crowd_velocity.size() / 2);
  // ... and it is the v_c of the state as it stood then (the brute force from the half-step
  // velocities that the refresh saw).
  ParticleState s = sim.state();
  for (std::size_t i = 0; i < s.n_agents; ++i) s.v[i] -= 0.5 * sim.dt() * s.a[i];
  const ForceField exact = sweep::test::brute_force_forces(sim.model(), s);
  for (std::size_t i = 0; i < s.n_agents; ++i)
    EXPECT_LT((exact.crowd_velocity[i] - b.crowd_velocity[i]).norm(), 1e-12) << "agent " << i;
}

// Contacts are found on the short list after the particles drifted up to skin/2 since the
// list was built: no pair within d is missed (agents at high speed, many rebuilds).
TEST(TwoClocks, NoContactIsMissedBetweenRebuildsAtHighSpeed) {
  SimulationParams p = crowd(6, 0);
  p.model.beta = 0;
  p.arena.v0 = 4.0;
  p.dt_per_contact = 40;
  const auto energy = [&](const ParticleState& s) {
    return sweep::test::kinetic_energy(p.model, s) + sweep::test::contact_energy(p.model, s);
  };
  // Without thrust and drag the contact dynamics alone conserve energy, whatever k is; a
  // contact missed for a step would show as a jump (as in the engine's energy test).
  Simulation sim = start(p, 50);
  const double e0 = energy(sim.state());
  double worst = 0;
  for (int block = 0; block < 40; ++block) {
    sim.advance(500);
    worst = std::max(worst, std::abs(energy(sim.state()) - e0) / e0);
  }
  EXPECT_GT(sim.rebuilds(), 100);
  EXPECT_LT(worst, 6e-3);
}

TEST(TwoClocks, ThreadCountDoesNotChangeTheResult) {
  SimulationParams p = crowd(30, 1);  // ~2800 agents: up to 2 threads
  p.arena.density = 3.0;
  Simulation one = start(p, 7, 1), two = start(p, 7, 2), three = start(p, 7, 3);
  ASSERT_EQ(two.threads(), 2);
  for (Simulation* sim : {&one, &two, &three}) sim->advance(100);
  EXPECT_EQ(one.state(), two.state());
  EXPECT_EQ(one.state(), three.state());
}

// Stopped between two refreshes, written to a checkpoint and resumed: the same run.
TEST(TwoClocks, ResumingBetweenRefreshesIsBitwiseIdentical) {
  const SimulationParams p = crowd(8, 3);
  const int k = 20;
  Simulation whole = start(p, k);
  whole.advance(500);
  Simulation first = start(p, k);
  first.advance(253);
  const ParticleState saved =
      sweep::engine::decode_checkpoint(sweep::engine::encode_checkpoint(first.state()));
  ASSERT_EQ(saved.vc.size(), saved.n_agents);
  Simulation resumed(p.model, p.time_step(), saved, 1, p.skin, k);
  resumed.advance(247);
  EXPECT_EQ(resumed.state(), whole.state());
}

// A state without a held v_c (a file, or an exact run's final state) continues with the
// v_c of that state, and keeps the accelerations it carries.
TEST(TwoClocks, AStateWithoutHeldCrowdVelocityGetsItsOwn) {
  const SimulationParams p = crowd(8, 3);
  Simulation exact = start(p, 1);
  exact.advance(103);
  const ParticleState s = exact.state();
  ASSERT_TRUE(s.vc.empty());
  Simulation continued(p.model, p.time_step(), s, 1, p.skin, 10);
  EXPECT_EQ(continued.state().a, s.a);
  const ForceField mine = continued.last_forces();
  ParticleState as_given = s;
  as_given.a.assign(s.size(), Vec2::Zero());
  const ForceField fresh = sweep::engine::compute_forces(p.model, as_given);
  EXPECT_EQ(mine.crowd_velocity, fresh.crowd_velocity);
}

// Holding v_c for 10 steps (10 ms, against the ~10 s on which it relaxes here) moves the
// agents off the exact trajectory, but only a little over 200 steps.
TEST(TwoClocks, AShortHoldIsASmallPerturbationOfTheExactRun) {
  const SimulationParams p = crowd(8, 3);
  Simulation exact = start(p, 1), held = start(p, 10);
  exact.advance(200);
  held.advance(200);
  const ParticleState a = exact.state(), b = held.state();
  double worst = 0;
  for (std::size_t i = 0; i < a.n_agents; ++i) worst = std::max(worst, (a.r[i] - b.r[i]).norm());
  EXPECT_GT(worst, 0.0) << "k = 10 is not the exact engine";
  EXPECT_LT(worst, 1e-3 * p.model.d);
}

}  // namespace
