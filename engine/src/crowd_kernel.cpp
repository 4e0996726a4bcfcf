#include "crowd_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fast_exp.hpp"
#include "sweep/engine/simulation.hpp"

namespace sweep::engine {
namespace {

template <typename T>
void reorder(std::vector<T>& values, const std::vector<std::uint32_t>& order,
             std::vector<T>& scratch) {
  scratch.resize(values.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = values[order[k]];
  values.swap(scratch);
}

// SIMD lanes of the pair loop, fixed in the source so that every instruction set sums the
// same partial sums in the same order.
constexpr std::size_t kLanes = 8;
constexpr double kFarAway = 1e10;  // padding particles: beyond any cutoff

// The candidates of one cell's half neighbourhood: the cell itself, the two cells to its
// right and the five cells in each of the two rows above, copied into contiguous arrays and
// padded to a multiple of kLanes with far-away weightless dummies. Every pair of particles
// within two cells meets in exactly one block: each pair is evaluated once, and its share
// for the second particle collects in the block's own sums until scatter().
struct NeighbourBlock {
  // Position, weight m_j in the average, momentum m_j v_j, and 1 if m_j > 0 (a neighbour).
  std::vector<double> x, y, weight, mvx, mvy, counts;
  std::vector<double> sw, swx, swy, count, fx, fy;  // pair sums of the candidates
  struct Segment {
    std::uint32_t slot, offset, length;
  };
  std::vector<Segment> segments;

  void clear() {
    for (auto* v : {&x, &y, &weight, &mvx, &mvy, &counts}) v->clear();
    segments.clear();
  }
  void append(const CrowdParticles& p, std::uint32_t lo, std::uint32_t hi) {
    if (hi <= lo) return;
    segments.push_back({lo, static_cast<std::uint32_t>(x.size()), hi - lo});
    x.insert(x.end(), p.x.begin() + lo, p.x.begin() + hi);
    y.insert(y.end(), p.y.begin() + lo, p.y.begin() + hi);
    weight.insert(weight.end(), p.weight.begin() + lo, p.weight.begin() + hi);
    mvx.insert(mvx.end(), p.mvx.begin() + lo, p.mvx.begin() + hi);
    mvy.insert(mvy.end(), p.mvy.begin() + lo, p.mvy.begin() + hi);
    counts.insert(counts.end(), p.counts.begin() + lo, p.counts.begin() + hi);
  }
  void pad() {
    while (x.size() % kLanes != 0) {
      x.push_back(kFarAway), y.push_back(kFarAway);
      weight.push_back(0), mvx.push_back(0), mvy.push_back(0), counts.push_back(0);
    }
    for (auto* v : {&sw, &swx, &swy, &count, &fx, &fy}) v->assign(x.size(), 0.0);
  }
  // Adds the candidates' sums to the particles' sums, segment by segment.
  void scatter(CrowdParticles& p) const {
    for (const Segment& g : segments) {
      const std::size_t n = g.length;
      double* __restrict out[] = {p.sum_w.data() + g.slot,   p.sum_wvx.data() + g.slot,
                                  p.sum_wvy.data() + g.slot, p.sum_count.data() + g.slot,
                                  p.sum_fx.data() + g.slot,  p.sum_fy.data() + g.slot};
      const double* __restrict in[] = {sw.data() + g.offset,  swx.data() + g.offset,
                                       swy.data() + g.offset, count.data() + g.offset,
                                       fx.data() + g.offset,  fy.data() + g.offset};
      for (int a = 0; a < 6; ++a) {
        double* __restrict o = out[a];
        const double* __restrict v = in[a];
#pragma omp simd
        for (std::size_t k = 0; k < n; ++k) o[k] += v[k];
      }
    }
  }
};

struct PairSums {
  double weight = 0, weighted_vx = 0, weighted_vy = 0, count = 0, fx = 0, fy = 0;
};

// Lane sums of one particle's pairs, and the nearest squared distance seen (to find the
// rare chunks with a contact).
struct LaneSums {
  double sw[kLanes] = {}, swx[kLanes] = {}, swy[kLanes] = {}, count[kLanes] = {};
};

// One chunk of kLanes candidates for the particle at block position i. kFirst: the chunk
// holding i itself, where only the candidates after i count (each pair once). kUnitRange:
// eta <= 1, so the exponent lies in [-1, 0] and a short polynomial replaces exp().
template <bool kFirst, bool kUnitRange>
[[gnu::always_inline]] inline double pair_chunk(NeighbourBlock& block, std::size_t base,
                                                std::size_t i, LaneSums& lanes,
                                                const KernelConstants& k) {
  const double* __restrict x = block.x.data();
  const double* __restrict y = block.y.data();
  const double* __restrict weight = block.weight.data();
  const double* __restrict mvx = block.mvx.data();
  const double* __restrict mvy = block.mvy.data();
  const double* __restrict counts = block.counts.data();
  double* __restrict acc_w = block.sw.data();
  double* __restrict acc_wx = block.swx.data();
  double* __restrict acc_wy = block.swy.data();
  double* __restrict acc_count = block.count.data();
  const double xi = x[i], yi = y[i], wi = weight[i], wvxi = mvx[i], wvyi = mvy[i];
  const double ci = counts[i];
  const double h2 = k.h2, gauss = k.gauss;
  double nearest = kFarAway;
#pragma omp simd reduction(min : nearest)
  for (std::size_t l = 0; l < kLanes; ++l) {
    const std::size_t j = base + l;
    const double dx = xi - x[j];
    const double dy = yi - y[j];
    double r2 = dx * dx + dy * dy;
    if constexpr (kFirst) r2 = j > i ? r2 : kFarAway;
    const double inside = r2 <= h2 ? 1.0 : 0.0;  // a 0/1 factor: selects would not vectorize
    const double r2_in = r2 < h2 ? r2 : h2;      // keeps the exponent in [-eta, 0]
    const double w =
        inside * (kUnitRange ? exp_unit_interval(-gauss * r2_in) : exp_nonpositive(-gauss * r2_in));
    lanes.sw[l] += w * weight[j];
    lanes.swx[l] += w * mvx[j];
    lanes.swy[l] += w * mvy[j];
    lanes.count[l] += inside * counts[j];
    acc_w[j] += w * wi;
    acc_wx[j] += w * wvxi;
    acc_wy[j] += w * wvyi;
    acc_count[j] += inside * ci;
    nearest = nearest < r2 ? nearest : r2;
  }
  return nearest;
}

// Contact forces of the chunk's overlapping pairs (sqrt and divide, rare).
[[gnu::always_inline]] inline void contact_chunk(NeighbourBlock& block, std::size_t base,
                                                 std::size_t i, PairSums& sums,
                                                 const KernelConstants& k) {
  const double xi = block.x[i], yi = block.y[i];
  for (std::size_t j = std::max(base, i + 1); j < base + kLanes; ++j) {
    const double dx = xi - block.x[j];
    const double dy = yi - block.y[j];
    const double r2 = dx * dx + dy * dy;
    if (!(r2 < k.d2 && r2 > 0)) continue;
    const double r = std::sqrt(r2);
    const double f = k.kn * (k.d - r) / r;  // kn (d - r) along the unit vector (dx, dy)/r
    sums.fx += f * dx;
    sums.fy += f * dy;
    block.fx[j] -= f * dx;
    block.fy[j] -= f * dy;
  }
}

// Pairs of the particle at block position i with the candidates after it: its own sums are
// returned, the candidates' shares go to the block's sums (the pair's Gaussian weight and
// contact force are symmetric). The Gaussian part runs for every candidate in fixed lanes.
template <bool kUnitRange>
[[gnu::always_inline]] inline PairSums sum_pairs(NeighbourBlock& block, std::size_t i,
                                                 const KernelConstants& k) {
  LaneSums lanes;
  PairSums sums;
  const std::size_t first = i / kLanes * kLanes, n = block.x.size();
  if (pair_chunk<true, kUnitRange>(block, first, i, lanes, k) < k.d2)
    contact_chunk(block, first, i, sums, k);
  for (std::size_t base = first + kLanes; base < n; base += kLanes)
    if (pair_chunk<false, kUnitRange>(block, base, i, lanes, k) < k.d2)
      contact_chunk(block, base, i, sums, k);
  for (std::size_t l = 0; l < kLanes; ++l) {
    sums.weight += lanes.sw[l];
    sums.weighted_vx += lanes.swx[l];
    sums.weighted_vy += lanes.swy[l];
    sums.count += lanes.count[l];
  }
  return sums;
}

// Compiled for AVX-512, AVX2 and baseline x86-64; the loader picks the best the CPU has.
template <bool kUnitRange>
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void accumulate_rows(
    CrowdParticles& p, const CellGrid& grid, int row_begin, int row_end, const KernelConstants& k) {
  NeighbourBlock block;
  const std::uint32_t* start = grid.start.data();
  for (int cy = row_begin; cy < row_end; ++cy) {
    for (int cx = 0; cx < grid.nx; ++cx) {
      const std::size_t c = static_cast<std::size_t>(cy) * grid.nx + cx;
      if (start[c] == start[c + 1]) continue;
      block.clear();
      // The cell and the two to its right, then the two rows above.
      block.append(p, start[c], start[cy * grid.nx + std::min(cx + 2, grid.nx - 1) + 1]);
      const int col_lo = std::max(cx - 2, 0), col_hi = std::min(cx + 2, grid.nx - 1);
      for (int row = cy + 1; row <= std::min(cy + 2, grid.ny - 1); ++row)
        block.append(p, start[row * grid.nx + col_lo], start[row * grid.nx + col_hi + 1]);
      block.pad();
      const std::uint32_t in_cell = start[c + 1] - start[c];
      for (std::uint32_t i = 0; i < in_cell; ++i) {
        const PairSums sums = sum_pairs<kUnitRange>(block, i, k);
        const std::size_t s = start[c] + i;
        p.sum_w[s] += sums.weight;
        p.sum_wvx[s] += sums.weighted_vx;
        p.sum_wvy[s] += sums.weighted_vy;
        p.sum_count[s] += sums.count;
        p.sum_fx[s] += sums.fx;
        p.sum_fy[s] += sums.fy;
      }
      block.scatter(p);
    }
  }
}

}  // namespace

void CrowdParticles::load(const ParticleState& state, const ModelParams& model) {
  const std::size_t n = state.size();
  n_agents = state.n_agents;
  x.resize(n), y.resize(n), vx.resize(n), vy.resize(n), ax.resize(n), ay.resize(n);
  bx.resize(n), by.resize(n);
  for (auto* sums : {&sum_w, &sum_wvx, &sum_wvy, &sum_count, &sum_fx, &sum_fy})
    sums->assign(n, 0.0);
  weight.resize(n), counts.resize(n), mvx.resize(n), mvy.resize(n), mobile.resize(n);
  vcx.assign(n, 0.0), vcy.assign(n, 0.0), neighbours.assign(n, 0);
  id.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    x[k] = state.r[k].x(), y[k] = state.r[k].y();
    vx[k] = state.v[k].x(), vy[k] = state.v[k].y();
    const bool has_a = k < state.a.size();
    ax[k] = has_a ? state.a[k].x() : 0.0, ay[k] = has_a ? state.a[k].y() : 0.0;
    // Equal masses: walls weigh m in the average, or nothing if they are left out of it.
    weight[k] = k < n_agents || model.walls_in_average ? model.m : 0.0;
    counts[k] = weight[k] > 0 ? 1.0 : 0.0;
    mobile[k] = k < n_agents ? 1.0 : 0.0;
    id[k] = static_cast<std::uint32_t>(k);
    const bool binned = state.r_binned.size() == n;
    bx[k] = binned ? state.r_binned[k].x() : x[k];
    by[k] = binned ? state.r_binned[k].y() : y[k];
  }
}

void CrowdParticles::update_momenta(std::size_t begin, std::size_t end) {
  for (std::size_t s = begin; s < end; ++s) {
    mvx[s] = weight[s] * vx[s];
    mvy[s] = weight[s] * vy[s];
  }
}

void CrowdParticles::store(ParticleState& state) const {
  const std::size_t n = size();
  state.r.resize(n), state.v.resize(n), state.a.resize(n), state.r_binned.resize(n);
  for (std::size_t s = 0; s < n; ++s) {
    state.r_binned[id[s]] = Vec2(bx[s], by[s]);
    state.r[id[s]] = Vec2(x[s], y[s]);
    state.v[id[s]] = Vec2(vx[s], vy[s]);
    state.a[id[s]] = Vec2(ax[s], ay[s]);
  }
}

ForceField CrowdParticles::force_field(std::size_t agents, double mass) const {
  ForceField field;
  field.force.resize(agents), field.crowd_velocity.resize(agents), field.neighbours.resize(agents);
  for (std::size_t s = 0; s < size(); ++s) {
    if (!is_agent(s)) continue;
    field.force[id[s]] = mass * Vec2(ax[s], ay[s]);
    field.crowd_velocity[id[s]] = Vec2(vcx[s], vcy[s]);
    field.neighbours[id[s]] = neighbours[s];
  }
  return field;
}

void CrowdParticles::permute(const std::vector<std::uint32_t>& order) {
  std::vector<double> scratch;
  for (std::vector<double>* values :
       {&x, &y, &vx, &vy, &ax, &ay, &bx, &by, &weight, &counts, &mvx, &mvy, &mobile, &vcx, &vcy})
    reorder(*values, order, scratch);
  std::vector<int> int_scratch;
  reorder(neighbours, order, int_scratch);
  std::vector<std::uint32_t> id_scratch;
  reorder(id, order, id_scratch);
}

void CellGrid::build(CrowdParticles& particles, double min_side) {
  const std::size_t n = particles.size();
  const auto [xmin, xmax] = std::minmax_element(particles.bx.begin(), particles.bx.end());
  const auto [ymin, ymax] = std::minmax_element(particles.by.begin(), particles.by.end());
  side = min_side;
  x0 = (n ? *xmin : 0.0) - 0.5 * side;
  y0 = (n ? *ymin : 0.0) - 0.5 * side;
  const double width = (n ? *xmax : 0.0) - x0, height = (n ? *ymax : 0.0) - y0;
  if (!(width / side < 1e5 && height / side < 1e5))
    throw BlowUpError("blow-up: particles spread over more than 1e5 cells");
  nx = static_cast<int>(width / side) + 1;
  ny = static_cast<int>(height / side) + 1;
  const std::size_t cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);

  std::vector<std::int32_t> cell_of(n);
  std::vector<std::uint32_t> slot_of_id(n);
  start.assign(cells + 1, 0);
  for (std::size_t s = 0; s < n; ++s) {
    const int cx = std::clamp(static_cast<int>((particles.bx[s] - x0) / side), 0, nx - 1);
    const int cy = std::clamp(static_cast<int>((particles.by[s] - y0) / side), 0, ny - 1);
    cell_of[s] = cy * nx + cx;
    ++start[static_cast<std::size_t>(cell_of[s]) + 1];
    slot_of_id[particles.id[s]] = static_cast<std::uint32_t>(s);
  }
  for (std::size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
  // Counting sort visiting particles by id: within a cell they are ordered by id.
  std::vector<std::uint32_t> order(n);
  std::vector<std::uint32_t> next(start.begin(), start.end() - 1);
  for (std::uint32_t s : slot_of_id) order[next[static_cast<std::size_t>(cell_of[s])]++] = s;
  particles.permute(order);
  cell.resize(n);
  for (std::size_t k = 0; k < n; ++k) cell[k] = cell_of[order[k]];
}

CrowdKernel::CrowdKernel(const ModelParams& model)
    : k_{model.d,
         model.d * model.d,
         model.h * model.h,
         model.eta / (model.h * model.h),
         model.kn,
         model.m,
         model.beta,
         model.alpha,
         model.Cv * model.d,
         model.gx,
         model.gy},
      unit_range_(model.eta <= 1) {}

std::size_t CrowdKernel::tiles(const CellGrid& grid, int phase) {
  const std::size_t all = (static_cast<std::size_t>(grid.ny) + kTileRows - 1) / kTileRows;
  return phase == 0 ? (all + 1) / 2 : all / 2;
}

double CrowdKernel::tile_cost(const CellGrid& grid, int phase, std::size_t tile) {
  const int row = static_cast<int>((2 * tile + static_cast<std::size_t>(phase)) * kTileRows);
  const std::uint32_t* start = grid.start.data();
  const auto range = [&](int r, int c0, int c1) {  // slots in cells c0..c1 of row r
    return static_cast<double>(start[r * grid.nx + c1 + 1] - start[r * grid.nx + c0]);
  };
  double cost = 0;
  for (int cy = row; cy < std::min(row + kTileRows, grid.ny); ++cy) {
    for (int cx = 0; cx < grid.nx; ++cx) {
      const double in_cell = range(cy, cx, cx);
      if (in_cell == 0) continue;
      // Each particle of the cell sweeps the cell's half-neighbourhood block.
      double block = range(cy, cx, std::min(cx + 2, grid.nx - 1));
      for (int r = cy + 1; r <= std::min(cy + 2, grid.ny - 1); ++r)
        block += range(r, std::max(cx - 2, 0), std::min(cx + 2, grid.nx - 1));
      cost += in_cell * (block + kLanes);
    }
  }
  return cost;
}

void CrowdKernel::accumulate(CrowdParticles& particles, const CellGrid& grid, int phase,
                             std::size_t tile_begin, std::size_t tile_end) const {
  for (std::size_t t = tile_begin; t < tile_end; ++t) {
    const int row = static_cast<int>((2 * t + static_cast<std::size_t>(phase)) * kTileRows);
    const int row_end = std::min(row + kTileRows, grid.ny);
    if (unit_range_)
      accumulate_rows<true>(particles, grid, row, row_end, k_);
    else
      accumulate_rows<false>(particles, grid, row, row_end, k_);
  }
}

void CrowdKernel::finish(CrowdParticles& p, std::size_t begin, std::size_t end) const {
  const KernelConstants& k = k_;
  for (std::size_t s = begin; s < end; ++s) {
    if (p.is_agent(s)) {
      // v_c = sum m_j W_ij v_j / sum m_j W_ij; at rest (0) with fewer than 2 neighbours.
      const bool crowded = p.sum_count[s] >= 2;
      const double vcx = crowded ? p.sum_wvx[s] / p.sum_w[s] : 0.0;
      const double vcy = crowded ? p.sum_wvy[s] / p.sum_w[s] : 0.0;
      const double vxi = p.vx[s], vyi = p.vy[s];
      const double speed = std::sqrt(vxi * vxi + vyi * vyi);
      const double thrust = speed > 0 ? k.m * (k.beta - k.alpha * speed) / speed : 0.0;
      const double fx = p.sum_fx[s] + thrust * vxi - k.drag * (vxi - vcx) + k.m * k.gx;
      const double fy = p.sum_fy[s] + thrust * vyi - k.drag * (vyi - vcy) + k.m * k.gy;
      p.ax[s] = fx / k.m;
      p.ay[s] = fy / k.m;
      p.vcx[s] = vcx;
      p.vcy[s] = vcy;
      p.neighbours[s] = static_cast<int>(p.sum_count[s]);
    }
    p.sum_w[s] = p.sum_wvx[s] = p.sum_wvy[s] = p.sum_count[s] = p.sum_fx[s] = p.sum_fy[s] = 0;
  }
}

}  // namespace sweep::engine
