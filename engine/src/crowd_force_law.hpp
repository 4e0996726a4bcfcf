#pragma once
// The crowd force law in the notation of docs/model.md "Force law", one pair and one agent
// at a time (an evaluator in HOOMD-blue's EvaluatorPair style): the SIMD pair loop
// (crowd_kernel.cpp) and the steps between refreshes (held_step.cpp) inline these
// functions, so the law is written once and read here.
//
//   m dv_i/dt = sum_j F_contact,ij + F_thrust,i + F_drag,i + m g
//   F_contact,ij = kn (d - r_ij) (r_i - r_j)/r_ij            for 0 < r_ij < d
//   F_thrust,i   = m (beta - alpha |v_i|) v_i/|v_i|
//   F_drag,i     = -Cv d (v_i - v_c,i)
//   v_c,i        = sum_j m_j W_ij v_j / sum_j m_j W_ij,  W_ij = exp(-eta r_ij^2/h^2), r_ij <= h
//                  (at rest, 0, with fewer than two neighbours within h)
//
// Every function is branch-free (0/1 factors and selects) so that it vectorizes, and its
// operations are in a fixed order: the engine's numbers depend on that order.

#include <cmath>

#include "fast_exp.hpp"
#include "sweep/engine/parameters.hpp"

namespace sweep::engine {

struct CrowdForceLaw {
  double d, d2, h2, gauss, kn, m, beta, alpha, drag, gx, gy;

  explicit CrowdForceLaw(const ModelParams& model)
      : d(model.d),
        d2(model.d * model.d),
        h2(model.h * model.h),
        gauss(model.eta / (model.h * model.h)),
        kn(model.kn),
        m(model.m),
        beta(model.beta),
        alpha(model.alpha),
        drag(model.Cv * model.d),
        gx(model.gx),
        gy(model.gy) {}

  /// 1 if a particle at squared distance r2 is within h (it enters the average), else 0.
  [[gnu::always_inline]] double within_h(double r2) const { return r2 <= h2 ? 1.0 : 0.0; }

  /// Gaussian weight W = exp(-eta r^2/h^2) within h, 0 beyond. kUnitRange: eta <= 1, so the
  /// exponent lies in [-1, 0] and a short polynomial replaces exp().
  template <bool kUnitRange>
  [[gnu::always_inline]] double weight(double r2) const {
    const double r2_in = r2 < h2 ? r2 : h2;  // keeps the exponent in [-eta, 0]
    return within_h(r2) *
           (kUnitRange ? exp_unit_interval(-gauss * r2_in) : exp_nonpositive(-gauss * r2_in));
  }

  /// True if the pair overlaps (0 < r < d) and pushes apart.
  [[gnu::always_inline]] bool in_contact(double r2) const { return r2 < d2 && r2 > 0; }

  /// Contact force over distance, kn (d - r)/r, for an overlapping pair: the force on i is
  /// this times (r_i - r_j), on j its negative.
  [[gnu::always_inline]] double contact_over_r(double r2) const {
    const double r = std::sqrt(r2);
    return kn * (d - r) / r;
  }

  /// v_c from the pair sums sum m_j W_ij (sw), sum m_j W_ij v_j (swx, swy) and the count of
  /// neighbours within h; 0 with fewer than 2 neighbours.
  [[gnu::always_inline]] static void crowd_velocity(double sw, double swx, double swy, double count,
                                                    double& vcx, double& vcy) {
    const bool crowded = count >= 2;
    vcx = crowded ? swx / sw : 0.0;
    vcy = crowded ? swy / sw : 0.0;
  }

  /// Acceleration of an agent with velocity v, crowd velocity v_c and summed contact force
  /// F_c: (F_c + F_thrust + F_drag + m g)/m, times `mobile` (0 for walls, which the force
  /// law does not move).
  [[gnu::always_inline]] void acceleration(double vx, double vy, double vcx, double vcy, double fcx,
                                           double fcy, double mobile, double& ax,
                                           double& ay) const {
    const double speed = std::sqrt(vx * vx + vy * vy);
    const double thrust = speed > 0 ? m * (beta - alpha * speed) / speed : 0.0;
    const double fx = fcx + thrust * vx - drag * (vx - vcx) + m * gx;
    const double fy = fcy + thrust * vy - drag * (vy - vcy) + m * gy;
    ax = mobile * (fx / m);
    ay = mobile * (fy / m);
  }
};

}  // namespace sweep::engine
