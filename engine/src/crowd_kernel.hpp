#pragma once
// The pair loop, written once: particles sorted by cell row and binned x in structure-of-
// arrays form. Each particle's candidates are three windows in binned x (its own row after
// it, the two rows above), fixed at each rebuild of the bins; a tile of rows is copied once
// into padded contiguous arrays and each particle sweeps its windows in fixed SIMD lanes,
// each pair once, the second particle's share collecting in the copy. Each particle's sums
// are added in an order fixed by the bins alone: any split of tiles among threads gives
// bit-identical results.

#include <cstdint>
#include <vector>

#include "crowd_force_law.hpp"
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

  std::size_t size() const { return x.size(); }
  bool is_agent(std::size_t slot) const { return id[slot] < n_agents; }
  void load(const ParticleState& state, const ModelParams& model);
  void store(ParticleState& state) const;
  /// weight * v of slots [begin, end): call after velocities change, before accumulating.
  void update_momenta(std::size_t begin, std::size_t end);
  ForceField force_field(std::size_t n_agents, double mass) const;
  /// Reorders every array by `order` (new slot k takes old slot order[k]), the arrays
  /// shared among the team's threads.
  void permute(const std::vector<std::uint32_t>& order, WorkerTeam& team);
};

/// Square cells of side >= (h + skin)/2 over the particles' bounding box; building it sorts
/// the particles by cell (row-major), so each row of 5 cells is one contiguous slot range.
struct CellGrid {
  double x0 = 0, y0 = 0, side = 1;
  int nx = 0, ny = 0;
  std::vector<std::uint32_t> start;  ///< slots of cell c: [start[c], start[c+1])
  /// Each slot's candidate windows, kWindows slots per slot: [s + 1, w0) in its own row and
  /// [w1, w2), [w3, w4) in the two rows above (rows are sorted by binned x, so a window is a
  /// contiguous range): the particles within `reach` in binned distance, and a few beyond.
  std::vector<std::uint32_t> window;
  static constexpr std::size_t kWindows = 5;

  /// Bins by the particles' binning positions (bx, by) and sorts by (cell, bx, id), so the
  /// order depends on those positions alone; `reach` (<= 2 min_side) sets the windows. The
  /// bounding box, the counting sort by cell, the cells' sorts, the permute and the rows'
  /// windows are shared among the team's threads (the grid does not depend on their count).
  void build(CrowdParticles& particles, double min_side, double reach, WorkerTeam& team);
};

/// One force evaluation is accumulate() for phase 0 and then phase 1, then finish() over
/// all slots. Rows of cells are grouped in tiles of kTileRows; a tile's pairs reach the
/// kTileRows rows above it, so the tiles of one phase (every other tile) touch disjoint
/// particles and may run on different threads. Each particle's sums are added in an order
/// fixed by the grid alone: results do not depend on the thread count.
class CrowdKernel {
 public:
  static constexpr int kTileRows = 2;  ///< >= 2, the reach of a cell's neighbourhood

  explicit CrowdKernel(const ModelParams& model);
  /// Reach of the candidate windows for cutoff h and skin: h + skin and a margin far above
  /// round-off, so that a particle just beyond a window is surely more than h away.
  static double reach(const ModelParams& model, double skin) {
    return (model.h + skin) * (1 + 1e-9);
  }
  /// Tiles of the grid in `phase` (0 or 1).
  static std::size_t tiles(const CellGrid& grid, int phase);
  /// Work of tile `tile` of `phase`, in candidates swept (to share tiles among threads).
  static double tile_cost(const CellGrid& grid, int phase, std::size_t tile);
  /// Adds the pairs of tile `tile` of `phase` to the particles' pair sums.
  void accumulate(CrowdParticles& particles, const CellGrid& grid, int phase,
                  std::size_t tile) const;
  /// Forces, v_c and neighbour counts of slots [begin, end) from their pair sums (agents),
  /// which are reset to zero.
  void finish(CrowdParticles& particles, std::size_t begin, std::size_t end) const;

 private:
  CrowdForceLaw law_;
  bool unit_range_;  // eta <= 1: the Gaussian's exponent stays in [-1, 0]
};

}  // namespace sweep::engine
