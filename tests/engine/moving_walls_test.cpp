// Body force and rotating walls: free fall, the drag's terminal speed, walls that rotate
// rigidly, and a particle carried along by a rotating wall through the crowd average.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>

#include "sweep/engine/simulation.hpp"

namespace {

using sweep::engine::ModelParams;
using sweep::engine::ParticleState;
using sweep::engine::Simulation;
using sweep::engine::Vec2;

// Slurry-like grain: 5 mm, 0.164 g, stiff enough for a bed of a few hundred grains.
ModelParams grain() {
  ModelParams m;
  m.d = 5e-3;
  m.m = 1.636e-4;
  m.kn = 2e3;
  m.beta = 0;
  m.h = 5 * m.d;
  m.Cv = 0;
  return m;
}

ParticleState lone_particle(Vec2 r, Vec2 v) {
  ParticleState s;
  s.r = {r};
  s.v = {v};
  s.a = {Vec2::Zero()};
  s.n_agents = 1;
  return s;
}

// A ring of `count` wall particles on radius `radius` after one lone agent at `agent`.
ParticleState agent_in_ring(Vec2 agent, double radius, int count) {
  ParticleState s = lone_particle(agent, Vec2::Zero());
  for (int k = 0; k < count; ++k) {
    const double phi = 2 * std::numbers::pi * k / count;
    s.r.emplace_back(radius * std::cos(phi), radius * std::sin(phi));
    s.v.emplace_back(Vec2::Zero());
    s.a.emplace_back(Vec2::Zero());
  }
  return s;
}

TEST(BodyForce, FreeFallIsExactParabola) {
  ModelParams m = grain();
  m.gx = 0.5;
  m.gy = -9.81;
  const Vec2 r0(0.01, 0.2), v0(0.3, 1.0);
  const double dt = 1e-4;
  Simulation sim(m, dt, lone_particle(r0, v0));
  sim.advance(5000);
  const double t = sim.time();
  const Vec2 g(m.gx, m.gy);
  const ParticleState s = sim.state();
  // Velocity Verlet integrates a constant force exactly.
  const Vec2 r_exact = r0 + v0 * t + 0.5 * g * t * t;
  const Vec2 v_exact = v0 + g * t;
  EXPECT_NEAR((s.r[0] - r_exact).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s.v[0] - v_exact).norm(), 0.0, 1e-12);
}

TEST(BodyForce, LoneGrainReachesTheDragTerminalSpeed) {
  // Alone (fewer than 2 neighbours) v_c = 0, so m dv/dt = m g - Cv d v:
  // v(t) = (m g / (Cv d)) (1 - exp(-t Cv d / m)).
  ModelParams m = grain();
  m.gy = -9.81;
  m.Cv = 0.02;
  const double tau = m.m / (m.Cv * m.d);
  const double dt = 1e-4;
  Simulation sim(m, dt, lone_particle(Vec2::Zero(), Vec2::Zero()));
  sim.advance(static_cast<long>(std::lround(tau / dt)));
  const double t = sim.time();
  const double v_exact = m.gy * tau * (1 - std::exp(-t / tau));
  // Forces at the half-step velocity lag by a dt/2: the approach is first order in dt/tau
  // (per step v gains a dt (1 - dt/(4 tau)) instead of a dt (1 - dt/(2 tau))).
  EXPECT_NEAR(sim.state().v[0].y(), v_exact, 0.5 * (dt / tau) * std::abs(v_exact));
  // The terminal speed itself (a = 0) is exact.
  sim.advance(static_cast<long>(std::lround(40 * tau / dt)));
  EXPECT_NEAR(sim.state().v[0].y(), m.gy * tau, 1e-9 * m.gy * tau * -1);
}

// With every clock of the crowd velocity (crowd_interval, threads): the walls turn in the
// drift of each kind of step (a refresh's, one between refreshes, a call's first), and on
// two threads each thread turns those among its slots. Two threads take >= 2000 particles:
// a ring of 2500 walls one diameter apart.
class RotatingWallsClock : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(RotatingWallsClock, RotateRigidlyWithVelocityOmegaCrossR) {
  const auto [crowd_interval, threads] = GetParam();
  ModelParams m = grain();
  m.wall_omega = 0.7;
  const int walls = threads > 1 ? 2500 : 200;
  const double radius = std::max(0.1 + m.d / 2, walls * m.d / (2 * std::numbers::pi));
  const double dt = 1e-4;
  const ParticleState start = agent_in_ring(Vec2::Zero(), radius, walls);
  Simulation sim(m, dt, start, threads, sweep::engine::SimulationParams{}.skin, crowd_interval);
  ASSERT_EQ(sim.threads(), threads);
  const long steps = 6000;
  for (long chunk : {3L, 1996L, 4001L}) sim.advance(chunk);
  const ParticleState s = sim.state();
  const double angle = m.wall_omega * dt * static_cast<double>(steps);
  const double c = std::cos(angle), sn = std::sin(angle);
  double worst_position = 0, worst_velocity = 0;
  for (std::size_t k = 1; k < s.size(); ++k) {
    const Vec2 p0 = start.r[k];
    const Vec2 exact(c * p0.x() - sn * p0.y(), sn * p0.x() + c * p0.y());
    worst_position = std::max(worst_position, (s.r[k] - exact).norm());
    const Vec2 v_exact = m.wall_omega * Vec2(-s.r[k].y(), s.r[k].x());
    worst_velocity = std::max(worst_velocity, (s.v[k] - v_exact).norm());
  }
  EXPECT_LT(worst_position, 1e-12 * radius);
  EXPECT_LT(worst_velocity, 1e-12 * radius * m.wall_omega);
}

INSTANTIATE_TEST_SUITE_P(CrowdInterval, RotatingWallsClock,
                         ::testing::Values(std::tuple{1, 1}, std::tuple{7, 1}, std::tuple{7, 2}));

// The grain at rest just inside the ring, half a diameter from the wall centres' circle.
double carried_angle(double omega, double* vtheta_over_wall_speed) {
  ModelParams m = grain();
  m.Cv = 0.02;
  m.wall_omega = omega;
  const double radius = 0.1 + m.d / 2, dt = 1e-4;
  Simulation sim(m, dt, agent_in_ring(Vec2(0, -(radius - m.d)), radius, 252));
  sim.advance(30000);  // 3 s, about 6 drag times m/(Cv d)
  const ParticleState s = sim.state();
  const Vec2 r = s.r[0], v = s.v[0];
  if (vtheta_over_wall_speed)
    *vtheta_over_wall_speed = (r.x() * v.y() - r.y() * v.x()) / r.norm() / (omega * radius);
  return std::atan2(r.y(), r.x()) + std::numbers::pi / 2;  // 0 at the start (the bottom)
}

TEST(RotatingWalls, CarryARestingGrainAlongThroughTheCrowdAverage) {
  double ratio = 0;
  const double turned = carried_angle(0.5, &ratio);
  // The drag pulls the grain toward v_c, the Gaussian mean of the wall velocities around
  // it: it follows the drum, a little slower than the wall centres (walls lie beyond it).
  EXPECT_GT(turned, 0.5);  // rad; the walls turned 1.5 rad
  EXPECT_GT(ratio, 0.6);
  EXPECT_LT(ratio, 1.05);
  // Counter-check: with the drum at rest the grain stays put.
  EXPECT_NEAR(carried_angle(0.0, nullptr), 0.0, 1e-12);
}

TEST(RotatingWalls, ResumeFromStateIsBitIdentical) {
  ModelParams m = grain();
  m.Cv = 0.02;
  m.gy = -9.81;
  m.wall_omega = 1.3;
  const double radius = 0.1 + m.d / 2, dt = 1e-4;
  const ParticleState start = agent_in_ring(Vec2(0, -(radius - m.d)), radius, 252);
  Simulation whole(m, dt, start);
  whole.advance(4000);
  Simulation first(m, dt, start);
  first.advance(1500);
  Simulation second(m, dt, first.state());
  second.advance(2500);
  EXPECT_TRUE(whole.state() == second.state());
}

}  // namespace
