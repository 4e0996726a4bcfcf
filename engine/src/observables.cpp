#include "sweep/engine/observables.hpp"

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
