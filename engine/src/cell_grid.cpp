#include "cell_grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "kernel_clones.hpp"
#include "sweep/engine/errors.hpp"

namespace sweep::engine {

void CellGrid::build(CrowdParticles& particles, double min_side, double reach, WorkerTeam& team) {
  fit_to_bounding_box(particles, min_side, team);
  sort_into_cells(particles, team);
  find_windows(particles, reach, team);
}

// The bounding box of the binning positions, each thread over its run of slots, and cells
// of side `min_side` over it with half a cell's margin.
void CellGrid::fit_to_bounding_box(const CrowdParticles& particles, double min_side,
                                   WorkerTeam& team) {
  const std::size_t n = particles.size();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<std::array<double, 4>> box(static_cast<std::size_t>(team.size()));
  team.run(n, [&](int thread, std::size_t begin, std::size_t end) {
    std::array<double, 4> b = {kInf, -kInf, kInf, -kInf};
    for (std::size_t s = begin; s < end; ++s) {
      b[0] = std::min(b[0], particles.bx[s]), b[1] = std::max(b[1], particles.bx[s]);
      b[2] = std::min(b[2], particles.by[s]), b[3] = std::max(b[3], particles.by[s]);
    }
    box[static_cast<std::size_t>(thread)] = b;
  });
  double xmin = kInf, xmax = -kInf, ymin = kInf, ymax = -kInf;
  for (const auto& b : box)
    xmin = std::min(xmin, b[0]), xmax = std::max(xmax, b[1]), ymin = std::min(ymin, b[2]),
    ymax = std::max(ymax, b[3]);
  side = min_side;
  x0 = (n ? xmin : 0.0) - 0.5 * side;
  y0 = (n ? ymin : 0.0) - 0.5 * side;
  const double width = (n ? xmax : 0.0) - x0, height = (n ? ymax : 0.0) - y0;
  if (!(width / side < 1e5 && height / side < 1e5))
    throw BlowUpError("blow-up: particles spread over more than 1e5 cells");
  nx = static_cast<int>(width / side) + 1;
  ny = static_cast<int>(height / side) + 1;
}

// Counting sort by cell, each thread counting and placing its run of slots, then each
// cell by binned x (ties by id): a row of cells is then sorted by x, and each particle's
// candidates in a row are one window of it. The order within a cell before its sort does
// not matter (no two particles compare equal), so neither does the split.
void CellGrid::sort_into_cells(CrowdParticles& particles, WorkerTeam& team) {
  const std::size_t n = particles.size();
  const std::size_t cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  std::vector<std::uint32_t> cell_of(n);
  // Per thread: its count per cell, then its next slot per cell.
  std::vector<std::vector<std::uint32_t>> placed(static_cast<std::size_t>(team.size()));
  team.run(n, [&](int thread, std::size_t begin, std::size_t end) {
    std::vector<std::uint32_t> count(cells, 0);
    for (std::size_t s = begin; s < end; ++s) {
      const int cx = std::clamp(static_cast<int>((particles.bx[s] - x0) / side), 0, nx - 1);
      const int cy = std::clamp(static_cast<int>((particles.by[s] - y0) / side), 0, ny - 1);
      cell_of[s] = static_cast<std::uint32_t>(cy * nx + cx);
      ++count[cell_of[s]];
    }
    placed[static_cast<std::size_t>(thread)] = std::move(count);
  });
  start.resize(cells + 1);
  std::uint32_t total = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    start[c] = total;
    for (auto& next : placed) total += std::exchange(next[c], total);
  }
  start[cells] = total;
  std::vector<std::uint32_t> order(n);
  team.run(n, [&](int thread, std::size_t begin, std::size_t end) {
    std::vector<std::uint32_t>& next = placed[static_cast<std::size_t>(thread)];
    for (std::size_t s = begin; s < end; ++s)
      order[next[cell_of[s]]++] = static_cast<std::uint32_t>(s);
  });
  team.run(cells, [&](int, std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c < end; ++c)
      std::sort(order.begin() + start[c], order.begin() + start[c + 1],
                [&](std::uint32_t a, std::uint32_t b) {
                  const double xa = particles.bx[a], xb = particles.bx[b];
                  return xa < xb || (xa == xb && particles.id[a] < particles.id[b]);
                });
  });
  particles.permute(order, team);
}

namespace {

// A bound moves by a few slots from one particle to the next, back and forth (the
// half-widths vary with each particle's y): counted, branch-free and in SIMD lanes, among
// the kNear slots around the last one, and walked only where it lies outside them. The first
// slot in [first, last) with bx >= key (kStrict: bx > key); bx ascending there.
constexpr std::uint32_t kNear = 16;

template <bool kStrict>
[[gnu::always_inline]] inline std::uint32_t bound_near(const double* bx, std::uint32_t p,
                                                       std::uint32_t first, std::uint32_t last,
                                                       double key) {
  if (p >= first + kNear / 2 && p + kNear / 2 <= last) {
    const double* near = bx + p - kNear / 2;
    std::uint32_t below = 0;
#pragma omp simd reduction(+ : below)
    for (std::uint32_t k = 0; k < kNear; ++k)
      below += (kStrict ? near[k] <= key : near[k] < key) ? 1u : 0u;
    if (below > 0 && below < kNear) return p - kNear / 2 + below;
  }
  while (p > first && (kStrict ? bx[p - 1] > key : bx[p - 1] >= key)) --p;
  while (p < last && (kStrict ? bx[p] <= key : bx[p] < key)) ++p;
  return p;
}

// The windows of the slots of one row, from its slots' half-widths in the two rows above
// (halves[q][s - first], computed by the caller): comparisons only, so every clone finds
// the same slots. row_begin[k] is the first slot of row `row` + k (k = 0 .. 3); a row above
// the grid has none.
SWEEP_KERNEL_CLONES void windows_of_row(const double* bx, const std::uint32_t* row_begin,
                                        const bool* above_exists, const double* const* halves,
                                        double reach, std::uint32_t* window) {
  const std::uint32_t first = row_begin[0], last = row_begin[1];
  std::uint32_t own = first, lo[2] = {row_begin[1], row_begin[2]}, hi[2] = {lo[0], lo[1]};
  for (std::uint32_t s = first; s < last; ++s) {
    std::uint32_t* w = window + CellGrid::kWindows * s;
    own = bound_near<true>(bx, own > s + 1 ? own : s + 1, s + 1, last, bx[s] + reach);
    w[0] = own;
    for (int q = 0; q < 2; ++q) {
      if (!above_exists[q]) continue;
      const std::uint32_t a = row_begin[1 + q], b = row_begin[2 + q];
      const double half = halves[q][s - first];
      lo[q] = bound_near<false>(bx, lo[q], a, b, bx[s] - half);
      const std::uint32_t up = bound_near<true>(bx, hi[q], a, b, bx[s] + half);
      hi[q] = up > lo[q] ? up : lo[q];
      w[1 + 2 * q] = lo[q];
      w[2 + 2 * q] = half > 0 ? hi[q] : lo[q];
    }
  }
}

}  // namespace

// Windows: in the own row, the particles after s up to reach in binned x; in a row above,
// those within the half-width that reach leaves over the gap dy from s to the row's edge.
// Rows are sorted by bx, so each bound is found from the previous particle's.
void CellGrid::find_windows(const CrowdParticles& particles, double reach, WorkerTeam& team) {
  window.assign(kWindows * particles.size(), 0);
  const std::vector<double>&bx = particles.bx, &by = particles.by;
  const auto row_begin = [&](int row) {
    return start[static_cast<std::size_t>(std::min(row, ny)) * nx];
  };
  team.run(static_cast<std::size_t>(ny), [&](int, std::size_t row_first, std::size_t row_end) {
    std::vector<double> halves[2];  // of the row's slots, in the two rows above
    for (int row = static_cast<int>(row_first); row < static_cast<int>(row_end); ++row) {
      const std::uint32_t first = row_begin(row), last = row_begin(row + 1);
      for (int q = 0; q < 2; ++q) {
        // Apart from the walks, and not in a clone: FMA contraction would change the
        // half-widths, the windows and so the lanes of the pair loop.
        halves[q].resize(last - first);
        const double edge = y0 + (row + 1 + q) * side;
        for (std::uint32_t s = first; s < last; ++s) {
          const double gap = std::max(0.0, edge - by[s]);
          halves[q][s - first] = std::sqrt(std::max(0.0, reach * reach - gap * gap));
        }
      }
      const std::uint32_t begins[4] = {first, last, row_begin(row + 2), row_begin(row + 3)};
      const bool exists[2] = {row + 1 < ny, row + 2 < ny};
      const double* half_widths[2] = {halves[0].data(), halves[1].data()};
      windows_of_row(bx.data(), begins, exists, half_widths, reach, window.data());
    }
  });
}

}  // namespace sweep::engine
