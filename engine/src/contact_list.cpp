#include "contact_list.hpp"

#include <algorithm>
#include <cmath>
#include <ranges>
#include <utility>

namespace sweep::engine {
namespace {

// The first index in [lo, hi) where `before` turns false (it is true, then false).
template <typename Index, typename Before>
Index first_slot(Index lo, Index hi, const Before& before) {
  const auto slots = std::views::iota(lo, hi);
  return lo + static_cast<Index>(std::ranges::partition_point(slots, before) - slots.begin());
}

}  // namespace

void ContactList::build(const CrowdParticles& p, const CellGrid& grid, double reach,
                        WorkerTeam& team) {
  const std::size_t n = p.size();
  const double reach2 = reach * reach;
  const double* bx = p.bx.data();
  const double* by = p.by.data();
  const auto row_begin = [&](int row) {
    return grid.start[static_cast<std::size_t>(row) * grid.nx];
  };
  // First slot in [lo, hi) of a row whose binned x is >= key (rows are sorted by it).
  const auto first_at = [bx](std::uint32_t lo, std::uint32_t hi, double key) {
    return first_slot(lo, hi, [&](std::uint32_t j) { return bx[j] < key; });
  };
  const double slack = 1e-9 * reach;  // coordinates carry round-off of ~1e-15 m
  start_.resize(n + 1);
  start_[0] = 0;
  found_.resize(static_cast<std::size_t>(team.size()));
  // Each thread finds the pairs of its run of slots [begin, end): those of its own slots'
  // windows, and those in the windows of earlier slots that reach into the run (the windows
  // of a slot span its own row and the two above, so these start two rows lower). The
  // pairs come in ascending first slot, each first slot's partners ascending; so does each
  // list filled from them: the same for any split.
  team.run(n, [&](int thread, std::size_t begin, std::size_t end) {
    // Local, not found_[thread] itself: the threads' vector headers share a cache line.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs =
        std::move(found_[static_cast<std::size_t>(thread)]);
    pairs.clear();
    const auto first = static_cast<std::uint32_t>(begin), last = static_cast<std::uint32_t>(end);
    int row = static_cast<int>(std::upper_bound(grid.start.begin(), grid.start.end(), first) -
                               grid.start.begin() - 1) /
              grid.nx;
    row = std::max(0, row - 2);
    for (std::uint32_t s = row_begin(row); s < last; ++s) {
      while (s >= row_begin(row + 1)) ++row;  // the row of s
      const std::uint32_t* w = grid.window.data() + CellGrid::kWindows * s;
      const double xs = bx[s], ys = by[s];
      // Of each window (an h-cutoff's candidates), the part within reach in x, widened by far
      // more than round-off: the same pairs as the whole window, at a tenth of the tests.
      std::uint32_t ranges[3][2] = {{s + 1, first_at(s + 1, w[0], xs + reach + slack)}};
      for (int q = 0; q < 2; ++q) {
        const std::uint32_t lo = w[1 + 2 * q], hi = w[2 + 2 * q];
        const double gap = std::max(0.0, grid.y0 + (row + 1 + q) * grid.side - ys - slack);
        const double half = gap < reach ? std::sqrt(reach2 - gap * gap) + slack : -1.0;
        ranges[1 + q][0] = half < 0 ? hi : first_at(lo, hi, xs - half);
        ranges[1 + q][1] = half < 0 ? hi : first_at(ranges[1 + q][0], hi, xs + half);
      }
      // Partners of an earlier slot that lie in the run; of an own slot, all of them.
      const std::uint32_t from = s < first ? first : 0;
      for (const auto& range : ranges)
        for (std::uint32_t j = std::max(range[0], from); j < range[1]; ++j) {
          const double dx = xs - bx[j], dy = ys - by[j];
          if (dx * dx + dy * dy < reach2) pairs.emplace_back(s, j);
        }
    }
    for (std::uint32_t s = first; s < last; ++s) start_[s + 1] = 0;
    for (const auto& [s, j] : pairs) {
      if (s >= first) ++start_[s + 1];
      if (j >= first && j < last) ++start_[j + 1];
    }
    found_[static_cast<std::size_t>(thread)] = std::move(pairs);
  });
  for (std::size_t s = 0; s < n; ++s) start_[s + 1] += start_[s];
  partner_.resize(start_[n]);
  team.run(n, [&](int thread, std::size_t begin, std::size_t end) {
    const auto first = static_cast<std::uint32_t>(begin), last = static_cast<std::uint32_t>(end);
    std::vector<std::uint32_t> next(start_.begin() + first, start_.begin() + last);
    for (const auto& [s, j] : found_[static_cast<std::size_t>(thread)]) {
      if (s >= first) partner_[next[s - first]++] = j;
      if (j >= first && j < last) partner_[next[j - first]++] = s;
    }
  });
}

namespace {

// The per-particle part of accelerations(), branch-free and cloned like the pair loop so
// that it vectorizes: thrust, drag toward the held v_c, the contact sums (reset to zero).
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void finish_held(
    CrowdParticles& p, std::size_t begin, std::size_t end, const CrowdForceLaw& law_in) {
  const CrowdForceLaw law = law_in;  // a local copy: the stores below cannot alias it
  const double* __restrict vx = p.vx.data();
  const double* __restrict vy = p.vy.data();
  const double* __restrict vcx = p.vcx.data();
  const double* __restrict vcy = p.vcy.data();
  const double* __restrict mobile = p.mobile.data();
  double* __restrict sfx = p.sum_fx.data();
  double* __restrict sfy = p.sum_fy.data();
  double* __restrict ax = p.ax.data();
  double* __restrict ay = p.ay.data();
#pragma omp simd
  for (std::size_t s = begin; s < end; ++s) {
    law.acceleration(vx[s], vy[s], vcx[s], vcy[s], sfx[s], sfy[s], mobile[s], ax[s], ay[s]);
    sfx[s] = sfy[s] = 0;
  }
}

}  // namespace

void ContactList::accelerations(CrowdParticles& p, std::size_t begin, std::size_t end,
                                const CrowdForceLaw& law_in, const double* __restrict x,
                                const double* __restrict y) const {
  const CrowdForceLaw law = law_in;  // a local copy: the stores below cannot alias it
  const double* __restrict mobile = p.mobile.data();
  double* __restrict sfx = p.sum_fx.data();
  double* __restrict sfy = p.sum_fy.data();
  const std::uint32_t* __restrict partner = partner_.data();
  for (std::size_t s = begin; s < end; ++s) {
    if (mobile[s] == 0) continue;  // walls: the force law does not move them
    const double xi = x[s], yi = y[s];
    double fx = 0, fy = 0;
    for (std::uint32_t q = start_[s]; q < start_[s + 1]; ++q) {
      const std::uint32_t j = partner[q];
      const double dx = xi - x[j], dy = yi - y[j];
      const double r2 = dx * dx + dy * dy;
      if (!law.in_contact(r2)) continue;
      const double f = law.contact_over_r(r2);
      fx += f * dx;
      fy += f * dy;
    }
    sfx[s] = fx, sfy[s] = fy;
  }
  finish_held(p, begin, end, law);
}

std::size_t ContactList::slot_at_share(double share) const {
  const std::size_t n = start_.size() - 1;
  const double target = share * work_before(n);
  return first_slot(std::size_t{0}, n, [&](std::size_t s) { return work_before(s) < target; });
}

}  // namespace sweep::engine
