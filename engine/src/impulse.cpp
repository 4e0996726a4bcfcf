#include "sweep/engine/impulse.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "sweep/engine/random_stream.hpp"

namespace sweep::engine {

ImpulseMode impulse_mode_from_name(const std::string& name) {
  if (name == "dispersed") return ImpulseMode::dispersed;
  if (name == "stripe") return ImpulseMode::stripe;
  if (name == "centre") return ImpulseMode::centre;
  if (name == "offcentre") return ImpulseMode::offcentre;
  throw std::invalid_argument("unknown impulse mode '" + name +
                              "'; allowed: dispersed, stripe, centre, offcentre");
}

std::string impulse_mode_name(ImpulseMode mode) {
  switch (mode) {
    case ImpulseMode::dispersed:
      return "dispersed";
    case ImpulseMode::stripe:
      return "stripe";
    case ImpulseMode::centre:
      return "centre";
    case ImpulseMode::offcentre:
      return "offcentre";
  }
  throw std::logic_error("unknown impulse mode");
}

std::vector<std::size_t> select_impulse_agents(const ParticleState& state, const ImpulseSpec& spec,
                                               double R) {
  if (!(spec.fraction >= 0 && spec.fraction <= 1))
    throw ParameterError("fraction", spec.fraction, "must be in [0, 1]");
  const std::size_t n = state.n_agents;
  const auto count = static_cast<std::size_t>(std::lround(spec.fraction * static_cast<double>(n)));
  std::vector<std::size_t> agents(n);
  std::iota(agents.begin(), agents.end(), 0);
  if (spec.mode == ImpulseMode::dispersed) {
    RandomStream random(spec.seed);
    random.shuffle(agents);
  } else {
    // Nearest `count` agents to a place: a radius (stripe) or a point (pockets).
    std::vector<double> distance(n);
    const Vec2 pocket = spec.mode == ImpulseMode::offcentre
                            ? Vec2(spec.x0_over_R * R, spec.y0_over_R * R)
                            : Vec2::Zero();
    for (std::size_t k = 0; k < n; ++k)
      distance[k] = spec.mode == ImpulseMode::stripe
                        ? std::abs(state.r[k].norm() - spec.r0_over_R * R)
                        : (state.r[k] - pocket).norm();
    std::stable_sort(agents.begin(), agents.end(),
                     [&](std::size_t a, std::size_t b) { return distance[a] < distance[b]; });
  }
  agents.resize(count);
  std::sort(agents.begin(), agents.end());
  return agents;
}

int rotation_sense(const ParticleState& state) {
  double angular = 0;
  for (std::size_t k = 0; k < state.n_agents; ++k) {
    const Vec2& r = state.r[k];
    const Vec2& v = state.v[k];
    const double rn = r.norm();
    if (rn > 0) angular += (r.x() * v.y() - r.y() * v.x()) / rn;
  }
  return angular > 0 ? 1 : (angular < 0 ? -1 : 0);
}

std::vector<std::size_t> apply_impulse(ParticleState& state, const ImpulseSpec& spec,
                                       const ModelParams& model, double R) {
  const std::vector<std::size_t> chosen = select_impulse_agents(state, spec, R);
  int sense = spec.sense;
  if (sense == 0) sense = rotation_sense(state) > 0 ? -1 : 1;
  const double speed = spec.u * model.characteristic_speed(R);
  for (std::size_t k : chosen) {
    const Vec2& r = state.r[k];
    const double rn = r.norm();
    const Vec2 tangent = rn > 0 ? Vec2(-r.y() / rn, r.x() / rn) : Vec2(1.0, 0.0);
    state.v[k] = sense * speed * tangent;
  }
  return chosen;
}

}  // namespace sweep::engine
