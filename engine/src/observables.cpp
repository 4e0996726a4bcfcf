#include "sweep/engine/observables.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sweep::engine {

Sample measure_sample(const ParticleState& state, double U) {
  Sample sample;
  sample.t = state.time;
  const std::size_t n = state.n_agents;
  if (n == 0 || U <= 0) return sample;
  double vr = 0, vtheta = 0, speed = 0;
  Vec2 mean_v = Vec2::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2& r = state.r[k];
    const Vec2& v = state.v[k];
    const double rn = r.norm();
    if (rn > 0) {
      vr += r.dot(v) / rn;
      vtheta += (r.x() * v.y() - r.y() * v.x()) / rn;
    }
    speed += v.norm();
    mean_v += v;
  }
  const double scale = 1.0 / (static_cast<double>(n) * U);
  sample.vr = vr * scale;
  sample.vtheta = vtheta * scale;
  sample.speed = speed * scale;
  sample.V = std::hypot(sample.vr, sample.vtheta);
  sample.polarization = mean_v.norm() * scale;
  return sample;
}

MeanWithError block_mean(const std::vector<double>& series, int blocks) {
  MeanWithError out;
  out.n = series.size();
  if (series.empty()) return out;
  double sum = 0;
  for (double x : series) sum += x;
  out.mean = sum / static_cast<double>(series.size());
  const std::size_t per_block = series.size() / static_cast<std::size_t>(blocks);
  if (blocks < 2 || per_block == 0) return out;
  // Standard error from the scatter of block means: honest for correlated samples when a
  // block is longer than the correlation time.
  std::vector<double> means(static_cast<std::size_t>(blocks), 0.0);
  for (int b = 0; b < blocks; ++b) {
    for (std::size_t k = 0; k < per_block; ++k) means[b] += series[b * per_block + k];
    means[b] /= static_cast<double>(per_block);
  }
  double grand = 0;
  for (double m : means) grand += m;
  grand /= blocks;
  double var = 0;
  for (double m : means) var += (m - grand) * (m - grand);
  var /= blocks - 1;
  out.error = std::sqrt(var / blocks);
  return out;
}

double binder_cumulant(const std::vector<double>& V) {
  if (V.empty()) return 0;
  double m2 = 0, m4 = 0;
  for (double v : V) {
    m2 += v * v;
    m4 += v * v * v * v;
  }
  m2 /= static_cast<double>(V.size());
  m4 /= static_cast<double>(V.size());
  if (m2 <= 0) return 0;
  return 1.0 - m4 / (3.0 * m2 * m2);
}

Autocorrelation integrated_autocorrelation(const std::vector<double>& x) {
  Autocorrelation out;
  const std::size_t n = x.size();
  if (n < 2) return out;
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  const auto autocovariance = [&](std::size_t lag) {
    double sum = 0;
    for (std::size_t i = 0; i + lag < n; ++i) sum += (x[i] - mean) * (x[i + lag] - mean);
    return sum / static_cast<double>(n);
  };
  // A series constant to rounding (deviations of 1e-12 of its mean) has nothing to measure.
  const double c0 = autocovariance(0);
  if (!(c0 > 1e-24 * mean * mean)) return out;
  // Sokal's automatic window: the smallest M with M >= 5 tau(M).
  constexpr double kWindowFactor = 5;
  double tau = 0.5;
  for (std::size_t lag = 1; lag <= n / 2; ++lag) {
    tau += autocovariance(lag) / c0;
    if (static_cast<double>(lag) >= kWindowFactor * tau) {
      out.tau = tau;
      out.window = lag;
      return out;
    }
  }
  out.tau = std::max(tau, 0.5);
  out.window = n / 2;
  out.window_found = false;
  return out;
}

CorrelatedMean correlated_mean(const std::vector<double>& x) {
  CorrelatedMean out;
  const std::size_t n = x.size();
  if (n == 0) return out;
  for (double v : x) out.mean += v;
  out.mean /= static_cast<double>(n);
  if (n < 2) return out;
  double var = 0;
  for (double v : x) var += (v - out.mean) * (v - out.mean);
  var /= static_cast<double>(n - 1);
  out.autocorrelation = integrated_autocorrelation(x);
  out.error = std::sqrt(2 * out.autocorrelation.tau * var / static_cast<double>(n));
  return out;
}

BinderWithError binder_with_error(const std::vector<double>& V) {
  BinderWithError out;
  out.G = binder_cumulant(V);
  if (V.size() < 2) return out;
  double m2 = 0, m4 = 0;
  for (double v : V) {
    m2 += v * v;
    m4 += v * v * v * v;
  }
  m2 /= static_cast<double>(V.size());
  m4 /= static_cast<double>(V.size());
  if (!(m2 > 0)) return out;
  std::vector<double> g;
  g.reserve(V.size());
  for (double v : V)
    g.push_back(2 * m4 * v * v / (3 * m2 * m2 * m2) - v * v * v * v / (3 * m2 * m2));
  out.error = correlated_mean(g).error;
  return out;
}

SmoothedSeries centred_mean(const std::vector<double>& t, const std::vector<double>& V,
                            double smoothing_s) {
  const std::size_t n = std::min(t.size(), V.size());
  SmoothedSeries out;
  if (n == 0) return out;
  // Centred mean of V over [t_i - smoothing/2, t_i + smoothing/2], for the samples whose
  // window lies within the series (prefix sums; two pointers over the sorted times).
  std::vector<double> prefix(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + V[i];
  const double half = 0.5 * smoothing_s;
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (t[i] - half < t.front() - 1e-9 || t[i] + half > t[n - 1] + 1e-9) continue;
    while (t[lo] < t[i] - half - 1e-9) ++lo;
    while (hi < n && t[hi] <= t[i] + half + 1e-9) ++hi;
    out.t.push_back(t[i]);
    out.V.push_back((prefix[hi] - prefix[lo]) / static_cast<double>(hi - lo));
  }
  return out;
}

std::optional<StateChange> state_change(const std::vector<double>& t, const std::vector<double>& V,
                                        double Vavg, double Vavg_err, double min_change, double z,
                                        double smoothing_s) {
  const std::size_t n = std::min(t.size(), V.size());
  if (n < 2 || !std::isfinite(Vavg)) return std::nullopt;
  const SmoothedSeries smoothed = centred_mean(t, V, smoothing_s);
  const std::vector<double>& times = smoothed.t;
  const std::vector<double>& smooth = smoothed.V;
  if (smooth.size() < 2) return std::nullopt;
  StateChange change;
  change.start_V = smooth.front();
  const double difference = Vavg - change.start_V;
  const double err = std::isfinite(Vavg_err) ? Vavg_err : 0.0;
  if (std::abs(difference) < min_change || std::abs(difference) < z * err) return std::nullopt;
  change.orders = difference > 0;
  change.level = 0.5 * (change.start_V + Vavg);
  for (std::size_t k = 1; k < smooth.size(); ++k) {
    const bool crossed = change.orders ? smooth[k] >= change.level : smooth[k] <= change.level;
    if (!crossed) continue;
    const double f = (change.level - smooth[k - 1]) / (smooth[k] - smooth[k - 1]);
    change.time = times[k - 1] + f * (times[k] - times[k - 1]);
    return change;
  }
  return std::nullopt;
}

std::optional<WindowRange> window_range(const std::vector<Sample>& series, double measure_start,
                                        double measure_end, double smoothing_s) {
  std::vector<double> t, V;
  for (const Sample& s : series) {
    t.push_back(s.t);
    V.push_back(s.V);
  }
  const SmoothedSeries smoothed = centred_mean(t, V, smoothing_s);
  std::optional<WindowRange> range;
  for (std::size_t k = 0; k < smoothed.t.size(); ++k) {
    // The measurement window, as the engine's: the samples after its start, to its end.
    if (!(smoothed.t[k] > measure_start && smoothed.t[k] <= measure_end)) continue;
    if (!range) range = WindowRange{smoothed.V[k], smoothed.V[k], smoothed.t[k], smoothed.t[k]};
    if (smoothed.V[k] < range->min_V) {
      range->min_V = smoothed.V[k];
      range->min_t = smoothed.t[k];
    }
    if (smoothed.V[k] > range->max_V) {
      range->max_V = smoothed.V[k];
      range->max_t = smoothed.t[k];
    }
  }
  return range;
}

double Histogram::bin_centre(std::size_t k) const {
  const double width = (hi - lo) / static_cast<double>(density.size());
  return lo + (static_cast<double>(k) + 0.5) * width;
}

std::string phase_name(Phase phase) {
  switch (phase) {
    case Phase::thermal_like:
      return "thermal-like";
    case Phase::jammed:
      return "jammed";
    case Phase::rotary:
      return "rotary";
    case Phase::rotary_core:
      return "rotary-core";
    case Phase::oscillating:
      return "oscillating";
  }
  throw std::logic_error("unknown phase");
}

Phase classify_phase(double Vavg, double polarization, double speed, double central_density,
                     const PhaseThresholds& t) {
  if (speed < t.jammed_speed) return Phase::jammed;
  if (polarization >= t.oscillating * speed && polarization > Vavg) return Phase::oscillating;
  if (Vavg >= t.ordered * speed)
    return central_density < t.core_density ? Phase::rotary_core : Phase::rotary;
  return Phase::thermal_like;
}

}  // namespace sweep::engine
