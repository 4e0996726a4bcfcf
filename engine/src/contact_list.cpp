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
  above_.resize(n);
  lowest_from_.resize(n + 1);
  team.run(n, [&](int thread, std::size_t begin, std::size_t end) {
    const auto first = static_cast<std::uint32_t>(begin), last = static_cast<std::uint32_t>(end);
    std::vector<std::uint32_t> next(start_.begin() + first, start_.begin() + last);
    for (const auto& [s, j] : found_[static_cast<std::size_t>(thread)]) {
      if (s >= first) partner_[next[s - first]++] = j;
      if (j >= first && j < last) partner_[next[j - first]++] = s;
    }
    for (std::uint32_t s = first; s < last; ++s)  // the partners above s follow those below
      above_[s] = static_cast<std::uint32_t>(
          std::upper_bound(partner_.begin() + start_[s], partner_.begin() + start_[s + 1], s) -
          partner_.begin());
  });
  lowest_from_[n] = static_cast<std::uint32_t>(n);
  for (std::size_t s = n; s-- > 0;) {
    const std::uint32_t lowest = start_[s] < start_[s + 1] ? partner_[start_[s]] : s;
    lowest_from_[s] = std::min(lowest_from_[s + 1], lowest);
  }
}

std::size_t ContactList::slot_at_share(double share) const {
  const std::size_t n = start_.size() - 1;
  const double target = share * work_before(n);
  return first_slot(std::size_t{0}, n, [&](std::size_t s) { return work_before(s) < target; });
}

}  // namespace sweep::engine
