// The grain contact law beyond the thesis (docs/model.md "Contact damping and friction"):
// restitution of a head-on collision, rolling and sliding down an incline, the energy a
// sliding grain loses (and a rolling one keeps), and a drum with friction resumed bit for bit.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sweep/engine/simulation.hpp"
#include "sweep/engine/slurry.hpp"

namespace {

using namespace sweep::engine;

constexpr double kPi = std::numbers::pi;

// Spin of particle k (0 where the run has no grain contact law, which keeps no spins).
double spin_of(const ParticleState& s, std::size_t k) {
  return k < s.w.size() ? s.w[k] : 0.0;
}

ModelParams grain_model(double e, double mu) {
  ModelParams m = slurry_model();
  m.Cv = 0;  // no fluid: contacts and gravity alone
  m.h = m.d;
  m.gx = m.gy = 0;
  m.restitution = e;
  m.friction = mu;
  return m;
}

// Two grains (or a grain and a wall particle) approaching head-on at `speed` each, until
// they have parted: the ratio of the speeds of separation and approach.
double restitution_of(const ModelParams& model, bool wall) {
  ParticleState s;
  const double d = model.d, speed = 0.1;
  s.r = {Vec2(-0.6 * d, 0), Vec2(0.6 * d, 0)};
  s.v = {Vec2(speed, 0), Vec2(wall ? 0.0 : -speed, 0)};
  s.n_agents = wall ? 1 : 2;
  s.r.push_back(Vec2(0, -20 * d));  // a wall far off: the walls form no arena's ring
  s.v.push_back(Vec2::Zero());
  s.a.assign(3, Vec2::Zero());
  // The dashpot's velocity is the half-step one: e is off by O(dt), 5.6% at e = 0.3 and the
  // default dt = t_c/20 (LIGGGHTS gives the same), 0.3% here.
  Simulation sim(model, model.contact_time() / 200, s, 1, d / 4);
  sim.advance(16000);
  const ParticleState end = sim.state();
  EXPECT_GT((end.r[1] - end.r[0]).norm(), d);  // parted
  EXPECT_EQ(spin_of(end, 0), 0.0);             // head-on: nothing turns
  const double approach = wall ? speed : 2 * speed;
  return (end.v[1] - end.v[0]).x() / approach;
}

TEST(GrainContacts, HeadOnCollisionRestitutesTheChosenE) {
  for (const double e : {0.3, 0.7, 0.95}) {
    EXPECT_NEAR(restitution_of(grain_model(e, 0.5), false), e, 0.01 * e) << "e " << e;
    EXPECT_NEAR(restitution_of(grain_model(e, 0.5), true), e, 0.01 * e) << "wall, e " << e;
  }
  // Friction takes nothing from a head-on collision: without damping it stays elastic.
  EXPECT_NEAR(restitution_of(grain_model(1, 0.5), false), 1.0, 1e-3);
}

// One grain of diameter d resting on a floor of wall particles 1/100 d apart from x = -2 d
// to 6 d, at rest.
ParticleState grain_on_floor(double d) {
  ParticleState s;
  s.r.push_back(Vec2(0, d / 2));
  s.v.push_back(Vec2::Zero());
  s.n_agents = 1;
  for (int k = -200; k <= 600; ++k) {
    s.r.push_back(Vec2(k * d / 100, -d / 2));
    s.v.push_back(Vec2::Zero());
  }
  s.a.assign(s.size(), Vec2::Zero());
  return s;
}

// A grain on a floor of wall particles 1/100 d apart (as flat as a line for the grain, whose
// weight spreads over a few of them), with g tilted by `angle` along +x. Settled first
// (damped), then released: its acceleration along the floor from t1 to t2, and its slip at the
// contact point (v_x + w d/2) over its speed at t2.
struct Descent {
  double acceleration = 0, slip = 0;
};
Descent descend(double angle_deg, double mu) {
  ModelParams model = grain_model(0.3, mu);
  const double d = model.d, theta = angle_deg * kPi / 180;
  ParticleState s = grain_on_floor(d);
  model.gy = -9.81;  // settle onto the floor first
  const double dt = model.contact_time() / 20;
  Simulation settle(model, dt, s, 1, d / 4);
  settle.advance(static_cast<long>(0.01 / dt));
  ParticleState rest = settle.state();
  rest.v[0] = Vec2::Zero();
  rest.w[0] = 0;
  std::fill(rest.a.begin(), rest.a.end(), Vec2::Zero());
  // Undamped from here on: a dashpot on the contacts a rolling grain makes and breaks with
  // the floor's particles would brake it.
  model.restitution = 1;
  model.gx = 9.81 * std::sin(theta);
  model.gy = -9.81 * std::cos(theta);
  Simulation sim(model, dt, rest, 1, d / 4);
  const long steps = static_cast<long>(0.02 / dt);
  sim.advance(steps);
  const double v1 = sim.state().v[0].x(), t1 = sim.time();
  sim.advance(2 * steps);
  const ParticleState end = sim.state();
  return {(end.v[0].x() - v1) / (sim.time() - t1),
          (end.v[0].x() + spin_of(end, 0) * d / 2) / end.v[0].x()};
}

TEST(GrainContacts, GrainOnAnInclineRollsBelowTheFrictionLimitAndSlidesAbove) {
  const double g = 9.81, mu = 0.2;
  // A sphere (I = m d^2/10) rolls without slipping while the friction it needs,
  // (2/7) m g sin(theta), stays below mu m g cos(theta): tan(theta) < 7/2 mu = 0.7 (35 deg).
  const Descent rolls = descend(25, mu);
  EXPECT_NEAR(rolls.acceleration, 5.0 / 7 * g * std::sin(25 * kPi / 180), 0.03 * g);
  EXPECT_LT(std::abs(rolls.slip), 0.02);
  // Above it the contact slides: a = g (sin - mu cos), and the grain spins slower than it rolls.
  const Descent slides = descend(45, mu);
  const double s45 = std::sin(45 * kPi / 180);
  EXPECT_NEAR(slides.acceleration, g * (s45 - mu * s45), 0.03 * g);
  EXPECT_GT(slides.slip, 0.2);
  // Without friction nothing turns it: the thesis' frictionless grain slides at g sin(theta).
  const Descent free = descend(25, 0);
  EXPECT_NEAR(free.acceleration, g * std::sin(25 * kPi / 180), 0.03 * g);
  EXPECT_NEAR(free.slip, 1.0, 1e-9);
}

// A grain on the level floor given speed v0 along it and spin w0, no damping: speed and
// kinetic energy (translation and rotation) after 30 ms over their start.
struct Roll {
  double speed = 0, energy = 0;
};
Roll roll(double v0, double w0, double mu) {
  ModelParams model = grain_model(0.3, mu);
  const double d = model.d;
  model.gy = -9.81;
  ParticleState s = grain_on_floor(d);
  const double dt = model.contact_time() / 20;
  Simulation settle(model, dt, s, 1, d / 4);
  settle.advance(static_cast<long>(0.01 / dt));
  ParticleState start = settle.state();
  start.v[0] = Vec2(v0, 0);
  start.w[0] = w0;
  start.springs.clear();
  std::fill(start.a.begin(), start.a.end(), Vec2::Zero());
  model.restitution = 1;  // from here on only friction can take energy
  const double I = model.m * d * d / 10;
  const auto energy = [&](const ParticleState& p) {
    return 0.5 * model.m * p.v[0].squaredNorm() + 0.5 * I * spin_of(p, 0) * spin_of(p, 0);
  };
  Simulation sim(model, dt, start, 1, d / 4);
  sim.advance(static_cast<long>(0.03 / dt));
  const ParticleState end = sim.state();
  return {end.v[0].x() / v0, energy(end) / energy(start)};
}

TEST(GrainContacts, EnergyIsLostOnlyWhereTheContactSlides) {
  const double v0 = 0.1, r = slurry_model().d / 2;
  // Thrown without spin, it slides until it rolls at 5/7 v0: friction has taken 2/7 of its
  // energy (the textbook result for a sphere).
  const Roll thrown = roll(v0, 0, 0.3);
  EXPECT_NEAR(thrown.speed, 5.0 / 7, 0.01);
  EXPECT_NEAR(thrown.energy, 5.0 / 7, 0.01);
  // Already rolling, nothing slides: it keeps its speed and energy.
  const Roll rolling = roll(v0, -v0 / r, 0.3);
  EXPECT_NEAR(rolling.speed, 1.0, 0.005);
  EXPECT_NEAR(rolling.energy, 1.0, 0.005);
  // Frictionless, it slides on unchanged.
  const Roll free = roll(v0, 0, 0);
  EXPECT_NEAR(free.speed, 1.0, 0.005);
  EXPECT_NEAR(free.energy, 1.0, 0.005);
}

TEST(GrainContacts, DrumWithFrictionResumesBitIdentically) {
  ModelParams model = slurry_model();
  model.restitution = 0.5;
  model.friction = 0.5;
  model.wall_friction = 0.8;
  DrumParams drum;
  drum.D = 0.06;
  drum.rpm = 30;
  SlurryControl control;
  control.steady_state = false;
  control.steady.min_turns = 0.1;
  control.samples_per_turn = 20;
  control.delta_blocks = 4;
  SlurryRun whole(model, drum, control);
  while (!whole.advance(5)) {
  }
  const SlurryResult a = whole.result();
  ASSERT_FALSE(a.final_state.springs.empty());  // contacts carry springs, grains turn
  double spin = 0;
  for (std::size_t k = 0; k < a.final_state.n_agents; ++k)
    spin += std::abs(spin_of(a.final_state, k));
  EXPECT_GT(spin, 0.0);
  SlurryRun first(model, drum, control);
  first.advance(7);
  SlurryRun second = SlurryRun::resume(model, drum, control, first.checkpoint());
  while (!second.advance(1)) {
  }
  const SlurryResult b = second.result();
  EXPECT_TRUE(a.final_state == b.final_state);  // positions, velocities, spins, springs
  EXPECT_EQ(a.depth.velocity, b.depth.velocity);
  EXPECT_EQ(a.drum_metrics.wall_follow, b.drum_metrics.wall_follow);
  // Friction is refused with a second clock (the contact pass runs every step).
  ModelParams crowd = grain_model(0.5, 0.5);
  ParticleState two;
  two.r = {Vec2(0, 0), Vec2(crowd.d, 0)};
  two.v.assign(2, Vec2::Zero());
  two.a.assign(2, Vec2::Zero());
  two.n_agents = 2;
  EXPECT_THROW(Simulation(crowd, 1e-5, two, 1, crowd.d, 20), ParameterError);
}

}  // namespace
