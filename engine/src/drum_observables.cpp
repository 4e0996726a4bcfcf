// Measurements on a rotating drum: the regime indicators and the velocity profile below
// the free surface (thesis fig. 4.1, 4.2).

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "grain_contacts.hpp"
#include "sweep/engine/slurry.hpp"

namespace sweep::engine {
namespace {

constexpr int kSectors = 36;           // angular sectors of the wall layer, for coverage
constexpr double kWallLayer = 2.0;     // grains within this many d of the wall
constexpr double kSurfaceLayer = 2.0;  // grains within this many d of the free surface

double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

Vec2 centroid(const ParticleState& state) {
  Vec2 sum = Vec2::Zero();
  for (std::size_t k = 0; k < state.n_agents; ++k) sum += state.r[k];
  return state.n_agents > 0 ? Vec2(sum / static_cast<double>(state.n_agents)) : Vec2::Zero();
}

BedSurface find_surface(const ParticleState& state, const std::vector<int>& touching, double d,
                        double R, double omega) {
  BedSurface surface;
  const Vec2 c = centroid(state);
  // A bed spread evenly around the drum (centrifuging) has no direction: take "up".
  if (c.norm() > 1e-6 * R) surface.normal = -c / c.norm();
  const Vec2 along(-surface.normal.y(), surface.normal.x());  // z x n
  surface.downhill = omega < 0 ? Vec2(-along) : along;
  double top = -std::numeric_limits<double>::max();
  for (std::size_t k = 0; k < state.n_agents; ++k) {
    if (touching[k] == 0 || std::abs(state.r[k].dot(along)) > R / 4) continue;
    top = std::max(top, state.r[k].dot(surface.normal));
    surface.found = true;
  }
  surface.top = surface.found ? top + d / 2 : 0.0;
  return surface;
}

}  // namespace

DrumRegime classify_drum(const DrumMetrics& m, const DrumRegimeThresholds& t) {
  if (m.coverage >= t.centrifuging_coverage && m.wall_follow >= 0.9)
    return DrumRegime::centrifuging;
  if (m.airborne >= t.cataracting_airborne) return DrumRegime::cataracting;
  if (m.wall_follow < t.slipping_follow) return DrumRegime::slipping;
  return DrumRegime::rolling;
}

std::string regime_name(DrumRegime regime) {
  switch (regime) {
    case DrumRegime::slipping:
      return "slipping";
    case DrumRegime::rolling:
      return "rolling";
    case DrumRegime::cataracting:
      return "cataracting";
    case DrumRegime::centrifuging:
      return "centrifuging";
  }
  return "unknown";
}

BedSurface find_bed_surface(const ParticleState& state, const ModelParams& model, double R,
                            double omega) {
  return find_surface(state, touching_counts(state, kContactReach * model.d), model.d, R, omega);
}

DrumMetrics measure_drum(const ParticleState& state, const ModelParams& model, double R,
                         double omega) {
  DrumMetrics m;
  const std::size_t n = state.n_agents;
  if (n == 0) return m;
  const double d = model.d;
  const std::vector<int> touching = touching_counts(state, kContactReach * d);
  const double wall_speed = std::abs(omega) * R;
  const double sense = omega < 0 ? -1.0 : 1.0;
  double follow = 0, near_wall = 0, airborne = 0;
  std::vector<bool> sector(kSectors, false);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2& r = state.r[k];
    if (touching[k] == 0) airborne += 1;
    const double rn = r.norm();
    if (rn <= R - kWallLayer * d || rn == 0) continue;
    near_wall += 1;
    follow += sense * cross(r, state.v[k]) / rn;  // v_theta, + with the drum
    const double phi = std::atan2(r.y(), r.x()) + std::numbers::pi;
    sector[std::min(kSectors - 1, static_cast<int>(phi / (2 * std::numbers::pi) * kSectors))] =
        true;
  }
  m.wall_follow = near_wall > 0 && wall_speed > 0 ? follow / near_wall / wall_speed : 0.0;
  m.airborne = airborne / static_cast<double>(n);
  m.coverage = static_cast<double>(std::count(sector.begin(), sector.end(), true)) / kSectors;
  const double g = std::hypot(model.gx, model.gy);
  const Vec2 down = g > 0 ? Vec2(model.gx / g, model.gy / g) : Vec2(0, -1);
  const Vec2 c = centroid(state);
  m.bed_angle = c.norm() > 0 ? sense * std::atan2(cross(down, c), down.dot(c)) : 0.0;
  const BedSurface surface = find_surface(state, touching, d, R, omega);
  double speed = 0, layer = 0;
  for (std::size_t k = 0; k < n && surface.found; ++k) {
    const double depth = surface.top - state.r[k].dot(surface.normal);
    if (depth < 0 || depth > kSurfaceLayer * d) continue;
    speed += state.v[k].norm();
    layer += 1;
  }
  m.surface_speed = layer > 0 && wall_speed > 0 ? speed / layer / wall_speed : 0.0;
  return m;
}

void accumulate_depth_profile(DepthProfileSums& sums, const ParticleState& state,
                              const ModelParams& model, double R, double omega, int bins, int block,
                              int blocks) {
  if (sums.count.empty()) {
    sums.bins = bins, sums.blocks = blocks;
    const auto cells = static_cast<std::size_t>(bins) * static_cast<std::size_t>(blocks);
    sums.count.assign(cells, 0.0);
    sums.velocity.assign(cells, 0.0);
    for (auto* v : {&sums.layer_count, &sums.layer_velocity, &sums.samples})
      v->assign(static_cast<std::size_t>(blocks), 0.0);
  }
  const int nb = sums.bins;
  const auto k = static_cast<std::size_t>(std::clamp(block, 0, sums.blocks - 1));
  const std::size_t first = k * static_cast<std::size_t>(nb);
  sums.samples[k] += 1;
  const BedSurface surface = find_bed_surface(state, model, R, omega);
  if (!surface.found) return;
  const Vec2 along(-surface.normal.y(), surface.normal.x());
  for (std::size_t i = 0; i < state.n_agents; ++i) {
    const Vec2& r = state.r[i];
    if (std::abs(r.dot(along)) > R / 4) continue;  // the strip through the bed's middle
    const double depth = surface.top - r.dot(surface.normal);
    if (depth < 0 || depth >= R) continue;
    const double v = state.v[i].dot(surface.downhill);
    const auto b = static_cast<std::size_t>(std::min(nb - 1, static_cast<int>(depth / R * nb)));
    sums.count[first + b] += 1;
    sums.velocity[first + b] += v;
    if (depth < model.d) {  // the top grain layer: centres within one diameter of the surface
      sums.layer_count[k] += 1;
      sums.layer_velocity[k] += v;
    }
  }
}

namespace {

// Depth of the first sign change of the profile below its top occupied bin, interpolated
// linearly between the bins' centres (bins no grain visited are skipped); 0 if none.
double zero_crossing(const std::vector<double>& count, const std::vector<double>& velocity,
                     const std::vector<double>& depth) {
  std::size_t top = 0;
  const std::size_t nb = count.size();
  while (top < nb && count[top] == 0) ++top;
  for (std::size_t prev = top, b = top + 1; b < nb; ++b) {
    if (count[b] == 0) continue;
    const double v0 = velocity[prev] / count[prev], v1 = velocity[b] / count[b];
    if ((v0 > 0) != (v1 > 0) && v0 != v1)
      return depth[prev] + (depth[b] - depth[prev]) * v0 / (v0 - v1);
    prev = b;
  }
  return 0;
}

// Standard error of the mean of `xs` (0 with fewer than two).
double standard_error(const std::vector<double>& xs) {
  const auto n = static_cast<double>(xs.size());
  if (xs.size() < 2) return 0;
  double mean = 0, square = 0;
  for (double x : xs) mean += x / n;
  for (double x : xs) square += (x - mean) * (x - mean);
  return std::sqrt(square / (n - 1) / n);
}

}  // namespace

DepthProfile depth_profile(const DepthProfileSums& sums, double R) {
  DepthProfile p;
  const auto nb = static_cast<std::size_t>(sums.bins);
  const auto blocks = static_cast<std::size_t>(sums.blocks);
  if (nb == 0 || sums.count.size() != nb * blocks) return p;
  const double width = R / static_cast<double>(nb);
  std::vector<double> count(nb, 0.0), velocity(nb, 0.0);
  double samples = 0, layer = 0, layer_v = 0;
  for (std::size_t k = 0; k < blocks; ++k) {
    for (std::size_t b = 0; b < nb; ++b) {
      count[b] += sums.count[k * nb + b];
      velocity[b] += sums.velocity[k * nb + b];
    }
    samples += sums.samples[k];
    layer += sums.layer_count[k];
    layer_v += sums.layer_velocity[k];
  }
  for (std::size_t b = 0; b < nb; ++b) {
    p.depth.push_back((static_cast<double>(b) + 0.5) * width);
    p.velocity.push_back(count[b] > 0 ? velocity[b] / count[b] : 0.0);
    p.count.push_back(samples > 0 ? count[b] / samples : 0.0);
  }
  p.surface_velocity = layer > 0 ? layer_v / layer : 0.0;
  p.fluidized_depth = zero_crossing(count, velocity, p.depth);
  std::vector<double> block_vs, block_delta;
  for (std::size_t k = 0; k < blocks; ++k) {
    if (sums.samples[k] == 0) continue;
    ++p.blocks;
    if (sums.layer_count[k] > 0) block_vs.push_back(sums.layer_velocity[k] / sums.layer_count[k]);
    const std::vector<double> c(sums.count.begin() + static_cast<long>(k * nb),
                                sums.count.begin() + static_cast<long>((k + 1) * nb));
    const std::vector<double> v(sums.velocity.begin() + static_cast<long>(k * nb),
                                sums.velocity.begin() + static_cast<long>((k + 1) * nb));
    if (const double delta = zero_crossing(c, v, p.depth); delta > 0) block_delta.push_back(delta);
  }
  p.delta_blocks = static_cast<int>(block_delta.size());
  p.surface_velocity_err = standard_error(block_vs);
  p.fluidized_depth_err = standard_error(block_delta);
  return p;
}

}  // namespace sweep::engine
