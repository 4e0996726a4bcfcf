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

#include "cell_grid.hpp"
#include "crowd_force_law.hpp"
#include "crowd_particles.hpp"
#include "sweep/engine/crowd_force.hpp"
#include "sweep/engine/parameters.hpp"
#include "worker_team.hpp"

namespace sweep::engine {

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
