// The sweep side of scripts/peer_liggghts.sh: the same cases as the LIGGGHTS inputs the
// script writes, with the engine's own code, and the drum's observables of a LIGGGHTS dump
// measured by that same code (so that the two codes differ only in their dynamics).
//
//   sweep_peer collision E MU WALL        restitution of a head-on collision at 0.1 m/s
//   sweep_peer incline ANGLE MU           acceleration down the floor and slip, 20..60 ms
//   sweep_peer drum-data FILE CASE        the settled drum as a LIGGGHTS data file
//   sweep_peer drum-run CASE              runs the drum: its observables and its speed
//   sweep_peer drum-measure DUMP CASE     the observables of a LIGGGHTS dump of that drum
//
// CASE is "SEED MU MU_WALL E FR D EQ_TURNS MEASURE_TURNS": grains of the slurry defaults
// (5 mm, 2500 kg/m^3 spheres, kn = 1000 N/m, kt = 2/7 kn) without the fluid (Cv = 0: LIGGGHTS
// has no such drag), a drum of diameter D half full, touching wall particles, at Froude FR.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "sweep/engine/simulation.hpp"
#include "sweep/engine/slurry.hpp"

namespace {

using namespace sweep::engine;

ModelParams law(double e, double mu, double mu_wall) {
  ModelParams m = slurry_model();
  m.Cv = 0;
  m.restitution = e;
  m.friction = mu;
  m.wall_friction = mu_wall;
  return m;
}

double time_step(const ModelParams& m) {
  return m.contact_time() / 20;
}

int collision(double e, double mu, bool wall) {
  ModelParams model = law(e, mu, mu);
  model.gy = 0;
  model.h = model.d;
  const double d = model.d, speed = 0.1;
  ParticleState s;
  s.r = {Vec2(-0.6 * d, 0), Vec2(0.6 * d, 0), Vec2(0, -20 * d)};
  s.v = {Vec2(speed, 0), Vec2(wall ? 0.0 : -speed, 0), Vec2::Zero()};
  s.n_agents = wall ? 1 : 2;
  s.a.assign(3, Vec2::Zero());
  Simulation sim(model, time_step(model), s, 1, d / 4);
  sim.advance(2000);
  const ParticleState end = sim.state();
  std::printf("restitution %.6f\n", (end.v[1] - end.v[0]).x() / (wall ? speed : 2 * speed));
  return 0;
}

int incline(double angle_deg, double mu) {
  ModelParams model = law(1, mu, mu);  // undamped: a dashpot would brake the rolling grain
  model.h = model.d;
  const double d = model.d, theta = angle_deg * std::numbers::pi / 180, dt = time_step(model);
  ParticleState s;
  s.r.push_back(Vec2(0, d / 2));
  s.v.push_back(Vec2::Zero());
  s.n_agents = 1;
  for (int k = -200; k <= 600; ++k) {
    s.r.push_back(Vec2(k * d / 100, -d / 2));
    s.v.push_back(Vec2::Zero());
  }
  s.a.assign(s.size(), Vec2::Zero());
  model.gx = 9.81 * std::sin(theta);
  model.gy = -9.81 * std::cos(theta);
  Simulation sim(model, dt, s, 1, d / 4);  // released at once, as in the LIGGGHTS input
  const long steps = std::lround(0.02 / dt);
  sim.advance(steps);
  const double v1 = sim.state().v[0].x(), t1 = sim.time();
  sim.advance(2 * steps);
  const ParticleState end = sim.state();
  std::printf("acceleration %.6f slip %.6f\n", (end.v[0].x() - v1) / (sim.time() - t1),
              (end.v[0].x() + (end.w.empty() ? 0.0 : end.w[0]) * d / 2) / end.v[0].x());
  return 0;
}

struct DrumCase {
  std::uint64_t seed = 1;
  double mu = 0.5, mu_wall = 0.5, e = 0.5, Fr = 0.05, D = 0.1, eq_turns = 1, turns = 1;
  ModelParams model() const { return law(e, mu, mu_wall); }
  DrumParams drum() const {
    DrumParams p;
    p.D = D;
    p.Fr = Fr;
    p.seed = seed;
    return p;
  }
};

DrumCase read_case(char** argv) {
  DrumCase c;
  c.seed = std::stoull(argv[0]);
  c.mu = std::stod(argv[1]);
  c.mu_wall = std::stod(argv[2]);
  c.e = std::stod(argv[3]);
  c.Fr = std::stod(argv[4]);
  c.D = std::stod(argv[5]);
  c.eq_turns = std::stod(argv[6]);
  c.turns = std::stod(argv[7]);
  return c;
}

// Samples of a drum run: every turn/100, from eq_turns on for `turns` turns.
struct DrumSums {
  DrumMetrics sum;
  double samples = 0;
  DepthProfileSums depth;
  void add(const ParticleState& s, const ModelParams& m, double R, double omega, int block) {
    const DrumMetrics x = measure_drum(s, m, R, omega);
    sum.wall_follow += x.wall_follow, sum.airborne += x.airborne, sum.coverage += x.coverage;
    sum.bed_angle += x.bed_angle, sum.surface_speed += x.surface_speed;
    samples += 1;
    accumulate_depth_profile(depth, s, m, R, omega, 30, block, 10);
  }
  void print(double R) const {
    DrumMetrics mean = sum;
    for (double* x :
         {&mean.wall_follow, &mean.airborne, &mean.coverage, &mean.bed_angle, &mean.surface_speed})
      *x /= std::max(1.0, samples);
    const DepthProfile p = depth_profile(depth, R);
    std::printf(
        "regime %s wall_follow %.4f bed_angle_deg %.3f V_s %.5f delta %.5f delta_err %.5f\n",
        regime_name(classify_drum(mean)).c_str(), mean.wall_follow,
        mean.bed_angle * 180 / std::numbers::pi, p.surface_velocity, p.fluidized_depth,
        p.fluidized_depth_err);
  }
};

constexpr int kSamplesPerTurn = 100;

int drum_data(const std::string& file, const DrumCase& c) {
  ModelParams model = c.model();
  const DrumParams drum = c.drum();
  model.wall_omega = drum.omega(model);
  const ParticleState s = drum_state(model, drum);
  std::ofstream out(file);
  const double half = c.D;
  out << "sweep drum, settled\n\n"
      << s.size() << " atoms\n2 atom types\n\n"
      << -half << ' ' << half << " xlo xhi\n"
      << -half << ' ' << half << " ylo yhi\n"
      << -model.d << ' ' << model.d << " zlo zhi\n\nAtoms\n\n";
  out.precision(17);
  const double density = model.m / (std::numbers::pi / 6 * std::pow(model.d, 3));
  for (std::size_t k = 0; k < s.size(); ++k)
    out << k + 1 << ' ' << (k < s.n_agents ? 1 : 2) << ' ' << model.d << ' ' << density << ' '
        << s.r[k].x() << ' ' << s.r[k].y() << " 0\n";
  std::printf("grains %zu walls %zu omega %.9f dt %.9g\n", s.n_agents, s.n_walls(),
              model.wall_omega, time_step(model));
  return 0;
}

int drum_run(const DrumCase& c) {
  ModelParams model = c.model();
  const DrumParams drum = c.drum();
  model.wall_omega = drum.omega(model);
  const double dt = time_step(model), R = c.D / 2;
  const double turn = 2 * std::numbers::pi / model.wall_omega;
  const long per_sample = std::lround(turn / kSamplesPerTurn / dt);
  Simulation sim(model, dt, drum_state(model, drum), 1, model.d);
  DrumSums sums;
  const long eq = std::lround(c.eq_turns * kSamplesPerTurn),
             n = std::lround(c.turns * kSamplesPerTurn);
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < eq + n; ++k) {
    sim.advance(per_sample);
    if (k >= eq)
      sums.add(sim.state(), model, R, model.wall_omega, static_cast<int>((k - eq) * 10 / n));
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  sums.print(R);
  const ParticleState s = sim.state();
  std::printf("speed %.4g particle-steps/s (%zu particles, %ld steps, %.2f s)\n",
              static_cast<double>(s.size()) * static_cast<double>(sim.step()) / seconds, s.size(),
              static_cast<long>(sim.step()), seconds);
  return 0;
}

// A LIGGGHTS custom dump (id type x y vx vy), frames every turn/100 from the first on.
int drum_measure(const std::string& dump, const DrumCase& c) {
  ModelParams model = c.model();
  const DrumParams drum = c.drum();
  model.wall_omega = drum.omega(model);
  const ParticleState start = drum_state(model, drum);
  const double R = c.D / 2;
  std::ifstream in(dump);
  std::string line;
  DrumSums sums;
  long frame = 0;
  const long eq = std::lround(c.eq_turns * kSamplesPerTurn),
             n = std::lround(c.turns * kSamplesPerTurn);
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: ATOMS", 0) != 0) continue;
    ParticleState s = start;
    for (std::size_t k = 0; k < start.size(); ++k) {
      std::getline(in, line);
      std::istringstream row(line);
      std::size_t id;
      int type;
      double x, y, vx, vy;
      row >> id >> type >> x >> y >> vx >> vy;
      s.r[id - 1] = Vec2(x, y);
      s.v[id - 1] = Vec2(vx, vy);
    }
    if (frame >= 1 + eq && frame <= eq + n)  // frame 0 is the start
      sums.add(s, model, R, model.wall_omega, static_cast<int>((frame - 1 - eq) * 10 / n));
    ++frame;
  }
  sums.print(R);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  try {
    if (mode == "collision" && argc == 5)
      return collision(std::stod(argv[2]), std::stod(argv[3]), std::string(argv[4]) == "1");
    if (mode == "incline" && argc == 4) return incline(std::stod(argv[2]), std::stod(argv[3]));
    if (mode == "drum-data" && argc == 11) return drum_data(argv[2], read_case(argv + 3));
    if (mode == "drum-run" && argc == 10) return drum_run(read_case(argv + 2));
    if (mode == "drum-measure" && argc == 11) return drum_measure(argv[2], read_case(argv + 3));
  } catch (const std::exception& error) {
    std::cerr << "sweep_peer: " << error.what() << '\n';
    return 1;
  }
  std::cerr << "usage: see the head of scripts/peer/sweep_peer.cpp\n";
  return 2;
}
