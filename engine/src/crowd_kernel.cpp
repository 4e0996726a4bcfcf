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

struct KernelConstants {
  double d, d2, h2, gauss, kn, m, beta, alpha, drag, gx, gy;
};

// SIMD lanes of the pair loop, fixed in the source so that every instruction set sums the
// same partial sums in the same order.
constexpr std::size_t kLanes = 8;
constexpr double kFarAway = 1e10;  // padding particles: beyond any cutoff

// The candidates of one cell's 5 x 5 neighbourhood, copied into contiguous arrays (the 5
// row ranges joined) and padded to a multiple of kLanes with far-away weightless dummies.
struct NeighbourBlock {
  std::vector<double> x, y, vx, vy, weight;
  void clear() {
    for (auto* v : {&x, &y, &vx, &vy, &weight}) v->clear();
  }
  void append(const CrowdParticles& p, std::uint32_t lo, std::uint32_t hi) {
    x.insert(x.end(), p.x.begin() + lo, p.x.begin() + hi);
    y.insert(y.end(), p.y.begin() + lo, p.y.begin() + hi);
    vx.insert(vx.end(), p.vx.begin() + lo, p.vx.begin() + hi);
    vy.insert(vy.end(), p.vy.begin() + lo, p.vy.begin() + hi);
    weight.insert(weight.end(), p.weight.begin() + lo, p.weight.begin() + hi);
  }
  void pad() {
    while (x.size() % kLanes != 0) {
      x.push_back(kFarAway), y.push_back(kFarAway);
      vx.push_back(0), vy.push_back(0), weight.push_back(0);
    }
  }
};

struct PairSums {
  double weight = 0, weighted_vx = 0, weighted_vy = 0, count = 0, fx = 0, fy = 0;
};

// Sums over the block for the agent at (xi, yi). The Gaussian part runs for every
// candidate in fixed lanes; the contact part (sqrt and divide) only for the rare chunks
// with an overlap. The agent itself is in the block at distance 0 and is left out by
// r2 > 0 (two distinct particles never sit exactly on top of each other short of a blow-up).
[[gnu::always_inline]] inline PairSums sum_block(const NeighbourBlock& block, double xi, double yi,
                                                 const KernelConstants& k) {
  const double* __restrict x = block.x.data();
  const double* __restrict y = block.y.data();
  const double* __restrict vx = block.vx.data();
  const double* __restrict vy = block.vy.data();
  const double* __restrict weight = block.weight.data();
  const double h2 = k.h2, d2 = k.d2, gauss = k.gauss;
  double sw[kLanes] = {}, swx[kLanes] = {}, swy[kLanes] = {}, count[kLanes] = {};
  double fx = 0, fy = 0;
  const std::size_t n = block.x.size();
  for (std::size_t base = 0; base < n; base += kLanes) {
    double r2_lane[kLanes];
    double touching = 0;
#pragma omp simd reduction(max : touching)
    for (std::size_t l = 0; l < kLanes; ++l) {
      const std::size_t j = base + l;
      const double dx = xi - x[j];
      const double dy = yi - y[j];
      const double r2 = dx * dx + dy * dy;
      const double mass = weight[j];
      const double wj = ((r2 <= h2) & (r2 > 0)) ? mass : 0.0;
      const double r2_in = r2 < h2 ? r2 : h2;  // keeps the exponent in [-eta, 0]
      const double w = wj * exp_nonpositive(-gauss * r2_in);
      sw[l] += w;
      swx[l] += w * vx[j];
      swy[l] += w * vy[j];
      count[l] += wj > 0 ? 1.0 : 0.0;
      r2_lane[l] = r2;
      const double overlap = ((r2 < d2) & (r2 > 0)) ? 1.0 : 0.0;
      touching = touching > overlap ? touching : overlap;
    }
    if (touching == 0) continue;
    for (std::size_t l = 0; l < kLanes; ++l) {
      const double r2 = r2_lane[l];
      if (!((r2 < d2) & (r2 > 0))) continue;
      const std::size_t j = base + l;
      const double dx = xi - x[j];
      const double dy = yi - y[j];
      const double r = std::sqrt(r2);
      const double f = k.kn * (k.d - r) / r;  // kn (d - r) along the unit vector (dx, dy)/r
      fx += f * dx;
      fy += f * dy;
    }
  }
  PairSums sums;
  for (std::size_t l = 0; l < kLanes; ++l) {
    sums.weight += sw[l];
    sums.weighted_vx += swx[l];
    sums.weighted_vy += swy[l];
    sums.count += count[l];
  }
  sums.fx = fx;
  sums.fy = fy;
  return sums;
}

// Compiled for AVX-512, AVX2 and baseline x86-64; the loader picks the best the CPU has.
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void evaluate_cells(
    CrowdParticles& p, const CellGrid& grid, std::size_t cell_begin, std::size_t cell_end,
    const KernelConstants& k) {
  NeighbourBlock block;
  const std::uint32_t* start = grid.start.data();
  for (std::size_t c = cell_begin; c < cell_end; ++c) {
    bool has_agents = false;
    for (std::uint32_t s = start[c]; s < start[c + 1]; ++s) has_agents |= p.is_agent(s);
    if (!has_agents) continue;
    const int cx = static_cast<int>(c) % grid.nx, cy = static_cast<int>(c) / grid.nx;
    const int col_lo = std::max(cx - 2, 0), col_hi = std::min(cx + 2, grid.nx - 1);
    block.clear();
    for (int row = std::max(cy - 2, 0); row <= std::min(cy + 2, grid.ny - 1); ++row)
      block.append(p, start[row * grid.nx + col_lo], start[row * grid.nx + col_hi + 1]);
    block.pad();
    for (std::uint32_t s = start[c]; s < start[c + 1]; ++s) {
      if (!p.is_agent(s)) continue;
      const PairSums sums = sum_block(block, p.x[s], p.y[s], k);
      // v_c = sum m_j W_ij v_j / sum m_j W_ij; at rest (0) with fewer than 2 neighbours.
      const bool crowded = sums.count >= 2;
      const double vcx = crowded ? sums.weighted_vx / sums.weight : 0.0;
      const double vcy = crowded ? sums.weighted_vy / sums.weight : 0.0;
      const double vxi = p.vx[s], vyi = p.vy[s];
      const double speed = std::sqrt(vxi * vxi + vyi * vyi);
      const double thrust = speed > 0 ? k.m * (k.beta - k.alpha * speed) / speed : 0.0;
      const double fx = sums.fx + thrust * vxi - k.drag * (vxi - vcx) + k.m * k.gx;
      const double fy = sums.fy + thrust * vyi - k.drag * (vyi - vcy) + k.m * k.gy;
      p.ax[s] = fx / k.m;
      p.ay[s] = fy / k.m;
      p.vcx[s] = vcx;
      p.vcy[s] = vcy;
      p.neighbours[s] = static_cast<int>(sums.count);
    }
  }
}

}  // namespace

void CrowdParticles::load(const ParticleState& state, const ModelParams& model) {
  const std::size_t n = state.size();
  n_agents = state.n_agents;
  x.resize(n), y.resize(n), vx.resize(n), vy.resize(n), ax.resize(n), ay.resize(n);
  bx.resize(n), by.resize(n);
  weight.resize(n), mobile.resize(n), vcx.assign(n, 0.0), vcy.assign(n, 0.0),
      neighbours.assign(n, 0);
  id.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    x[k] = state.r[k].x(), y[k] = state.r[k].y();
    vx[k] = state.v[k].x(), vy[k] = state.v[k].y();
    const bool has_a = k < state.a.size();
    ax[k] = has_a ? state.a[k].x() : 0.0, ay[k] = has_a ? state.a[k].y() : 0.0;
    // Equal masses: walls weigh m in the average, or nothing if they are left out of it.
    weight[k] = k < n_agents || model.walls_in_average ? model.m : 0.0;
    mobile[k] = k < n_agents ? 1.0 : 0.0;
    id[k] = static_cast<std::uint32_t>(k);
    const bool binned = state.r_binned.size() == n;
    bx[k] = binned ? state.r_binned[k].x() : x[k];
    by[k] = binned ? state.r_binned[k].y() : y[k];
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
       {&x, &y, &vx, &vy, &ax, &ay, &bx, &by, &weight, &mobile, &vcx, &vcy})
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

CrowdKernel::CrowdKernel(const ModelParams& model) : model_(model) {}

void CrowdKernel::evaluate(CrowdParticles& particles, const CellGrid& grid, std::size_t cell_begin,
                           std::size_t cell_end) const {
  const ModelParams& m = model_;
  const KernelConstants k{m.d,        m.d * m.d, m.h * m.h, m.eta / (m.h * m.h),
                          m.kn,       m.m,       m.beta,    m.alpha,
                          m.Cv * m.d, m.gx,      m.gy};
  evaluate_cells(particles, grid, cell_begin, cell_end, k);
}

}  // namespace sweep::engine
