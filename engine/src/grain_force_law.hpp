#pragma once
// The grain contact law beside the crowd's (docs/model.md "Contact damping and friction"),
// one contact at a time: what a contact adds to the thesis' spring kn (d - r) along the
// line of centres when ModelParams asks for damping or friction. The formulation is that of
// LIGGGHTS' `gran model hooke/stiffness tangential history` with absolute damping and no
// tangential damping, in the plane:
//
//   n = (r_i - r_j)/r, delta = d - r, contact radius c = d/2 - delta/2, t = z x n
//   v_n  = (v_i - v_j) . n                                   (> 0: separating)
//   F_n  = kn delta - gamma v_n                              (the spring is the crowd law's)
//   v_t  = (v_i - v_j) - v_n n - c (w_i + w_j) t              (slip at the contact point)
//   s   += v_t dt, then s -= (s . n) n                        (the spring's stretch, kept
//                                                              while the pair touches)
//   F_t  = -kt s, or, if kt |s| > mu |F_n|, F_t = -kt s mu |F_n| / (kt |s|) and
//          s = -F_t / kt                                      (Coulomb: it slides)
//   force on i: -gamma v_n n + F_t, on j the opposite; torque on each: -c (n x F_t)
//
// gamma from the coefficient of restitution e of a linear spring-dashpot with the pair's
// reduced mass m_eff (m/2 for two grains, m for a grain on a wall particle, which does not
// move): gamma = 2 sqrt(m_eff kn) (-ln e) / sqrt(pi^2 + ln^2 e), so a head-on collision
// ends at e times its approach speed. Wall particles have their own mu (wall_friction).

#include <cmath>
#include <numbers>

#include "sweep/engine/parameters.hpp"

namespace sweep::engine {

struct GrainForceLaw {
  double d, kn, kt, mu_grain, mu_wall, gamma_grain, gamma_wall;
  double inertia;  ///< moment of inertia of a grain, a sphere's: m d^2 / 10 [kg m^2]

  /// Damping coefficient [kg/s] of a linear spring-dashpot of stiffness kn on a reduced mass
  /// m_eff whose collisions restitute e (0 for e = 1).
  static double damping(double e, double kn, double m_eff) {
    if (e >= 1) return 0;
    const double log_e = std::log(e);
    return 2 * std::sqrt(m_eff * kn) * -log_e /
           std::sqrt(std::numbers::pi * std::numbers::pi + log_e * log_e);
  }

  explicit GrainForceLaw(const ModelParams& model)
      : d(model.d),
        kn(model.kn),
        kt(model.kt_over_kn * model.kn),
        mu_grain(model.friction),
        mu_wall(model.wall_friction >= 0 ? model.wall_friction : model.friction),
        gamma_grain(damping(model.restitution, model.kn, model.m / 2)),
        gamma_wall(damping(model.restitution, model.kn, model.m)),
        inertia(model.m * model.d * model.d / 10) {}

  struct Contact {
    double fx = 0, fy = 0;  ///< force on i beyond the crowd law's spring [N]
    double torque = 0;      ///< on i and on j alike [N m]
  };

  /// One contact, r2 < d^2: (dx, dy) = r_i - r_j, (vx, vy) = v_i - v_j, spins wi, wj,
  /// the spring's stretch (sx, sy) as seen from i (updated in place), `wall` if j is a wall
  /// particle; dt advances the spring (0: forces of the stretch as it is).
  Contact contact(double dx, double dy, double r2, double vx, double vy, double wi, double wj,
                  bool wall, double dt, double& sx, double& sy) const {
    Contact out;
    const double r = std::sqrt(r2);
    const double nx = dx / r, ny = dy / r;
    const double delta = d - r, c = 0.5 * d - 0.5 * delta;
    const double vn = vx * nx + vy * ny;
    const double gamma = wall ? gamma_wall : gamma_grain;
    const double fn = kn * delta - gamma * vn;
    const double spin = c * (wi + wj);  // t = (-ny, nx)
    const double vtx = vx - vn * nx + spin * ny, vty = vy - vn * ny - spin * nx;
    sx += vtx * dt;
    sy += vty * dt;
    const double stretch = std::sqrt(sx * sx + sy * sy);
    const double along = sx * nx + sy * ny;
    sx -= along * nx;
    sy -= along * ny;
    double ftx = -kt * sx, fty = -kt * sy;
    const double limit = (wall ? mu_wall : mu_grain) * std::abs(fn);
    if (kt * stretch > limit) {
      const double ratio = stretch > 0 ? limit / (kt * stretch) : 0.0;
      ftx *= ratio;
      fty *= ratio;
      sx = -ftx / kt;
      sy = -fty / kt;
    }
    out.fx = -gamma * vn * nx + ftx;
    out.fy = -gamma * vn * ny + fty;
    out.torque = -c * (nx * fty - ny * ftx);
    return out;
  }
};

}  // namespace sweep::engine
