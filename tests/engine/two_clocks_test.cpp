// The crowd velocity on its own clock (docs/model.md "Two clocks"): crowd_interval 1 is the
// exact engine bit for bit; with k > 1 the steps between refreshes hold v_c, find every
// contact on the short list, and keep the engine's determinism (threads, resume).

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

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

// Sums over the agents of x, y, vx, vy, in agent order: four numbers that pin a state.
std::array<double, 4> agent_sums(const ParticleState& s) {
  std::array<double, 4> sum = {0, 0, 0, 0};
  for (std::size_t i = 0; i < s.n_agents; ++i)
    sum[0] += s.r[i].x(), sum[1] += s.r[i].y(), sum[2] += s.v[i].x(), sum[3] += s.v[i].y();
  return sum;
}

// The largest distance between an agent's positions in two states of the same crowd.
double largest_distance(const ParticleState& a, const ParticleState& b) {
  double largest = 0;
  for (std::size_t i = 0; i < a.n_agents; ++i)
    largest = std::max(largest, (a.r[i] - b.r[i]).norm());
  return largest;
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
  const auto [sx, sy, svx, svy] = agent_sums(s);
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

// The skin decides only when the bins and lists are rebuilt, and so the order of the sums:
// at 0.1 m and at 0.4 m a fast crowd follows the same trajectory but for round-off (grown
// by the chaos of the contacts), exact and held alike. A contact list that reached too
// short misses contacts: reaching d + skin/2 instead of d + skin moved agents by 0.3 m here.
TEST(TwoClocks, TheSkinChangesTheTrajectoryOnlyByRoundOff) {
  for (const int k : {1, 20}) {
    SimulationParams p = crowd(12, 3);
    p.arena.v0 = 2.0;
    std::vector<ParticleState> end;
    for (const double skin : {0.1, 0.4}) {
      p.skin = skin;
      Simulation sim = start(p, k);
      sim.advance(1000);
      EXPECT_GE(sim.rebuilds(), 5) << "skin " << skin << ", k = " << k;
      end.push_back(sim.state());
    }
    const double worst = largest_distance(end[0], end[1]);
    EXPECT_GT(worst, 0.0) << "k = " << k << ": the sums' order should differ";
    EXPECT_LT(worst, 1e-6) << "k = " << k;  // 4e-9 (k = 1) and 7e-9 m (k = 20) measured
  }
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

// The steps between refreshes on two threads, through calls that end inside a stretch,
// rebuilds inside stretches, a change of thread count and a resume between refreshes:
// numbers printed with %a from the engine before stretches ran in one hand-off (commit
// bb8f576, where each step was its own hand-off), at 1, 2 and 3 threads alike.
void expect_pinned_stretches(const ParticleState& s) {
  ASSERT_EQ(s.n_agents, 2121u);
  const auto [sx, sy, svx, svy] = agent_sums(s);
  EXPECT_EQ(sx, -0x1.23d1eddffb418p+1);
  EXPECT_EQ(sy, 0x1.5a99a0bf31148p+4);
  EXPECT_EQ(svx, 0x1.1372277ec5a5p+5);
  EXPECT_EQ(svy, 0x1.302503b87df93p+6);
  EXPECT_EQ(s.r[1000], Vec2(0x1.7cd1e7d7ac661p+3, 0x1.7ea1991c11144p+1));
  EXPECT_EQ(s.v[1000], Vec2(0x1.51adf8ed20552p-1, -0x1.a484e00577e73p+0));
  EXPECT_EQ(s.vc[1000], Vec2(0x1.dd0b79507dfbcp-4, -0x1.02f3878003969p-3));
  EXPECT_EQ(s.r[2120], Vec2(-0x1.415c28255ae76p+3, 0x1.fcc367a91a3b3p+0));
  EXPECT_EQ(s.v[2120], Vec2(-0x1.3e81a13d17ddap+0, 0x1.51402a6f7d671p+0));
  EXPECT_EQ(s.vc[2120], Vec2(-0x1.13f59a3a6d1a8p-5, 0x1.db53e84e46315p-3));
}

TEST(TwoClocks, StretchesOnTwoThreadsReproduceTheEngineBitForBit) {
  SimulationParams p = crowd(30, 1);
  p.arena.density = 3.0;
  p.arena.v0 = 2.0;  // fast enough for rebuilds inside stretches
  const int k = 7;
  const std::vector<long> chunks = {1, 6, 13, 80, 200};  // calls end at steps 1, 7, 20, 100
  Simulation two = start(p, k, 2);
  ASSERT_EQ(two.threads(), 2);
  for (long chunk : chunks) two.advance(chunk);
  EXPECT_GE(two.rebuilds(), 10);
  expect_pinned_stretches(two.state());

  Simulation switched = start(p, k, 2);  // two threads, then one, then three
  for (std::size_t c = 0; c < chunks.size(); ++c) {
    if (c == 2) switched.set_threads(1);
    if (c == 3) switched.set_threads(3);
    switched.advance(chunks[c]);
  }
  expect_pinned_stretches(switched.state());

  Simulation first = start(p, k, 2);
  first.advance(20);  // stopped inside a stretch (the next refresh is step 21)
  const ParticleState saved =
      sweep::engine::decode_checkpoint(sweep::engine::encode_checkpoint(first.state()));
  Simulation resumed(p.model, p.time_step(), saved, 2, p.skin, k);
  resumed.advance(280);
  expect_pinned_stretches(resumed.state());
}

// A NaN that appears in a step between refreshes (here from a held v_c) reaches the
// positions in that stretch's drift and must stop the run there, on every thread.
TEST(TwoClocks, ANonFiniteHeldCrowdVelocityStopsTheRunInItsStretch) {
  SimulationParams p = crowd(30, 1);
  p.arena.density = 3.0;
  const int k = 7;
  Simulation sim = start(p, k, 2);
  sim.advance(15);  // steps 16 .. 20 hold the v_c of step 14
  ParticleState s = sim.state();
  s.vc[0] = Vec2(std::nan(""), 0.0);
  Simulation poisoned(p.model, p.time_step(), s, 2, p.skin, k);
  ASSERT_EQ(poisoned.threads(), 2);
  EXPECT_THROW(poisoned.advance(3), sweep::engine::BlowUpError);
}

// Refreshes fall on the steps that are multiples of k, below zero too (a state's step is
// whatever its file says).
TEST(TwoClocks, RefreshesFallOnMultiplesOfTheIntervalBelowZeroToo) {
  const SimulationParams p = crowd(8, 3);
  const int k = 7;
  Simulation sim = start(p, k);
  sim.advance(10);
  ParticleState s = sim.state();
  s.step = -3;
  Simulation held(p.model, p.time_step(), s, 1, p.skin, k);
  held.advance(2);  // steps -2 and -1 hold v_c
  EXPECT_EQ(held.state().vc, s.vc);
  Simulation refreshed(p.model, p.time_step(), s, 1, p.skin, k);
  refreshed.advance(3);  // and step 0, in the same call, refreshes it
  EXPECT_NE(refreshed.state().vc, s.vc);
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
  const double worst = largest_distance(exact.state(), held.state());
  EXPECT_GT(worst, 0.0) << "k = 10 is not the exact engine";
  EXPECT_LT(worst, 1e-3 * p.model.d);
}

}  // namespace
