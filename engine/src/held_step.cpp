#include "held_step.hpp"

#include <algorithm>

#include "kernel_clones.hpp"
#include "worker_team.hpp"

namespace sweep::engine {
namespace {

// Slots whose contact sums are complete before their per-slot pass runs: the sums of a
// block's slots are complete once the block's contacts are added (each pair is added by
// its first slot), so the per-slot pass runs block by block, its arrays still in L1.
constexpr std::size_t kBlock = 64;

// The contact force of the pair (i, j) on i, f (r_i - r_j), as (f, dx, dy), from i's
// position (xi, yi); false if the pair does not touch. The force on j is its negative, bit
// for bit: (r_j - r_i)^2 is (r_i - r_j)^2 and f (r_j - r_i) is -(f (r_i - r_j)).
[[gnu::always_inline]] inline bool contact(const CrowdForceLaw& law, double xi, double yi,
                                           const double* x, const double* y, std::uint32_t j,
                                           double& f, double& dx, double& dy) {
  dx = xi - x[j], dy = yi - y[j];
  const double r2 = dx * dx + dy * dy;
  if (!law.in_contact(r2)) return false;
  f = law.contact_over_r(r2);
  return true;
}

// Contact sums of the run's first slots over their partners below the run (slots of
// another thread, whose pairs that thread does not add to this run's sums): added first,
// so that each sum still runs over its partners in ascending order.
void add_partners_below(CrowdParticles& p, const ContactList& contacts, const CrowdForceLaw& law_in,
                        const HeldRun& run) {
  const CrowdForceLaw law = law_in;  // local copies: the sums' stores cannot alias them
  const double* const x = run.x;
  const double* const y = run.y;
  double* sfx = p.sum_fx.data();
  double* sfy = p.sum_fy.data();
  for (std::size_t s = run.begin; s < run.end && contacts.lowest_partner_from(s) < run.begin; ++s) {
    if (p.mobile[s] == 0) continue;  // walls: the force law does not move them
    double fx = sfx[s], fy = sfy[s];
    const double xs = x[s], ys = y[s];
    for (const std::uint32_t* j = contacts.partners_begin(s);
         j != contacts.partners_end(s) && *j < run.begin; ++j) {
      double f, dx, dy;
      if (!contact(law, xs, ys, x, y, *j, f, dx, dy)) continue;
      fx += f * dx;
      fy += f * dy;
    }
    sfx[s] = fx, sfy[s] = fy;
  }
}

// Contact sums of slots [begin, end) from their partners above them: each pair once, its
// force added to the slot's sum and subtracted from the partner's if the partner is in the
// run (a partner beyond it adds the pair itself, in add_partners_below()). The sums of
// [begin, end) are then complete. Not cloned: without FMA contraction the sums keep the
// bits of f dx added one by one.
void add_partners_above(CrowdParticles& p, const ContactList& contacts, const CrowdForceLaw& law_in,
                        const HeldRun& run, std::size_t begin, std::size_t end) {
  const CrowdForceLaw law = law_in;  // local copies: the sums' stores cannot alias them
  const double* const x = run.x;
  const double* const y = run.y;
  double* __restrict sfx = p.sum_fx.data();
  double* __restrict sfy = p.sum_fy.data();
  const auto run_end = static_cast<std::uint32_t>(run.end);
  for (std::size_t s = begin; s < end; ++s) {
    double fx = sfx[s], fy = sfy[s];
    const double xs = x[s], ys = y[s];
    for (const std::uint32_t* j = contacts.partners_above(s); j != contacts.partners_end(s); ++j) {
      double f, dx, dy;
      if (!contact(law, xs, ys, x, y, *j, f, dx, dy)) continue;
      fx += f * dx;
      fy += f * dy;
      if (*j < run_end) {
        sfx[*j] -= f * dx;
        sfy[*j] -= f * dy;
      }
    }
    sfx[s] = fx, sfy[s] = fy;
  }
}

// The per-slot part of the step on slots [begin, end), branch-free and cloned like the pair
// loop so that it vectorizes: thrust, drag toward the held v_c and the contact sums (reset
// to zero; walls' are left out, as they were never summed), then the second half kick of
// this step and, with `drift`, the first of the next and the drift. Returns the largest
// squared move from the binning positions, NaN if any is NaN (0 without `drift`). The
// accelerations are stored only without `drift`, the last step of a call: a step that drifts
// has used them in both of its kicks, and nothing reads them before the next force
// evaluation overwrites them but the state a call leaves.
SWEEP_KERNEL_CLONES double law_kick_drift(CrowdParticles& p, std::size_t begin, std::size_t end,
                                          const CrowdForceLaw& law_in, const HeldRun& run,
                                          bool drift) {
  const CrowdForceLaw law = law_in;  // a local copy: the stores below cannot alias it
  double* __restrict vx = p.vx.data();
  double* __restrict vy = p.vy.data();
  double* __restrict ax = p.ax.data();
  double* __restrict ay = p.ay.data();
  double* __restrict sfx = p.sum_fx.data();
  double* __restrict sfy = p.sum_fy.data();
  const double* __restrict vcx = p.vcx.data();
  const double* __restrict vcy = p.vcy.data();
  const double* __restrict mobile = p.mobile.data();
  const double* __restrict x = run.x;
  const double* __restrict y = run.y;
  double* __restrict x_out = run.x_out;
  double* __restrict y_out = run.y_out;
  const double* __restrict x0 = p.bx.data();
  const double* __restrict y0 = p.by.data();
  const double dt = run.dt, half = 0.5 * dt;
  if (!drift) {
#pragma omp simd
    for (std::size_t s = begin; s < end; ++s) {
      const double fcx = mobile[s] != 0 ? sfx[s] : 0.0, fcy = mobile[s] != 0 ? sfy[s] : 0.0;
      law.acceleration(vx[s], vy[s], vcx[s], vcy[s], fcx, fcy, mobile[s], ax[s], ay[s]);
      sfx[s] = sfy[s] = 0;
      vx[s] += half * ax[s];
      vy[s] += half * ay[s];
    }
    return 0;
  }
  double largest = 0, total = 0;
#pragma omp simd reduction(max : largest) reduction(+ : total)
  for (std::size_t s = begin; s < end; ++s) {
    const double fcx = mobile[s] != 0 ? sfx[s] : 0.0, fcy = mobile[s] != 0 ? sfy[s] : 0.0;
    double a_x, a_y;
    law.acceleration(vx[s], vy[s], vcx[s], vcy[s], fcx, fcy, mobile[s], a_x, a_y);
    sfx[s] = sfy[s] = 0;
    double v_x = vx[s], v_y = vy[s];
    v_x += half * a_x;  // the second half kick of this step ...
    v_y += half * a_y;
    v_x += half * a_x;  // ... and the first of the next, in the same order as integrate()
    v_y += half * a_y;
    vx[s] = v_x, vy[s] = v_y;
    x_out[s] = x[s] + mobile[s] * dt * v_x;
    y_out[s] = y[s] + mobile[s] * dt * v_y;
    const double dx = x_out[s] - x0[s], dy = y_out[s] - y0[s];
    const double moved = dx * dx + dy * dy;
    largest = largest > moved ? largest : moved;
    total += moved;  // NaN if any is
  }
  return total == total ? largest : total;
}

}  // namespace

double held_step(CrowdParticles& p, const ContactList& contacts, const CrowdForceLaw& law,
                 const HeldRun& run, bool drift) {
  add_partners_below(p, contacts, law, run);
  double largest = 0;
  for (std::size_t b = run.begin; b < run.end; b += kBlock) {
    const std::size_t e = std::min(b + kBlock, run.end);
    add_partners_above(p, contacts, law, run, b, e);
    largest = max_or_nan(largest, law_kick_drift(p, b, e, law, run, drift));
  }
  return largest;
}

}  // namespace sweep::engine
