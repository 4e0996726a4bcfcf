#pragma once
// Measurements on a crowd in the circular arena (docs/model.md "Observables"). Velocities are
// scaled by the characteristic speed U = sqrt(beta R); lengths by R.

#include <optional>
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

/// Integrated autocorrelation time of a series, in samples (docs/model.md "Observables"):
/// tau = 1/2 + sum_{t=1..M} rho(t), rho the normalised autocovariance, cut at Sokal's
/// window M, the smallest M >= 5 tau(M). `window_found` is false when no M <= n/2 qualifies
/// (the series is too short for its own correlation, or not stationary): tau is then the sum
/// to n/2, a lower bound. A constant series has tau = 1/2 (no correlation to measure).
struct Autocorrelation {
  double tau = 0.5;
  std::size_t window = 0;
  bool window_found = true;
};
Autocorrelation integrated_autocorrelation(const std::vector<double>& series);

/// Mean of a correlated series with the standard error sqrt(2 tau s^2 / n), s^2 the sample
/// variance and tau its integrated autocorrelation time (1/2 for independent samples).
struct CorrelatedMean {
  double mean = 0;
  double error = 0;
  Autocorrelation autocorrelation;
};
CorrelatedMean correlated_mean(const std::vector<double>& series);

/// binder_cumulant(V) with a standard error from the autocorrelation of its linearisation
/// g_t = 2 <V^4> V_t^2 / (3 <V^2>^3) - V_t^4 / (3 <V^2>^2) (the delta method: the error of
/// the mean of g is the error of G).
struct BinderWithError {
  double G = 0;
  double error = 0;
};
BinderWithError binder_with_error(const std::vector<double>& V);

/// When a run changes state (docs/model.md "Observables", time to order): V smoothed by a
/// centred mean over `smoothing_s`; the start level is that mean over the first
/// `smoothing_s`; the run changes when |Vavg - start| >= min_change and >= z Vavg_err, and
/// the time is the first sample time (linearly interpolated) at which the smoothed V
/// crosses the midpoint of the start level and Vavg. nullopt: no change, or no crossing.
struct StateChange {
  bool orders = true;  ///< false: it disorders
  double start_V = 0, level = 0;
  double time = 0;  ///< [s], in the samples' clock (a run's time starts at 0)
};
/// The smoothing of V that decides when a run changed state or left its phase: 10 s, long
/// against a sample interval, short against a measurement window.
inline constexpr double kPhaseSmoothing_s = 10;
std::optional<StateChange> state_change(const std::vector<double>& t, const std::vector<double>& V,
                                        double Vavg, double Vavg_err, double min_change, double z,
                                        double smoothing_s = kPhaseSmoothing_s);

/// V smoothed by a centred mean over `smoothing_s`, at the sample times whose whole
/// smoothing window lies within the series.
struct SmoothedSeries {
  std::vector<double> t, V;
};
SmoothedSeries centred_mean(const std::vector<double>& t, const std::vector<double>& V,
                            double smoothing_s);

/// The lowest and highest smoothed V (centred mean over `smoothing_s`) inside the
/// measurement window (measure_start, measure_end], and when: whether a run stayed in one
/// phase over its whole window. nullopt: no smoothed sample lies in the window.
struct WindowRange {
  double min_V = 0, max_V = 0;
  double min_t = 0, max_t = 0;  ///< [s] sample times of the extremes
};
std::optional<WindowRange> window_range(const std::vector<Sample>& series, double measure_start,
                                        double measure_end, double smoothing_s = kPhaseSmoothing_s);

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
