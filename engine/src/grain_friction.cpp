#include "grain_friction.hpp"

#include <algorithm>

namespace sweep::engine {
namespace {

std::uint64_t key_of(std::uint32_t i, std::uint32_t j) {
  return (static_cast<std::uint64_t>(std::min(i, j)) << 32) | std::max(i, j);
}

}  // namespace

GrainContacts::GrainContacts(const ModelParams& model, const ParticleState& state)
    : law_(model), mass_(model.m), n_agents_(state.n_agents) {
  const std::size_t n = state.size();
  w_ = state.w.size() == n ? state.w : std::vector<double>(n, 0.0);
  alpha_ = state.alpha.size() == n ? state.alpha : std::vector<double>(n, 0.0);
  for (std::size_t k = n_agents_; k < n; ++k) w_[k] = model.wall_omega, alpha_[k] = 0;
  for (const TangentialSpring& s : state.springs)
    springs_[key_of(s.i, s.j)] = {s.stretch.x(), s.stretch.y(), 0};
}

void GrainContacts::kick(double dt) {
  for (std::size_t k = 0; k < n_agents_; ++k) w_[k] += 0.5 * dt * alpha_[k];
}

void GrainContacts::add(CrowdParticles& p, const ContactList& list, double dt) {
  ++evaluation_;
  std::fill(alpha_.begin(), alpha_.end(), 0.0);
  const double d2 = law_.d * law_.d;
  for (std::size_t s = 0; s < p.size(); ++s) {
    const std::uint32_t is = p.id[s];
    for (const std::uint32_t* j = list.partners_begin(s); j != list.partners_end(s); ++j) {
      if (*j <= s) continue;  // each pair once, from its lower slot
      const bool agent_s = p.is_agent(s), agent_j = p.is_agent(*j);
      if (!agent_s && !agent_j) continue;
      const double dx = p.x[s] - p.x[*j], dy = p.y[s] - p.y[*j];
      const double r2 = dx * dx + dy * dy;
      if (!(r2 < d2 && r2 > 0)) continue;
      const std::uint32_t ij = p.id[*j];
      Spring& spring = springs_[key_of(is, ij)];
      spring.touched = evaluation_;
      // The stretch is stored as seen from the lower id.
      const double sign = is < ij ? 1.0 : -1.0;
      double sx = sign * spring.sx, sy = sign * spring.sy;
      const GrainForceLaw::Contact c =
          law_.contact(dx, dy, r2, p.vx[s] - p.vx[*j], p.vy[s] - p.vy[*j], w_[is], w_[ij],
                       !(agent_s && agent_j), dt, sx, sy);
      spring.sx = sign * sx, spring.sy = sign * sy;
      p.ax[s] += p.mobile[s] * c.fx / mass_;
      p.ay[s] += p.mobile[s] * c.fy / mass_;
      p.ax[*j] -= p.mobile[*j] * c.fx / mass_;
      p.ay[*j] -= p.mobile[*j] * c.fy / mass_;
      if (agent_s) alpha_[is] += c.torque / law_.inertia;
      if (agent_j) alpha_[ij] += c.torque / law_.inertia;
    }
  }
  std::erase_if(springs_, [&](const auto& entry) { return entry.second.touched != evaluation_; });
}

void GrainContacts::store(ParticleState& state) const {
  state.w = w_;
  state.alpha = alpha_;
  state.springs.clear();
  for (const auto& [key, s] : springs_)
    state.springs.push_back({static_cast<std::uint32_t>(key >> 32),
                             static_cast<std::uint32_t>(key & 0xFFFFFFFFu), Vec2(s.sx, s.sy)});
  std::sort(state.springs.begin(), state.springs.end(),
            [](const TangentialSpring& a, const TangentialSpring& b) {
              return a.i < b.i || (a.i == b.i && a.j < b.j);
            });
}

}  // namespace sweep::engine
