#pragma once
// Measurements on a crowd in the circular arena (docs/model.md "Observables"). Velocities are
// scaled by the characteristic speed U = sqrt(beta R); lengths by R.

#include <string>
#include <vector>

#include "sweep/engine/particle_state.hpp"

namespace sweep::engine {

/// Agent means at one instant.
struct Sample {
  double t = 0;             ///< simulated time [s]
  double V = 0;             ///< order parameter |(<v_r>, <v_theta>)| / U
  double vr = 0;            ///< <v_r> / U
  double vtheta = 0;        ///< <v_theta> / U (> 0: counter-clockwise)
  double speed = 0;         ///< <|v|> / U
  double polarization = 0;  ///< |<v>| / U of the Cartesian mean velocity (bulk oscillation)
};

Sample measure_sample(const ParticleState& state, double U);

/// Mean, its standard error from block averages (robust to autocorrelation), and count.
struct MeanWithError {
  double mean = 0;
  double error = 0;
  std::size_t n = 0;
};
MeanWithError block_mean(const std::vector<double>& series, int blocks = 10);

/// Binder cumulant G = 1 - <V^4> / (3 <V^2>^2): 2/3 for a constant series, 1/3 for the
/// modulus of a 2-D Gaussian vector.
double binder_cumulant(const std::vector<double>& V);

/// Radial profiles, time-averaged over samples, in bins of r/R.
struct RadialProfile {
  std::vector<double> r_over_R;  ///< bin centres
  std::vector<double> vr;        ///< <v_r>/U
  std::vector<double> vtheta;    ///< <v_theta>/U
  std::vector<double> speed;     ///< <|v|>/U
  std::vector<double> density;   ///< number density / mean density of the arena
  std::vector<double> panic;     ///< panic factor m beta / (m beta + Cv d |v_c|)
};

/// Histogram as a probability density over bins of equal width; samples outside [lo, hi]
/// are counted in `outside`.
struct Histogram {
  double lo = 0, hi = 0;
  std::vector<double> density;
  double outside = 0;  ///< fraction of samples outside the range
  double bin_centre(std::size_t k) const;
};

/// Mean square displacement of the agents vs lag, averaged over all time origins.
struct MsdCurve {
  std::vector<double> lag;  ///< [s]
  std::vector<double> msd;  ///< [m^2]
};

enum class Phase { thermal_like, jammed, rotary, rotary_core, oscillating };
std::string phase_name(Phase phase);

/// Thresholds of the phase label, documented in docs/model.md, "Observables". Order is judged
/// relative to the mean speed, not to U: a disordered crowd of N agents moving at speed s has V ~ s
/// / (U sqrt(N)), which exceeds any fixed threshold in U when the crowd runs fast.
struct PhaseThresholds {
  double ordered = 0.5;        ///< Vavg / speed at or above: rotary
  double core_density = 0.5;   ///< central density (r < 0.15 R) below this x mean: with core
  double oscillating = 0.5;    ///< polarization / speed at or above (and above Vavg): oscillating
  double jammed_speed = 0.05;  ///< mean speed below this (in U): jammed
};

/// Vavg, polarization and speed in units of U; central density relative to the mean.
Phase classify_phase(double Vavg, double polarization, double speed, double central_density,
                     const PhaseThresholds& thresholds = {});

}  // namespace sweep::engine
