#include "sweep/engine/circular_arena.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>

#include "sweep/engine/random_stream.hpp"

namespace sweep::engine {
namespace {

// Triangular lattice points with spacing `a`, rotated and shifted, inside radius rc.
std::vector<Vec2> lattice_in_disk(double a, double rc, double angle, Vec2 shift) {
  std::vector<Vec2> points;
  const double row = a * std::sqrt(3.0) / 2;
  const int rows = static_cast<int>(std::ceil(rc / row)) + 2;
  const int cols = static_cast<int>(std::ceil(rc / a)) + 2;
  const double c = std::cos(angle), s = std::sin(angle);
  for (int j = -rows; j <= rows; ++j) {
    for (int i = -cols; i <= cols; ++i) {
      const Vec2 p((i + 0.5 * (j & 1)) * a + shift.x(), j * row + shift.y());
      const Vec2 q(c * p.x() - s * p.y(), s * p.x() + c * p.y());
      if (q.norm() <= rc) points.push_back(q);
    }
  }
  return points;
}

// Pushes overlapping centres apart (Jacobi sweeps over a cell grid of side d) while keeping
// them inside radius rc; returns the largest overlap left.
double remove_overlaps(std::vector<Vec2>& p, double d, double rc, int sweeps) {
  const int cells = std::max(1, static_cast<int>(2 * rc / d));
  const double side = 2 * rc / cells;
  std::vector<std::vector<std::uint32_t>> bins(static_cast<std::size_t>(cells * cells));
  std::vector<Vec2> shift(p.size());
  auto bin_of = [&](const Vec2& q, int axis) {
    return std::clamp(static_cast<int>((q[axis] + rc) / side), 0, cells - 1);
  };
  double worst = 0;
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    for (auto& bin : bins) bin.clear();
    for (std::size_t k = 0; k < p.size(); ++k)
      bins[static_cast<std::size_t>(bin_of(p[k], 1) * cells + bin_of(p[k], 0))].push_back(
          static_cast<std::uint32_t>(k));
    std::fill(shift.begin(), shift.end(), Vec2::Zero());
    worst = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const int cx = bin_of(p[i], 0), cy = bin_of(p[i], 1);
      for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, cells - 1); ++y)
        for (int x = std::max(cx - 1, 0); x <= std::min(cx + 1, cells - 1); ++x)
          for (std::uint32_t j : bins[static_cast<std::size_t>(y * cells + x)]) {
            if (j == i) continue;
            const Vec2 delta = p[i] - p[j];
            const double r = delta.norm();
            if (r >= d || r == 0) continue;
            worst = std::max(worst, d - r);
            shift[i] += 0.55 * (d - r) * delta / r;  // a little past half: converges faster
          }
    }
    if (worst < 1e-6 * d) break;
    for (std::size_t k = 0; k < p.size(); ++k) {
      p[k] += shift[k];
      if (p[k].norm() > rc) p[k] *= rc / p[k].norm();
    }
  }
  return worst;
}

}  // namespace

std::vector<Vec2> wall_ring(const ModelParams& model, const ArenaParams& arena) {
  const double radius = arena.R + model.d / 2;
  const double spacing = arena.wall_spacing > 0 ? arena.wall_spacing : model.d / 2;
  const int count = static_cast<int>(std::ceil(2 * std::numbers::pi * radius / spacing));
  std::vector<Vec2> walls(count);
  for (int k = 0; k < count; ++k) {
    const double phi = 2 * std::numbers::pi * k / count;
    walls[k] = Vec2(radius * std::cos(phi), radius * std::sin(phi));
  }
  return walls;
}

ParticleState initial_state(const SimulationParams& params) {
  const ModelParams& model = params.model;
  const ArenaParams& arena = params.arena;
  const std::size_t n = static_cast<std::size_t>(arena.agent_count());
  RandomStream random(arena.seed);

  // Largest lattice spacing that holds n centres in the disk of radius R - d/2, sites kept
  // (a - d)/2 inside it so that jitter of that size cannot reach the wall. Small arenas and
  // dense crowds do not fit a lattice: the overlaps are relaxed away, which near the packing
  // limit succeeds for some lattice orientations and not others, so a failed attempt draws
  // a new orientation and shift from the same stream (deterministic for a seed).
  const double rc = arena.R - model.d / 2;
  constexpr int kAttempts = 16;
  std::vector<Vec2> sites;
  double overlap = 0;
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    const double angle = random.uniform() * std::numbers::pi / 3;
    const double shift_x = random.uniform();  // two statements: argument order is unspecified
    const Vec2 shift(shift_x, random.uniform());
    auto sites_at = [&](double spacing) {
      const double margin = std::max(0.0, spacing - model.d) / 2;
      return lattice_in_disk(spacing, rc - margin, angle, shift * spacing);
    };
    double lo = 0.5 * model.d, hi = 2 * arena.R + model.d;
    if (sites_at(lo).size() < n)
      throw ParameterError(arena.N > 0 ? "N" : "density", arena.N > 0 ? arena.N : arena.density,
                           "the agents do not fit in R = " + std::to_string(arena.R) +
                               " m; use fewer agents or a larger R");
    for (int iteration = 0; iteration < 60; ++iteration) {
      const double mid = 0.5 * (lo + hi);
      (sites_at(mid).size() >= n ? lo : hi) = mid;
    }
    const double a = lo;
    sites = sites_at(a);
    random.shuffle(sites);
    sites.resize(n);
    const double jitter = 0.5 * std::max(0.0, a - model.d) * (1 - 1e-9);
    for (Vec2& site : sites) {
      const double phi = 2 * std::numbers::pi * random.uniform();
      site += jitter * std::sqrt(random.uniform()) * Vec2(std::cos(phi), std::sin(phi));
    }
    overlap = a < model.d ? remove_overlaps(sites, model.d, rc, 20000) : 0;
    if (overlap < 1e-6 * model.d) break;
  }
  if (overlap >= 1e-6 * model.d)
    throw ParameterError(arena.N > 0 ? "N" : "density", arena.N > 0 ? arena.N : arena.density,
                         "could not place " + std::to_string(n) +
                             " agents without overlap in R = " + std::to_string(arena.R) +
                             " m (area fraction " + std::to_string(arena.area_fraction(model.d)) +
                             ", " + std::to_string(kAttempts) +
                             " lattice orientations tried); use fewer agents or a larger R");

  ParticleState state;
  state.n_agents = n;
  for (const Vec2& site : sites) {
    state.r.push_back(site);
    const double theta = 2 * std::numbers::pi * random.uniform();
    state.v.push_back(arena.v0 * Vec2(std::cos(theta), std::sin(theta)));
  }
  for (const Vec2& w : wall_ring(model, arena)) {
    state.r.push_back(w);
    state.v.push_back(Vec2::Zero());
  }
  state.a.assign(state.r.size(), Vec2::Zero());
  return state;
}

double arena_radius(const ParticleState& state, double d) {
  if (state.n_walls() == 0) return 0.0;
  double sum = 0;
  for (std::size_t k = state.n_agents; k < state.size(); ++k) sum += state.r[k].norm();
  return sum / static_cast<double>(state.n_walls()) - d / 2;
}

}  // namespace sweep::engine
