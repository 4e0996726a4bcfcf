#pragma once
// The bins of the pair loop: square cells over the particles' bounding box, the particles
// sorted by (cell, binned x, id), and each particle's candidate windows (crowd_kernel.hpp).

#include <cstdint>
#include <vector>

#include "crowd_particles.hpp"
#include "worker_team.hpp"

namespace sweep::engine {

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

 private:
  // The steps of build(): the grid over the bounding box, the sort of the particles into
  // cells, and each slot's windows.
  void fit_to_bounding_box(const CrowdParticles& particles, double min_side, WorkerTeam& team);
  void sort_into_cells(CrowdParticles& particles, WorkerTeam& team);
  void find_windows(const CrowdParticles& particles, double reach, WorkerTeam& team);
};

}  // namespace sweep::engine
