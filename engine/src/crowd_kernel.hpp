#pragma once
// The pair loop, written once: particles sorted by cell in structure-of-arrays form; per
// cell, the particles of the 5 x 5 cells around it are gathered into one contiguous block,
// and each agent of the cell sweeps it in fixed SIMD lanes. Each agent sums only its own
// force, so any split of cells among threads gives bit-identical results.

#include <cstdint>
#include <vector>

#include "sweep/engine/crowd_force.hpp"
#include "sweep/engine/parameters.hpp"
#include "sweep/engine/particle_state.hpp"

namespace sweep::engine {

/// Particle data in the current cell-sorted order ("slots"); id maps slot -> particle.
struct CrowdParticles {
  std::vector<double> x, y, vx, vy, ax, ay;
  std::vector<double> bx, by;    ///< positions at the last binning
  std::vector<double> weight;    ///< mass in the crowd average (0: not a neighbour)
  std::vector<double> mobile;    ///< 1 for agents, 0 for walls (which never drift)
  std::vector<double> vcx, vcy;  ///< crowd velocity of the last evaluation (agents)
  std::vector<int> neighbours;   ///< neighbours in the average (agents)
  std::vector<std::uint32_t> id;
  std::size_t n_agents = 0;

  std::size_t size() const { return x.size(); }
  bool is_agent(std::size_t slot) const { return id[slot] < n_agents; }
  void load(const ParticleState& state, const ModelParams& model);
  void store(ParticleState& state) const;
  ForceField force_field(std::size_t n_agents, double mass) const;
  /// Reorders every array by `order` (new slot k takes old slot order[k]).
  void permute(const std::vector<std::uint32_t>& order);
};

/// Square cells of side >= (h + skin)/2 over the particles' bounding box; building it sorts
/// the particles by cell (row-major), so each row of 5 cells is one contiguous slot range.
struct CellGrid {
  double x0 = 0, y0 = 0, side = 1;
  int nx = 0, ny = 0;
  std::vector<std::uint32_t> start;  ///< slots of cell c: [start[c], start[c+1])
  std::vector<std::int32_t> cell;    ///< cell of each slot at build time

  std::size_t cells() const { return start.empty() ? 0 : start.size() - 1; }

  /// Bins by the particles' binning positions (bx, by) and sorts by (cell, id), so the
  /// order depends on those positions alone.
  void build(CrowdParticles& particles, double min_side);
};

class CrowdKernel {
 public:
  explicit CrowdKernel(const ModelParams& model);
  /// Forces on the agents of cells [cell_begin, cell_end) from positions and velocities as
  /// stored.
  void evaluate(CrowdParticles& particles, const CellGrid& grid, std::size_t cell_begin,
                std::size_t cell_end) const;

 private:
  ModelParams model_;
};

}  // namespace sweep::engine
