// Measurements on the flow down the incline onto the dam: free surface, the incoming flow
// at the gauge, and the dead zone (thesis fig. 4.3-4.6).

#include <algorithm>
#include <cmath>

#include "grain_contacts.hpp"
#include "sweep/engine/slurry.hpp"

namespace sweep::engine {
namespace {

constexpr double kGaugeHalfWidth = 5.0;  // the gauge spans x_g +- 5 d
constexpr int kGaugeMinGrains = 3;       // fewer touching grains there: no flow yet
constexpr double kRestSpeed = 0.05;      // at rest: mean velocity below this fraction of u

// Top of the highest touching grain per column of `columns` equal columns over [x0, x1)
// (0 where a column holds none).
std::vector<double> column_tops(const ParticleState& state, const std::vector<int>& touching,
                                double d, double x0, double x1, int columns) {
  std::vector<double> tops(static_cast<std::size_t>(columns), 0.0);
  const double width = (x1 - x0) / columns;
  for (std::size_t k = 0; k < state.n_agents; ++k) {
    const double x = state.r[k].x();
    if (touching[k] == 0 || x < x0 || x >= x1) continue;
    const auto c =
        static_cast<std::size_t>(std::min(columns - 1, static_cast<int>((x - x0) / width)));
    tops[c] = std::max(tops[c], state.r[k].y() + d / 2);
  }
  return tops;
}

double mean(const std::vector<double>& xs) {
  double sum = 0;
  for (double x : xs) sum += x;
  return xs.empty() ? 0.0 : sum / static_cast<double>(xs.size());
}

int columns_of(double width, double d) {
  return std::max(1, static_cast<int>(std::lround(width / d)));
}

double froude_number(double speed, double height, const ModelParams& model) {
  const double g_normal = -model.gy;  // |g| cos angle in the incline's frame
  return height > 0 && g_normal > 0 ? speed / std::sqrt(g_normal * height) : 0.0;
}

GaugeReading gauge(const ParticleState& state, const std::vector<int>& touching,
                   const ModelParams& model, const InclineDamParams& dam) {
  GaugeReading g;
  const double d = model.d;
  const double x0 = dam.gauge_position() - kGaugeHalfWidth * d;
  const double x1 = dam.gauge_position() + kGaugeHalfWidth * d;
  double speed = 0;
  int grains = 0;
  for (std::size_t k = 0; k < state.n_agents; ++k) {
    const double x = state.r[k].x();
    if (touching[k] == 0 || x < x0 || x >= x1) continue;
    speed += state.v[k].x();
    ++grains;
  }
  if (grains < kGaugeMinGrains) return g;
  g.flowing = true;
  g.height = mean(column_tops(state, touching, d, x0, x1, columns_of(x1 - x0, d)));
  g.speed = speed / grains;
  g.froude = froude_number(g.speed, g.height, model);
  return g;
}

}  // namespace

GaugeReading read_gauge(const ParticleState& state, const ModelParams& model,
                        const InclineDamParams& dam) {
  return gauge(state, touching_counts(state, kContactReach * model.d), model, dam);
}

double surface_height(const ParticleState& state, const ModelParams& model, double x0, double x1) {
  const std::vector<int> touching = touching_counts(state, kContactReach * model.d);
  return mean(column_tops(state, touching, model.d, x0, x1, columns_of(x1 - x0, model.d)));
}

double flow_front(const ParticleState& state, const ModelParams& model) {
  const std::vector<int> touching = touching_counts(state, kContactReach * model.d);
  double front = 0;
  for (std::size_t k = 0; k < state.n_agents; ++k)
    if (touching[k] > 0) front = std::max(front, state.r[k].x());
  return front;
}

void accumulate_free_surface(FreeSurfaceSums& sums, const ParticleState& state,
                             const ModelParams& model, const InclineDamParams& dam, int bins) {
  if (sums.height.empty())
    for (auto* v : {&sums.height, &sums.filled, &sums.low_grains, &sums.low_velocity, &sums.moving,
                    &sums.velocity})
      v->assign(static_cast<std::size_t>(bins), 0.0);
  const int nb = static_cast<int>(sums.height.size());
  const double d = model.d, end = dam.end_position(), width = end / nb;
  const std::vector<int> touching = touching_counts(state, kContactReach * d);
  sums.samples += 1;
  const GaugeReading g = gauge(state, touching, model, dam);
  if (g.flowing) {
    sums.gauge_height += g.height;
    sums.gauge_speed += g.speed;
    sums.gauge_samples += 1;
  }
  const int per_bin = columns_of(width, d);
  const std::vector<double> tops = column_tops(state, touching, d, 0.0, end, nb * per_bin);
  for (int b = 0; b < nb; ++b) {
    const std::vector<double> bin(tops.begin() + b * per_bin, tops.begin() + (b + 1) * per_bin);
    if (*std::max_element(bin.begin(), bin.end()) == 0) continue;
    sums.height[b] += mean(bin);
    sums.filled[b] += 1;
  }
  for (std::size_t k = 0; k < state.n_agents; ++k) {
    const double x = state.r[k].x();
    if (touching[k] == 0 || x < 0 || x >= end) continue;
    const auto b = static_cast<std::size_t>(std::min(nb - 1, static_cast<int>(x / width)));
    sums.moving[b] += 1;
    sums.velocity[b] += state.v[k].x();
    if (state.r[k].y() >= dam.dam_height()) continue;  // above the crest: the overflow
    sums.low_grains[b] += 1;
    sums.low_velocity[b] += state.v[k].x();
  }
}

FreeSurfaceProfile free_surface_profile(const FreeSurfaceSums& sums, const ModelParams& model,
                                        const InclineDamParams& dam) {
  FreeSurfaceProfile p;
  const std::size_t nb = sums.height.size();
  if (nb == 0) return p;
  const double width = dam.end_position() / static_cast<double>(nb);
  const double x_gauge = dam.gauge_position(), x_dam = dam.dam_position();
  if (sums.gauge_samples > 0) {
    p.incoming_height = sums.gauge_height / sums.gauge_samples;
    p.incoming_speed = sums.gauge_speed / sums.gauge_samples;
    p.froude = froude_number(p.incoming_speed, p.incoming_height, model);
  }
  for (std::size_t b = 0; b < nb; ++b) {
    const double x = (static_cast<double>(b) + 0.5) * width;
    p.x.push_back(x);
    p.height.push_back(sums.filled[b] > 0 ? sums.height[b] / sums.filled[b] : 0.0);
    p.nfs.push_back(p.incoming_height > 0 ? p.height.back() / p.incoming_height : 0.0);
    p.L_star.push_back((x - x_gauge) / (x_dam - x_gauge));
    p.speed.push_back(sums.moving[b] > 0 ? sums.velocity[b] / sums.moving[b] : 0.0);
    p.local_froude.push_back(froude_number(p.speed.back(), p.height.back(), model));
  }
  // The run of dead bins that ends at the dam (bins centred upstream of its face).
  double reach = x_dam;
  for (std::size_t b = nb; b-- > 0;) {
    if (p.x[b] >= x_dam) continue;
    const double n = sums.low_grains[b];
    if (!(n > 0 && std::abs(sums.low_velocity[b] / n) < kRestSpeed * std::abs(p.incoming_speed)))
      break;
    reach = static_cast<double>(b) * width;
  }
  p.dead_zone_length = x_dam - reach;
  p.dead_zone = p.dead_zone_length > 0;
  return p;
}

}  // namespace sweep::engine
