#include "crowd_kernel.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <utility>

#include "kernel_clones.hpp"
#include "sweep/engine/errors.hpp"
#include "sweep/engine/kernel_variant.hpp"

namespace sweep::engine {
namespace {

// SIMD lanes of the pair loop, fixed in the source so that every instruction set sums the
// same partial sums in the same order.
constexpr std::size_t kLanes = 8;
constexpr double kFarAway = 1e10;  // padding particles: beyond any cutoff

// The rows of cells one tile reads (its own kTileRows rows and the two above), copied once
// per tile into contiguous arrays, each row followed by at least kLanes far-away weightless
// dummies, so that a chunk running past the end of a window in the last particles of a row
// reads only dummies. The candidates' shares of each pair collect in the copy's own sums
// until scatter().
struct TileBlock {
  // One array of the copy, in `storage`.
  struct Array {
    double* values = nullptr;
    double* data() const { return values; }
    double& operator[](std::size_t k) const { return values[k]; }
  };
  // Position, weight m_j in the average, momentum m_j v_j, and 1 if m_j > 0 (a neighbour).
  Array x, y, weight, mvx, mvy, counts;
  Array sw, swx, swy, count, fx, fy;  // pair sums of the candidates
  int row0 = 0, rows = 0;
  std::vector<std::uint32_t> first_slot, offset, length;  // per copied row
  // The arrays one after another, each 64 bytes further from a 4 kB boundary than the one
  // before: the same element of two arrays never shares its address bits below 4 kB, which
  // makes the core take a load for one after a store to the other (4K aliasing). With the
  // arrays wherever the allocator put them, the kernel's speed varied by 6% from build to
  // build.
  std::vector<double> storage;

  void lay_out(std::size_t size) {
    constexpr std::size_t kPage = 4096 / sizeof(double), kLine = 64 / sizeof(double);
    const std::size_t stride = (size + kPage - 1) / kPage * kPage + kLine;
    Array* arrays[] = {&x, &y, &weight, &mvx, &mvy, &counts, &sw, &swx, &swy, &count, &fx, &fy};
    storage.resize(std::size(arrays) * stride + kPage);
    // Start on a page: the staggering is then relative to 4 kB boundaries.
    const auto address = reinterpret_cast<std::uintptr_t>(storage.data());
    double* base = storage.data() + (kPage - address / sizeof(double) % kPage) % kPage;
    for (std::size_t a = 0; a < std::size(arrays); ++a) arrays[a]->values = base + a * stride;
  }

  void build(const CrowdParticles& p, const CellGrid& grid, int row_begin, int row_end) {
    row0 = row_begin, rows = row_end - row_begin;
    first_slot.resize(static_cast<std::size_t>(rows));
    offset.resize(static_cast<std::size_t>(rows));
    length.resize(static_cast<std::size_t>(rows));
    std::size_t size = 0;
    for (int r = 0; r < rows; ++r) {
      const std::uint32_t lo = grid.start[static_cast<std::size_t>(row0 + r) * grid.nx];
      const std::uint32_t hi = grid.start[static_cast<std::size_t>(row0 + r + 1) * grid.nx];
      first_slot[r] = lo, offset[r] = static_cast<std::uint32_t>(size), length[r] = hi - lo;
      size += (hi - lo + 2 * kLanes - 1) / kLanes * kLanes;  // >= kLanes dummies after
    }
    lay_out(size);
    for (const Array& v : {x, y}) std::fill_n(v.data(), size, kFarAway);
    for (const Array& v : {weight, mvx, mvy, counts, sw, swx, swy, count, fx, fy})
      std::fill_n(v.data(), size, 0.0);
    for (int r = 0; r < rows; ++r) {
      const std::size_t lo = first_slot[r], n = length[r], o = offset[r];
      std::copy_n(p.x.begin() + lo, n, x.data() + o);
      std::copy_n(p.y.begin() + lo, n, y.data() + o);
      std::copy_n(p.weight.begin() + lo, n, weight.data() + o);
      std::copy_n(p.mvx.begin() + lo, n, mvx.data() + o);
      std::copy_n(p.mvy.begin() + lo, n, mvy.data() + o);
      std::copy_n(p.counts.begin() + lo, n, counts.data() + o);
    }
  }
  // Position in the copy of `slot`, which lies in grid row `row`.
  std::size_t at(int row, std::uint32_t slot) const {
    const auto r = static_cast<std::size_t>(row - row0);
    return offset[r] + (slot - first_slot[r]);
  }
  // Adds the candidates' sums to the particles' sums, row by row.
  void scatter(CrowdParticles& p) const {
    for (int r = 0; r < rows; ++r) {
      const std::size_t n = length[r];
      double* __restrict out[] = {p.sum_w.data(),     p.sum_wvx.data(), p.sum_wvy.data(),
                                  p.sum_count.data(), p.sum_fx.data(),  p.sum_fy.data()};
      const double* __restrict in[] = {sw.data(),    swx.data(), swy.data(),
                                       count.data(), fx.data(),  fy.data()};
      for (int a = 0; a < 6; ++a) {
        double* __restrict o = out[a] + first_slot[r];
        const double* __restrict v = in[a] + offset[r];
#pragma omp simd
        for (std::size_t k = 0; k < n; ++k) o[k] += v[k];
      }
    }
  }
};

struct PairSums {
  double fx = 0, fy = 0;  // contact force
};

// Lane sums of one particle's pairs.
struct LaneSums {
  double sw[kLanes] = {}, swx[kLanes] = {}, swy[kLanes] = {}, count[kLanes] = {};

  // Sum of the lanes by halving (a fixed order; a few vector adds, not 8 chained ones).
  [[gnu::always_inline]] static double total(double (&lane)[kLanes]) {
    for (std::size_t width = kLanes / 2; width > 0; width /= 2)
#pragma omp simd
      for (std::size_t l = 0; l < width; ++l) lane[l] += lane[l + width];
    return lane[0];
  }
};

// One chunk of kLanes candidates from block position `base` on, for the particle at block
// position i < base; returns the nearest squared distance seen (to find the rare chunks
// with a contact).
template <bool kUnitRange>
[[gnu::always_inline]] inline double pair_chunk(TileBlock& block, std::size_t base, std::size_t i,
                                                LaneSums& lanes, const CrowdForceLaw& law_in) {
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
  const CrowdForceLaw law = law_in;  // a local copy: the stores below cannot alias it
  double nearest = kFarAway;
#pragma omp simd reduction(min : nearest)
  for (std::size_t l = 0; l < kLanes; ++l) {
    const std::size_t j = base + l;
    const double dx = xi - x[j];
    const double dy = yi - y[j];
    const double r2 = dx * dx + dy * dy;
    const double inside = law.within_h(r2);  // a 0/1 factor: selects would not vectorize
    const double w = law.weight<kUnitRange>(r2);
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
[[gnu::always_inline]] inline void contact_chunk(TileBlock& block, std::size_t base, std::size_t i,
                                                 PairSums& sums, const CrowdForceLaw& law) {
  const double xi = block.x[i], yi = block.y[i];
  for (std::size_t j = base; j < base + kLanes; ++j) {
    const double dx = xi - block.x[j];
    const double dy = yi - block.y[j];
    const double r2 = dx * dx + dy * dy;
    if (!law.in_contact(r2)) continue;
    const double f = law.contact_over_r(r2);
    sums.fx += f * dx;
    sums.fy += f * dy;
    block.fx[j] -= f * dx;
    block.fy[j] -= f * dy;
  }
}

// Pairs of the particle at block position i with the candidates [begin, end) of the block:
// its own sums go to `lanes` and `sums`, the candidates' shares to the block's sums (the
// pair's Gaussian weight and contact force are symmetric).
template <bool kUnitRange>
[[gnu::always_inline]] inline void sum_range(TileBlock& block, std::size_t i, std::size_t begin,
                                             std::size_t end, LaneSums& lanes, PairSums& sums,
                                             const CrowdForceLaw& k) {
  for (std::size_t base = begin; base < end; base += kLanes)
    if (pair_chunk<kUnitRange>(block, base, i, lanes, k) < k.d2)
      contact_chunk(block, base, i, sums, k);
}

// Compiled for AVX-512, AVX2 and baseline x86-64; the loader picks the best the CPU has.
// A particle's candidates are its windows (CellGrid::window): each pair within h + skin
// meets in exactly one, so each pair is evaluated once. A chunk running past a window's end
// reaches particles farther than h + skin in binned distance (more than h away now, so they
// add nothing) or the dummies after the row.
template <bool kUnitRange>
SWEEP_KERNEL_CLONES void accumulate_rows(CrowdParticles& p, const CellGrid& grid, int row_begin,
                                         int row_end, TileBlock& block, const CrowdForceLaw& k) {
  block.build(p, grid, row_begin, std::min(row_end + 2, grid.ny));
  for (int row = row_begin; row < row_end; ++row) {
    const auto r = static_cast<std::size_t>(row - row_begin);
    const std::size_t first = block.offset[r], last = first + block.length[r];
    std::size_t lo[2] = {0, 0}, hi[2] = {0, 0};  // windows in the rows above; none beyond
    const std::uint32_t* window = grid.window.data();
    for (std::size_t i = first; i < last; ++i) {
      const std::uint32_t* w = window + CellGrid::kWindows * (block.first_slot[r] + (i - first));
      const std::size_t own_hi = block.at(row, w[0]);
      for (std::size_t q = 0; q < 2; ++q) {
        if (row + 1 + static_cast<int>(q) >= grid.ny) continue;
        lo[q] = block.at(row + 1 + static_cast<int>(q), w[1 + 2 * q]);
        hi[q] = block.at(row + 1 + static_cast<int>(q), w[2 + 2 * q]);
      }
      LaneSums lanes;
      PairSums sums;
      sum_range<kUnitRange>(block, i, i + 1, own_hi, lanes, sums, k);
      sum_range<kUnitRange>(block, i, lo[0], hi[0], lanes, sums, k);
      sum_range<kUnitRange>(block, i, lo[1], hi[1], lanes, sums, k);
      block.sw[i] += lanes.total(lanes.sw);
      block.swx[i] += lanes.total(lanes.swx);
      block.swy[i] += lanes.total(lanes.swy);
      block.count[i] += lanes.total(lanes.count);
      block.fx[i] += sums.fx;
      block.fy[i] += sums.fy;
    }
  }
  block.scatter(p);
}

}  // namespace

CrowdKernel::CrowdKernel(const ModelParams& model) : law_(model), unit_range_(model.eta <= 1) {}

std::size_t CrowdKernel::tiles(const CellGrid& grid, int phase) {
  const std::size_t all = (static_cast<std::size_t>(grid.ny) + kTileRows - 1) / kTileRows;
  return phase == 0 ? (all + 1) / 2 : all / 2;
}

double CrowdKernel::tile_cost(const CellGrid& grid, int phase, std::size_t tile) {
  const int row = static_cast<int>((2 * tile + static_cast<std::size_t>(phase)) * kTileRows);
  const int row_end = std::min(row + kTileRows, grid.ny);
  double cost = 0;
  // Each particle sweeps its three windows, each ending in a chunk half full on average.
  for (std::uint32_t s = grid.start[static_cast<std::size_t>(row) * grid.nx];
       s < grid.start[static_cast<std::size_t>(row_end) * grid.nx]; ++s) {
    const std::uint32_t* w = grid.window.data() + CellGrid::kWindows * s;
    cost += (w[0] - s - 1.0) + (w[2] - w[1]) + (w[4] - w[3]) + 1.5 * kLanes;
  }
  return cost;
}

void CrowdKernel::accumulate(CrowdParticles& particles, const CellGrid& grid, int phase,
                             std::size_t tile) const {
  const int row = static_cast<int>((2 * tile + static_cast<std::size_t>(phase)) * kTileRows);
  const int row_end = std::min(row + kTileRows, grid.ny);
  thread_local TileBlock block;  // reused: a tile's copy is a few hundred kB
  if (unit_range_)
    accumulate_rows<true>(particles, grid, row, row_end, block, law_);
  else
    accumulate_rows<false>(particles, grid, row, row_end, block, law_);
}

namespace {

// The loop of CrowdKernel::finish, branch-free so that it vectorizes: walls (mobile 0) get
// a = 0, v_c = 0 and no neighbours.
SWEEP_KERNEL_CLONES void finish_slots(CrowdParticles& p, std::size_t begin, std::size_t end,
                                      const CrowdForceLaw& law_in) {
  const CrowdForceLaw law = law_in;  // a local copy: the stores below cannot alias it
  const double* __restrict vx = p.vx.data();
  const double* __restrict vy = p.vy.data();
  const double* __restrict mobile = p.mobile.data();
  double* __restrict sw = p.sum_w.data();
  double* __restrict swx = p.sum_wvx.data();
  double* __restrict swy = p.sum_wvy.data();
  double* __restrict count = p.sum_count.data();
  double* __restrict sfx = p.sum_fx.data();
  double* __restrict sfy = p.sum_fy.data();
  double* __restrict ax = p.ax.data();
  double* __restrict ay = p.ay.data();
  double* __restrict vcx_out = p.vcx.data();
  double* __restrict vcy_out = p.vcy.data();
  int* __restrict neighbours = p.neighbours.data();
#pragma omp simd
  for (std::size_t s = begin; s < end; ++s) {
    double vcx, vcy;
    CrowdForceLaw::crowd_velocity(sw[s], swx[s], swy[s], count[s], vcx, vcy);
    law.acceleration(vx[s], vy[s], vcx, vcy, sfx[s], sfy[s], mobile[s], ax[s], ay[s]);
    vcx_out[s] = mobile[s] * vcx;
    vcy_out[s] = mobile[s] * vcy;
    neighbours[s] = static_cast<int>(mobile[s] * count[s]);
    sw[s] = swx[s] = swy[s] = count[s] = sfx[s] = sfy[s] = 0;
  }
}

}  // namespace

void CrowdKernel::finish(CrowdParticles& p, std::size_t begin, std::size_t end) const {
  finish_slots(p, begin, end, law_);
}

// The same test, in the same order, as the resolver of accumulate_rows' target_clones.
std::string kernel_variant() {
  __builtin_cpu_init();
#ifdef SWEEP_WITHOUT_AVX512_CLONE
  std::string clone = __builtin_cpu_supports("x86-64-v3") ? "x86-64-v3" : "x86-64";
#else
  std::string clone = __builtin_cpu_supports("x86-64-v4")   ? "x86-64-v4"
                      : __builtin_cpu_supports("x86-64-v3") ? "x86-64-v3"
                                                            : "x86-64";
#endif
#ifdef SWEEP_NATIVE_BUILD
  clone += " -march=native";
#endif
  return clone;
}

// The AVX-512 and AVX2 clones both contract to FMA and sum in the same lanes: a run gives
// the same bits on either (measured under qemu-x86_64 -cpu Haswell, and tested in
// tests/engine/kernel_variant_test.sh); the baseline clone has no FMA and differs.
std::string kernel_variant_identity() {
  const std::string variant = kernel_variant();
  return variant == "x86-64-v4" || variant == "x86-64-v3" ? "" : variant;
}

}  // namespace sweep::engine
