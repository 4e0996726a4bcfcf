#include "sweep/engine/parameters.hpp"

#include <cmath>
#include <numbers>

#include "parameter_checks.hpp"

namespace sweep::engine {

ParameterError::ParameterError(const std::string& parameter, double value,
                               const std::string& allowed)
    : std::invalid_argument(parameter + " = " + format_parameter_value(value) + ": " + allowed),
      parameter_(parameter) {}

double ModelParams::contact_time() const {
  return std::numbers::pi * std::sqrt(m / (2.0 * kn));
}

double ModelParams::characteristic_speed(double R) const {
  return std::sqrt(beta * R);
}

int ArenaParams::agent_count() const {
  if (N > 0) return N;
  return static_cast<int>(std::lround(density * std::numbers::pi * R * R));
}

double ArenaParams::area_fraction(double d) const {
  return agent_count() * (d / 2) * (d / 2) / (R * R);
}

void validate(const ModelParams& m) {
  require(m.d > 0, "d", m.d, "must be > 0 m");
  require(m.m > 0, "m", m.m, "must be > 0 kg");
  require(m.kn > 0, "kn", m.kn, "must be > 0 N/m");
  require(m.alpha >= 0, "alpha", m.alpha, "must be >= 0 1/s");
  require(m.beta >= 0, "beta", m.beta, "must be >= 0 m/s^2");
  require(m.Cv >= 0, "Cv", m.Cv, "must be >= 0 Pa s");
  require(m.eta >= 0 && m.eta <= 700, "eta", m.eta, "must be in [0, 700]");
  require(m.h >= m.d, "h", m.h, "must be >= d = " + format_parameter_value(m.d) + " m");
  require(std::isfinite(m.gx), "g", m.gx, "must be finite");
  require(std::isfinite(m.gy), "g", m.gy, "must be finite");
  require(std::isfinite(m.wall_omega), "wall_omega", m.wall_omega, "must be finite rad/s");
  require(m.restitution > 0 && m.restitution <= 1, "restitution", m.restitution,
          "must be in (0, 1] (1: no damping)");
  require(m.friction >= 0 && std::isfinite(m.friction), "friction", m.friction, "must be >= 0");
  require(std::isfinite(m.wall_friction) && m.wall_friction >= -1, "wall_friction", m.wall_friction,
          "must be >= 0, or in [-1, 0) for the grains' friction");
  require(m.kt_over_kn > 0 && m.kt_over_kn <= 10, "kt_over_kn", m.kt_over_kn, "must be in (0, 10]");
}

void validate(const SimulationParams& p) {
  validate(p.model);
  const ArenaParams& a = p.arena;
  require(a.R > 0, "R", a.R, "must be > 0 m");
  require(a.R >= p.model.d, "R", a.R, "must be >= d = " + format_parameter_value(p.model.d) + " m");
  require(a.N >= 0, "N", a.N, "must be >= 1 (or 0 to derive it from density)");
  if (a.N == 0) require(a.density > 0, "density", a.density, "must be > 0 agents/m^2");
  {
    // Before agent_count() rounds it into an int and anything is allocated.
    const double agents = a.N > 0 ? a.N : a.density * std::numbers::pi * a.R * a.R;
    const double spacing = a.wall_spacing > 0 ? a.wall_spacing : p.model.d / 2;
    const double walls = 2 * std::numbers::pi * (a.R + p.model.d / 2) / spacing;
    const double gigabytes = (agents + walls) * kBytesPerParticle / 1e9;
    require(agents + walls <= kMaxParticles, a.N > 0 ? "N" : "R", a.N > 0 ? a.N : a.R,
            "gives " + format_parameter_value(agents) + " agents and " +
                format_parameter_value(walls) + " wall particles, which would need about " +
                format_parameter_value(gigabytes) + " GB of memory; at most " +
                format_parameter_value(kMaxParticles) + " particles are allowed");
  }
  require(a.agent_count() >= 1, a.N > 0 ? "N" : "density", a.N > 0 ? a.N : a.density,
          "gives " + std::to_string(a.agent_count()) + " agents; must give >= 1 agent");
  const double phi = a.area_fraction(p.model.d);
  require(phi <= 0.9, a.N > 0 ? "N" : "density", a.N > 0 ? a.N : a.density,
          "area fraction " + format_parameter_value(phi) +
              " exceeds 0.9 (at most ~0.9 R^2/(d/2)^2 agents fit, ~0.9 densest packing)");
  require(a.wall_spacing >= 0 && a.wall_spacing <= p.model.d, "wall_spacing", a.wall_spacing,
          "must be in (0, d] m, or 0 for d/2");
  require(a.v0 >= 0, "v0", a.v0, "must be >= 0 m/s");
  require(p.dt >= 0, "dt", p.dt, "must be > 0 s (or absent for t_contact/dt_per_contact)");
  require(p.dt_per_contact >= 10, "dt_per_contact", p.dt_per_contact, "must be >= 10");
  const double t_contact = p.model.contact_time();
  require(p.time_step() <= t_contact / 10, "dt", p.time_step(),
          "must be <= t_contact/10 = " + format_parameter_value(t_contact / 10) +
              " s (t_contact = pi sqrt(m/(2 kn)) = " + format_parameter_value(t_contact) + " s)");
  require(p.skin > 0 && p.skin <= p.model.h, "skin", p.skin, "must be in (0, h] m");
  require_crowd_interval(p.crowd_interval);
}

}  // namespace sweep::engine
