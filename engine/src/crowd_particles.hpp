#pragma once
// The particles as the crowd kernel reads them: structure-of-arrays in the cell-sorted order
// of the last rebuild of the bins (CellGrid::build permutes them).

#include <cstdint>
#include <vector>

#include "sweep/engine/crowd_force.hpp"
#include "sweep/engine/parameters.hpp"
#include "sweep/engine/particle_state.hpp"
#include "worker_team.hpp"

namespace sweep::engine {

/// Particle data in the current cell-sorted order ("slots"); id maps slot -> particle.
struct CrowdParticles {
  std::vector<double> x, y, vx, vy, ax, ay;
  std::vector<double> bx, by;    ///< positions at the last binning
  std::vector<double> weight;    ///< mass in the crowd average (0: not a neighbour)
  std::vector<double> counts;    ///< 1 if the particle counts as a neighbour (weight > 0)
  std::vector<double> mvx, mvy;  ///< weight * velocity, as of the last update_momenta()
  std::vector<double> mobile;    ///< 1 for agents, 0 for walls (which never drift)
  std::vector<double> vcx, vcy;  ///< crowd velocity of the last evaluation (agents)
  std::vector<int> neighbours;   ///< neighbours in the average (agents)
  /// Pair sums of the force evaluation in progress (sum m_j W_ij, sum m_j W_ij v_j, count,
  /// contact force); all zero between evaluations, so a rebuild need not reorder them.
  std::vector<double> sum_w, sum_wvx, sum_wvy, sum_count, sum_fx, sum_fy;
  std::vector<std::uint32_t> id;
  std::size_t n_agents = 0;
  double agent_weight = 0, wall_weight = 0;  ///< weight of an agent, of a wall

  std::size_t size() const { return x.size(); }
  bool is_agent(std::size_t slot) const { return id[slot] < n_agents; }
  void load(const ParticleState& state, const ModelParams& model);
  void store(ParticleState& state) const;
  /// weight * v of slots [begin, end): call after velocities change, before accumulating.
  void update_momenta(std::size_t begin, std::size_t end);
  ForceField force_field(std::size_t n_agents, double mass) const;
  /// Reorders every array by `order` (new slot k takes old slot order[k]), the arrays
  /// shared among the team's threads; weight, counts and mobile are set from the ids, and
  /// the momenta from the velocities (they must be m v).
  void permute(const std::vector<std::uint32_t>& order, WorkerTeam& team);
};

}  // namespace sweep::engine
