#include "reference_forces.hpp"

#include <cmath>
#include <random>

#include "sweep/engine/circular_arena.hpp"

namespace sweep::test {

using engine::Vec2;

engine::ForceField brute_force_forces(const engine::ModelParams& p,
                                      const engine::ParticleState& s) {
  engine::ForceField out;
  const std::size_t n = s.n_agents;
  out.force.assign(n, Vec2::Zero());
  out.crowd_velocity.assign(n, Vec2::Zero());
  out.neighbours.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    Vec2 contact = Vec2::Zero();
    Vec2 weighted = Vec2::Zero();
    double weights = 0;
    int neighbours = 0;
    for (std::size_t j = 0; j < s.size(); ++j) {
      if (j == i) continue;
      const Vec2 rij = s.r[i] - s.r[j];
      const double r = rij.norm();
      if (r < p.d) contact += p.kn * (p.d - r) * rij / r;
      const bool wall = j >= n;
      if (r <= p.h && (!wall || p.walls_in_average)) {
        const double w = p.m * std::exp(-p.eta * r * r / (p.h * p.h));
        weighted += w * s.v[j];
        weights += w;
        ++neighbours;
      }
    }
    const Vec2 vc = neighbours >= 2 ? Vec2(weighted / weights) : Vec2::Zero();
    const Vec2& v = s.v[i];
    const double speed = v.norm();
    const Vec2 thrust =
        speed > 0 ? Vec2(p.m * (p.beta - p.alpha * speed) * v / speed) : Vec2::Zero();
    const Vec2 drag = -p.Cv * p.d * (v - vc);
    out.force[i] = contact + thrust + drag + p.m * Vec2(p.gx, p.gy);
    out.crowd_velocity[i] = vc;
    out.neighbours[i] = neighbours;
  }
  return out;
}

double contact_energy(const engine::ModelParams& p, const engine::ParticleState& s) {
  double energy = 0;
  for (std::size_t i = 0; i < s.n_agents; ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      const double r = (s.r[i] - s.r[j]).norm();
      if (r < p.d) energy += 0.5 * p.kn * (p.d - r) * (p.d - r);
    }
  return energy;
}

double kinetic_energy(const engine::ModelParams& p, const engine::ParticleState& s) {
  double energy = 0;
  for (std::size_t i = 0; i < s.n_agents; ++i) energy += 0.5 * p.m * s.v[i].squaredNorm();
  return energy;
}

engine::ParticleState random_dense_state(double R_over_d, double vmax, unsigned seed,
                                         double jitter) {
  engine::SimulationParams params;
  params.arena.R = R_over_d * params.model.d;
  params.arena.seed = seed;
  engine::ParticleState state = engine::initial_state(params);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t k = 0; k < state.n_agents; ++k) {
    state.r[k] += jitter * params.model.d * Vec2(u(rng), u(rng));
    state.v[k] = vmax * Vec2(u(rng), u(rng));
  }
  return state;
}

}  // namespace sweep::test
