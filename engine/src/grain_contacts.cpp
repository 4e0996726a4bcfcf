#include "grain_contacts.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace sweep::engine {

std::vector<int> touching_counts(const ParticleState& state, double reach) {
  const std::size_t n = state.size();
  std::vector<int> counts(state.n_agents, 0);
  if (n == 0 || state.n_agents == 0) return counts;
  double xmin = state.r[0].x(), xmax = xmin, ymin = state.r[0].y(), ymax = ymin;
  for (const Vec2& p : state.r) {
    xmin = std::min(xmin, p.x()), xmax = std::max(xmax, p.x());
    ymin = std::min(ymin, p.y()), ymax = std::max(ymax, p.y());
  }
  // Cells of side >= reach; a stray grain far away widens the cells rather than the grid.
  const double area = (xmax - xmin + reach) * (ymax - ymin + reach);
  const double side = std::max(reach, std::sqrt(area / (4.0 * static_cast<double>(n))));
  const int nx = static_cast<int>((xmax - xmin) / side) + 1;
  const int ny = static_cast<int>((ymax - ymin) / side) + 1;
  std::vector<std::uint32_t> start(static_cast<std::size_t>(nx) * ny + 1, 0), order(n);
  std::vector<std::uint32_t> cell(n);
  for (std::size_t k = 0; k < n; ++k) {
    const int cx = std::min(nx - 1, static_cast<int>((state.r[k].x() - xmin) / side));
    const int cy = std::min(ny - 1, static_cast<int>((state.r[k].y() - ymin) / side));
    cell[k] = static_cast<std::uint32_t>(cy * nx + cx);
    ++start[cell[k] + 1];
  }
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<std::uint32_t> next(start.begin(), start.end() - 1);
  for (std::size_t k = 0; k < n; ++k) order[next[cell[k]]++] = static_cast<std::uint32_t>(k);
  const double reach2 = reach * reach;
  for (std::size_t i = 0; i < state.n_agents; ++i) {
    const int cx = static_cast<int>(cell[i] % static_cast<std::uint32_t>(nx));
    const int cy = static_cast<int>(cell[i] / static_cast<std::uint32_t>(nx));
    int count = 0;
    for (int y = std::max(0, cy - 1); y <= std::min(ny - 1, cy + 1); ++y)
      for (int x = std::max(0, cx - 1); x <= std::min(nx - 1, cx + 1); ++x) {
        const std::size_t c = static_cast<std::size_t>(y) * nx + x;
        for (std::uint32_t s = start[c]; s < start[c + 1]; ++s)
          if (order[s] != i && (state.r[order[s]] - state.r[i]).squaredNorm() <= reach2) ++count;
      }
    counts[i] = count;
  }
  return counts;
}

}  // namespace sweep::engine
