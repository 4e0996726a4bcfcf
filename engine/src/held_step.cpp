#include "held_step.hpp"

namespace sweep::engine {
namespace {

// Both half kicks and the drift of slots [begin, end) like integrate(p, ..., true, true),
// but from the positions (x, y) to (x_out, y_out) instead of in place: a pass that still
// reads every particle's position (the contact pass) can then drift its own slots.
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) double
kick_and_drift_into(CrowdParticles& p, std::size_t begin, std::size_t end, double dt,
                    const double* __restrict x, const double* __restrict y,
                    double* __restrict x_out, double* __restrict y_out) {
  double* __restrict vx = p.vx.data();
  double* __restrict vy = p.vy.data();
  double* __restrict mvx = p.mvx.data();
  double* __restrict mvy = p.mvy.data();
  const double* __restrict ax = p.ax.data();
  const double* __restrict ay = p.ay.data();
  const double* __restrict x0 = p.bx.data();
  const double* __restrict y0 = p.by.data();
  const double* __restrict mobile = p.mobile.data();
  const double* __restrict weight = p.weight.data();
  const double half = 0.5 * dt;
  double largest = 0, total = 0;
#pragma omp simd reduction(max : largest) reduction(+ : total)
  for (std::size_t s = begin; s < end; ++s) {
    vx[s] += half * ax[s];  // the second half kick of this step ...
    vy[s] += half * ay[s];
    vx[s] += half * ax[s];  // ... and the first of the next, in the same order as integrate()
    vy[s] += half * ay[s];
    x_out[s] = x[s] + mobile[s] * dt * vx[s];
    y_out[s] = y[s] + mobile[s] * dt * vy[s];
    mvx[s] = weight[s] * vx[s];
    mvy[s] = weight[s] * vy[s];
    const double dx = x_out[s] - x0[s], dy = y_out[s] - y0[s];
    const double moved = dx * dx + dy * dy;
    largest = largest > moved ? largest : moved;
    total += moved;  // NaN if any is
  }
  return total == total ? largest : total;
}

// The second half kick alone, as integrate() in simulation.cpp does it.
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void second_kick(
    CrowdParticles& p, std::size_t begin, std::size_t end, double dt) {
  double* __restrict vx = p.vx.data();
  double* __restrict vy = p.vy.data();
  const double* __restrict ax = p.ax.data();
  const double* __restrict ay = p.ay.data();
  const double half = 0.5 * dt;
#pragma omp simd
  for (std::size_t s = begin; s < end; ++s) {
    vx[s] += half * ax[s];
    vy[s] += half * ay[s];
  }
}

}  // namespace

double held_step(CrowdParticles& p, const ContactList& contacts, const CrowdForceLaw& law,
                 const HeldRun& run, bool drift) {
  contacts.accelerations(p, run.begin, run.end, law, run.x, run.y);
  if (!drift) {
    second_kick(p, run.begin, run.end, run.dt);
    return 0;
  }
  return kick_and_drift_into(p, run.begin, run.end, run.dt, run.x, run.y, run.x_out, run.y_out);
}

}  // namespace sweep::engine
