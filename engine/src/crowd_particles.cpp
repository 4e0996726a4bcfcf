#include "crowd_particles.hpp"

namespace sweep::engine {
namespace {

template <typename T>
void reorder(std::vector<T>& values, const std::vector<std::uint32_t>& order,
             std::vector<T>& scratch) {
  scratch.resize(values.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = values[order[k]];
  values.swap(scratch);
}

}  // namespace

void CrowdParticles::load(const ParticleState& state, const ModelParams& model) {
  const std::size_t n = state.size();
  n_agents = state.n_agents;
  agent_weight = model.m;
  wall_weight = model.walls_in_average ? model.m : 0.0;
  x.resize(n), y.resize(n), vx.resize(n), vy.resize(n), ax.resize(n), ay.resize(n);
  bx.resize(n), by.resize(n);
  for (auto* sums : {&sum_w, &sum_wvx, &sum_wvy, &sum_count, &sum_fx, &sum_fy})
    sums->assign(n, 0.0);
  weight.resize(n), counts.resize(n), mvx.resize(n), mvy.resize(n), mobile.resize(n);
  vcx.assign(n, 0.0), vcy.assign(n, 0.0), neighbours.assign(n, 0);
  id.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    x[k] = state.r[k].x(), y[k] = state.r[k].y();
    vx[k] = state.v[k].x(), vy[k] = state.v[k].y();
    const bool has_a = k < state.a.size();
    ax[k] = has_a ? state.a[k].x() : 0.0, ay[k] = has_a ? state.a[k].y() : 0.0;
    // Equal masses: walls weigh m in the average, or nothing if they are left out of it.
    weight[k] = k < n_agents ? agent_weight : wall_weight;
    counts[k] = weight[k] > 0 ? 1.0 : 0.0;
    mobile[k] = k < n_agents ? 1.0 : 0.0;
    id[k] = static_cast<std::uint32_t>(k);
    const bool binned = state.r_binned.size() == n;
    bx[k] = binned ? state.r_binned[k].x() : x[k];
    by[k] = binned ? state.r_binned[k].y() : y[k];
  }
  if (state.vc.size() == n_agents)
    for (std::size_t k = 0; k < n_agents; ++k) vcx[k] = state.vc[k].x(), vcy[k] = state.vc[k].y();
}

void CrowdParticles::update_momenta(std::size_t begin, std::size_t end) {
  for (std::size_t s = begin; s < end; ++s) {
    mvx[s] = weight[s] * vx[s];
    mvy[s] = weight[s] * vy[s];
  }
}

void CrowdParticles::store(ParticleState& state) const {
  const std::size_t n = size();
  state.r.resize(n), state.v.resize(n), state.a.resize(n), state.r_binned.resize(n);
  for (std::size_t s = 0; s < n; ++s) {
    state.r_binned[id[s]] = Vec2(bx[s], by[s]);
    state.r[id[s]] = Vec2(x[s], y[s]);
    state.v[id[s]] = Vec2(vx[s], vy[s]);
    state.a[id[s]] = Vec2(ax[s], ay[s]);
  }
}

ForceField CrowdParticles::force_field(std::size_t agents, double mass) const {
  ForceField field;
  field.force.resize(agents), field.crowd_velocity.resize(agents), field.neighbours.resize(agents);
  for (std::size_t s = 0; s < size(); ++s) {
    if (!is_agent(s)) continue;
    field.force[id[s]] = mass * Vec2(ax[s], ay[s]);
    field.crowd_velocity[id[s]] = Vec2(vcx[s], vcy[s]);
    field.neighbours[id[s]] = neighbours[s];
  }
  return field;
}

void CrowdParticles::permute(const std::vector<std::uint32_t>& order, WorkerTeam& team) {
  const std::vector<std::vector<double>*> reals = {&x,  &y,  &vx, &vy,  &ax,
                                                   &ay, &bx, &by, &vcx, &vcy};
  // One task per array: the reals, then the two integer arrays.
  team.run(reals.size() + 2, [&](int, std::size_t begin, std::size_t end) {
    std::vector<double> scratch;
    for (std::size_t k = begin; k < end; ++k) {
      if (k < reals.size()) {
        reorder(*reals[k], order, scratch);
      } else if (k == reals.size()) {
        std::vector<int> int_scratch;
        reorder(neighbours, order, int_scratch);
      } else {
        std::vector<std::uint32_t> id_scratch;
        reorder(id, order, id_scratch);
      }
    }
  });
  // The rest follows from the ids and velocities, as load() and update_momenta() set it
  // (the momenta are m v whenever the bins are rebuilt: after a drift).
  team.run(size(), [&](int, std::size_t begin, std::size_t end) {
    for (std::size_t s = begin; s < end; ++s) {
      const bool agent = id[s] < n_agents;
      weight[s] = agent ? agent_weight : wall_weight;
      counts[s] = weight[s] > 0 ? 1.0 : 0.0;
      mobile[s] = agent ? 1.0 : 0.0;
    }
    update_momenta(begin, end);
  });
}

}  // namespace sweep::engine
