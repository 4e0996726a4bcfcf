// The step between refreshes of the crowd velocity (held_step.cpp) against stripped loops
// of the same loads and flops, and the rebuild of the bins, on one state of the thesis
// configuration (`sweep bench`'s: density 4, Cv 0.34, after a warm-up at crowd_interval 20).
//
//   contact_step_bench [--N N] [--warmup STEPS] [--reps R] [--threads T] [--rebuild-reps R]
//
// Prints the CPU, then ns per agent-step (best of R repetitions of 19 steps, the steps
// between two refreshes) of: the engine's held_step() on one thread; a stripped loop over
// the same full partner lists (contact sums, then thrust, drag, kicks, drift and the
// largest move in one vectorized pass); the same over half lists (each pair once, added
// to both particles); over the full lists in interleaved blocks of 8 slots, one slot per
// SIMD lane (compiler-vectorized, and in AVX-512 intrinsics where the CPU has it); and the
// ratios. Then the rebuild of the bins and the contact list on T threads, in us and in
// engine steps.

#include <immintrin.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "cell_grid.hpp"
#include "contact_list.hpp"
#include "crowd_force_law.hpp"
#include "crowd_kernel.hpp"
#include "crowd_particles.hpp"
#include "held_step.hpp"
#include "sweep/engine/circular_arena.hpp"
#include "sweep/engine/simulation.hpp"
#include "worker_team.hpp"

namespace {

using namespace sweep::engine;
using Clock = std::chrono::steady_clock;

constexpr int kSteps = 19;  // the steps between two refreshes at crowd_interval 20

std::string cpu_line() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model = "unknown CPU", simd = "no AVX2";
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0 && model == "unknown CPU")
      model = line.substr(line.find(':') + 2);
    if (line.rfind("flags", 0) == 0) {
      const bool avx512 = line.find(" avx512f") != std::string::npos;
      const bool avx2 = line.find(" avx2") != std::string::npos;
      simd = avx512 ? "AVX2, AVX-512" : avx2 ? "AVX2, no AVX-512" : "no AVX2";
      break;
    }
  }
  return model + " (" + simd + ")";
}

// The stripped state: plain arrays, the partner lists as the engine's (CSR).
struct Plain {
  std::size_t n = 0;
  std::vector<double> x, y, vx, vy, vcx, vcy, bx, by, mobile, weight, mvx, mvy, fx, fy, x2, y2;
  std::vector<std::uint32_t> start, partner, half_start, half;
  // Full lists in blocks of 8 slots, interleaved: block b's k-th row holds the k-th partner
  // of each of its slots (the slot itself past its list's end).
  std::vector<std::uint32_t> block_start, block_rows;
};

Plain plain_from(const CrowdParticles& p, const ContactList& contacts) {
  Plain s;
  s.n = p.size();
  s.x = p.x, s.y = p.y, s.vx = p.vx, s.vy = p.vy, s.vcx = p.vcx, s.vcy = p.vcy;
  s.bx = p.bx, s.by = p.by, s.mobile = p.mobile, s.weight = p.weight, s.mvx = p.mvx, s.mvy = p.mvy;
  s.fx.assign(s.n, 0.0), s.fy.assign(s.n, 0.0), s.x2 = s.x, s.y2 = s.y;
  s.start.push_back(0), s.half_start.push_back(0);
  for (std::size_t i = 0; i < s.n; ++i) {
    for (const std::uint32_t* j = contacts.partners_begin(i); j != contacts.partners_end(i); ++j) {
      s.partner.push_back(*j);
      if (*j > i) s.half.push_back(*j);
    }
    s.start.push_back(static_cast<std::uint32_t>(s.partner.size()));
    s.half_start.push_back(static_cast<std::uint32_t>(s.half.size()));
  }
  for (std::size_t b = 0; b + 8 <= s.n; b += 8) {  // full blocks: the last n mod 8 left out
    s.block_start.push_back(static_cast<std::uint32_t>(s.block_rows.size()));
    std::uint32_t rows = 0;
    for (std::size_t l = 0; l < 8; ++l) rows = std::max(rows, s.start[b + l + 1] - s.start[b + l]);
    for (std::uint32_t k = 0; k < rows; ++k)
      for (std::size_t i = b; i < b + 8; ++i)
        s.block_rows.push_back(s.start[i] + k < s.start[i + 1] ? s.partner[s.start[i] + k]
                                                               : static_cast<std::uint32_t>(i));
  }
  s.block_start.push_back(static_cast<std::uint32_t>(s.block_rows.size()));
  return s;
}

// Thrust, drag toward v_c, both half kicks, drift and the largest move: the engine's
// per-agent work, in one pass.
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) double
stripped_law_and_drift(Plain& s, const CrowdForceLaw& law, double dt, const double* __restrict x,
                       const double* __restrict y, double* __restrict xo, double* __restrict yo) {
  double* __restrict vx = s.vx.data();
  double* __restrict vy = s.vy.data();
  double* __restrict fx = s.fx.data();
  double* __restrict fy = s.fy.data();
  double* __restrict mvx = s.mvx.data();
  double* __restrict mvy = s.mvy.data();
  const double* __restrict vcx = s.vcx.data();
  const double* __restrict vcy = s.vcy.data();
  const double* __restrict mob = s.mobile.data();
  const double* __restrict weight = s.weight.data();
  const double* __restrict bx = s.bx.data();
  const double* __restrict by = s.by.data();
  const double half = 0.5 * dt;
  double largest = 0;
#pragma omp simd reduction(max : largest)
  for (std::size_t i = 0; i < s.n; ++i) {
    const double speed = std::sqrt(vx[i] * vx[i] + vy[i] * vy[i]);
    const double thrust = speed > 0 ? law.m * (law.beta - law.alpha * speed) / speed : 0.0;
    const double gx = fx[i] + thrust * vx[i] - law.drag * (vx[i] - vcx[i]) + law.m * law.gx;
    const double gy = fy[i] + thrust * vy[i] - law.drag * (vy[i] - vcy[i]) + law.m * law.gy;
    const double ax = mob[i] * (gx / law.m), ay = mob[i] * (gy / law.m);
    fx[i] = fy[i] = 0;
    const double ux = vx[i] + half * ax + half * ax, uy = vy[i] + half * ay + half * ay;
    vx[i] = ux, vy[i] = uy;
    mvx[i] = weight[i] * ux, mvy[i] = weight[i] * uy;
    xo[i] = x[i] + mob[i] * dt * ux;
    yo[i] = y[i] + mob[i] * dt * uy;
    const double dx = xo[i] - bx[i], dy = yo[i] - by[i];
    largest = std::max(largest, dx * dx + dy * dy);
  }
  return largest;
}

// Contact sums over the full lists (each pair from both sides).
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void stripped_full(
    Plain& s, const CrowdForceLaw& law, const double* __restrict x, const double* __restrict y) {
  const std::uint32_t* __restrict partner = s.partner.data();
  for (std::size_t i = 0; i < s.n; ++i) {
    const double xi = x[i], yi = y[i];
    double fx = 0, fy = 0;
    for (std::uint32_t q = s.start[i]; q < s.start[i + 1]; ++q) {
      const std::uint32_t j = partner[q];
      const double dx = xi - x[j], dy = yi - y[j], r2 = dx * dx + dy * dy;
      if (r2 < law.d2 && r2 > 0) {
        const double r = std::sqrt(r2), f = law.kn * (law.d - r) / r;
        fx += f * dx, fy += f * dy;
      }
    }
    s.fx[i] = fx, s.fy[i] = fy;
  }
}

// Contact sums over the full lists in blocks of 8 slots, one slot per lane, each lane's sum
// in its list's order (the engine's bits would be kept); the last n mod 8 slots are left out.
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void stripped_blocks(
    Plain& s, const CrowdForceLaw& law, const double* __restrict x, const double* __restrict y) {
  const std::uint32_t* __restrict rows = s.block_rows.data();
  const std::uint32_t* __restrict start = s.start.data();
  const double d2 = law.d2, kn = law.kn, d = law.d;
  for (std::size_t b = 0; b + 8 <= s.n; b += 8) {
    double fx[8] = {}, fy[8] = {};
    const std::uint32_t n_rows = (s.block_start[b / 8 + 1] - s.block_start[b / 8]) / 8;
    const std::uint32_t* row = rows + s.block_start[b / 8];
    for (std::uint32_t k = 0; k < n_rows; ++k, row += 8) {
#pragma omp simd
      for (int l = 0; l < 8; ++l) {
        const std::uint32_t j = row[l];
        const double dx = x[b + l] - x[j], dy = y[b + l] - y[j], r2 = dx * dx + dy * dy;
        const bool touch = start[b + l] + k < start[b + l + 1] && r2 < d2 && r2 > 0;
        const double r = std::sqrt(r2), f = kn * (d - r) / r;
        fx[l] = touch ? fx[l] + f * dx : fx[l];
        fy[l] = touch ? fy[l] + f * dy : fy[l];
      }
    }
    for (int l = 0; l < 8; ++l) s.fx[b + l] = fx[l], s.fy[b + l] = fy[l];
  }
}

// The same in AVX-512 intrinsics: gathers of the partners' positions, masked sums. GCC 12
// warns of the undefined source operand inside its own gather and sqrt intrinsics.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
__attribute__((target("arch=x86-64-v4"))) void stripped_blocks512(Plain& s,
                                                                  const CrowdForceLaw& law,
                                                                  const double* __restrict x,
                                                                  const double* __restrict y) {
  const std::uint32_t* __restrict rows = s.block_rows.data();
  const __m512d d2 = _mm512_set1_pd(law.d2), kn = _mm512_set1_pd(law.kn), d = _mm512_set1_pd(law.d),
                zero = _mm512_setzero_pd();
  for (std::size_t b = 0; b + 8 <= s.n; b += 8) {
    __m512d fx = zero, fy = zero;
    const __m512d xi = _mm512_loadu_pd(x + b), yi = _mm512_loadu_pd(y + b);
    // Each lane's list length, start[i + 1] - start[i].
    const auto* begin = reinterpret_cast<const __m256i*>(s.start.data() + b);
    const auto* end = reinterpret_cast<const __m256i*>(s.start.data() + b + 1);
    const __m256i len = _mm256_sub_epi32(_mm256_loadu_si256(end), _mm256_loadu_si256(begin));
    const std::uint32_t n_rows = (s.block_start[b / 8 + 1] - s.block_start[b / 8]) / 8;
    const std::uint32_t* row = rows + s.block_start[b / 8];
    for (std::uint32_t k = 0; k < n_rows; ++k, row += 8) {
      const __m256i j = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(row));
      const __mmask8 live = _mm256_cmpgt_epu32_mask(len, _mm256_set1_epi32(static_cast<int>(k)));
      const __m512d dx = _mm512_sub_pd(xi, _mm512_i32gather_pd(j, x, 8));
      const __m512d dy = _mm512_sub_pd(yi, _mm512_i32gather_pd(j, y, 8));
      const __m512d r2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
      const __mmask8 touch =
          live & _mm512_cmp_pd_mask(r2, d2, _CMP_LT_OQ) & _mm512_cmp_pd_mask(r2, zero, _CMP_GT_OQ);
      if (!touch) continue;
      const __m512d r = _mm512_sqrt_pd(r2);
      const __m512d f = _mm512_div_pd(_mm512_mul_pd(kn, _mm512_sub_pd(d, r)), r);
      fx = _mm512_mask_add_pd(fx, touch, fx, _mm512_mul_pd(f, dx));
      fy = _mm512_mask_add_pd(fy, touch, fy, _mm512_mul_pd(f, dy));
    }
    _mm512_storeu_pd(s.fx.data() + b, fx);
    _mm512_storeu_pd(s.fy.data() + b, fy);
  }
}

#pragma GCC diagnostic pop

// Contact sums over the half lists: each pair once, added to both particles.
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void stripped_half(
    Plain& s, const CrowdForceLaw& law, const double* __restrict x, const double* __restrict y) {
  const std::uint32_t* __restrict half = s.half.data();
  double* __restrict sfx = s.fx.data();
  double* __restrict sfy = s.fy.data();
  for (std::size_t i = 0; i < s.n; ++i) {
    const double xi = x[i], yi = y[i];
    double fx = sfx[i], fy = sfy[i];
    for (std::uint32_t q = s.half_start[i]; q < s.half_start[i + 1]; ++q) {
      const std::uint32_t j = half[q];
      const double dx = xi - x[j], dy = yi - y[j], r2 = dx * dx + dy * dy;
      if (r2 < law.d2) {
        const double r = std::sqrt(r2), f = law.kn * (law.d - r) / r;
        fx += f * dx, fy += f * dy;
        sfx[j] -= f * dx, sfy[j] -= f * dy;
      }
    }
    sfx[i] = fx, sfy[i] = fy;
  }
}

// Best of `reps` timings of `steps` calls of step(k), each repetition after reset(), in s.
template <typename Reset, typename Step>
double best_of(int reps, int steps, const Reset& reset, const Step& step) {
  double best = 1e300;
  for (int r = 0; r < reps; ++r) {
    reset();
    const auto start = Clock::now();
    for (int k = 0; k < steps; ++k) step(k);
    best = std::min(best, std::chrono::duration<double>(Clock::now() - start).count());
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  int N = 0, reps = 200, threads = 1, rebuild_reps = 20;
  long warmup = 2000;
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string flag = argv[a];
    if (flag == "--N")
      N = std::stoi(argv[a + 1]);
    else if (flag == "--warmup")
      warmup = std::stol(argv[a + 1]);
    else if (flag == "--reps")
      reps = std::stoi(argv[a + 1]);
    else if (flag == "--threads")
      threads = std::stoi(argv[a + 1]);
    else if (flag == "--rebuild-reps")
      rebuild_reps = std::stoi(argv[a + 1]);
  }
  SimulationParams params;  // as `sweep bench`
  params.model.Cv = 0.34;
  params.arena.density = 4.0;
  params.arena.R =
      N > 0 ? std::sqrt(N / (params.arena.density * std::numbers::pi)) : 45.1 * params.model.d;
  params.arena.v0 = 0.3;
  const int k = 20;
  Simulation sim(params.model, params.time_step(), initial_state(params), 1, params.skin, k);
  sim.advance(warmup);
  const ParticleState state = sim.state();
  const double dt = params.time_step();

  WorkerTeam team(threads);
  CrowdParticles p;
  p.load(state, params.model);
  CellGrid grid;
  const double reach = CrowdKernel::reach(params.model, params.skin);
  const double contact_reach = (params.model.d + params.skin) * (1 + 1e-9);
  grid.build(p, reach / 2, reach, team);
  ContactList contacts;
  contacts.build(p, grid, contact_reach, team);
  const CrowdForceLaw law(params.model);
  const auto agents = static_cast<double>(state.n_agents);
  const double per_step = 1e9 / (agents * kSteps);  // s per 19 steps -> ns per agent-step

  std::printf(
      "CPU: %s\nN = %zu agents, %zu walls, %.2f partners per slot\n", cpu_line().c_str(),
      state.n_agents, state.size() - state.n_agents,
      static_cast<double>(contacts.partners_end(p.size() - 1) - contacts.partners_begin(0)) /
          static_cast<double>(p.size()));

  // The engine's step, from the same state each repetition.
  const CrowdParticles saved = p;
  std::vector<double> x2(p.size()), y2(p.size());
  const double engine = best_of(
      reps, kSteps, [&] { p.x = saved.x, p.y = saved.y, p.vx = saved.vx, p.vy = saved.vy; },
      [&](int step) {
        double* bufs[2][2] = {{p.x.data(), p.y.data()}, {x2.data(), y2.data()}};
        const auto& in = bufs[step % 2];
        const auto& out = bufs[1 - step % 2];
        held_step(p, contacts, law, {0, p.size(), dt, in[0], in[1], out[0], out[1]}, true);
      });

  Plain s = plain_from(saved, contacts);
  const Plain fresh = s;
  const auto reset = [&] { s.x = fresh.x, s.y = fresh.y, s.vx = fresh.vx, s.vy = fresh.vy; };
  // Each variant's contact sums, then the same per-agent pass.
  using ContactSums = void (*)(Plain&, const CrowdForceLaw&, const double*, const double*);
  const auto stripped = [&](ContactSums sums) {
    return best_of(reps, kSteps, reset, [&](int step) {
      double* bufs[2][2] = {{s.x.data(), s.y.data()}, {s.x2.data(), s.y2.data()}};
      const auto& in = bufs[step % 2];
      const auto& out = bufs[1 - step % 2];
      sums(s, law, in[0], in[1]);
      stripped_law_and_drift(s, law, dt, in[0], in[1], out[0], out[1]);
    });
  };
  const bool avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                      __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq");
  const double full = stripped(stripped_full), half = stripped(stripped_half);
  const double blocks = stripped(stripped_blocks);
  const double blocks512 = avx512 ? stripped(stripped_blocks512) : 0;
  std::printf("contact step, ns per agent-step (best of %d x %d steps, 1 thread):\n", reps, kSteps);
  std::printf("  engine held_step         %6.2f\n", engine * per_step);
  std::printf("  stripped, full lists     %6.2f   engine / stripped %.2fx\n", full * per_step,
              engine / full);
  std::printf("  stripped, half lists     %6.2f   engine / stripped %.2fx\n", half * per_step,
              engine / half);
  std::printf("  stripped, 8-slot blocks  %6.2f   engine / stripped %.2fx (%.2f rows per slot)\n",
              blocks * per_step, engine / blocks,
              static_cast<double>(s.block_rows.size()) / static_cast<double>(s.n));
  if (avx512)
    std::printf("  the blocks, AVX-512     %6.2f   engine / stripped %.2fx\n", blocks512 * per_step,
                engine / blocks512);

  // The rebuild: bins (bounding box, sort, permute, windows) and the contact list, from the
  // state after 100 steps' drift (each repetition from a copy of it).
  for (int step = 0; step < 100; ++step) {
    double* bufs[2][2] = {{p.x.data(), p.y.data()}, {x2.data(), y2.data()}};
    const auto& in = bufs[step % 2];
    const auto& out = bufs[1 - step % 2];
    held_step(p, contacts, law, {0, p.size(), dt, in[0], in[1], out[0], out[1]}, true);
  }
  p.bx = p.x, p.by = p.y;
  const CrowdParticles drifted = p;
  CrowdParticles work = drifted;
  const double bins = best_of(
      rebuild_reps, 1, [&] { work = drifted; },
      [&](int) { grid.build(work, reach / 2, reach, team); });
  const double list = best_of(
      rebuild_reps, 1, [] {}, [&](int) { contacts.build(work, grid, contact_reach, team); });
  std::printf(
      "rebuild on %d thread(s), us (best of %d): bins %.1f, contact list %.1f; "
      "= %.1f engine steps\n",
      team.size(), rebuild_reps, bins * 1e6, list * 1e6, (bins + list) / (engine / kSteps));
  return 0;
}
