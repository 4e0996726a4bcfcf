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
                              const ModelParams& model, double R, double omega, int bins) {
  if (sums.count.empty()) {
    sums.count.assign(static_cast<std::size_t>(bins), 0.0);
    sums.velocity.assign(static_cast<std::size_t>(bins), 0.0);
  }
  const int nb = static_cast<int>(sums.count.size());
  sums.samples += 1;
  const BedSurface surface = find_bed_surface(state, model, R, omega);
  if (!surface.found) return;
  const Vec2 along(-surface.normal.y(), surface.normal.x());
  for (std::size_t k = 0; k < state.n_agents; ++k) {
    const Vec2& r = state.r[k];
    if (std::abs(r.dot(along)) > R / 4) continue;  // the strip through the bed's middle
    const double depth = surface.top - r.dot(surface.normal);
    if (depth < 0 || depth >= R) continue;
    const auto b = static_cast<std::size_t>(std::min(nb - 1, static_cast<int>(depth / R * nb)));
    sums.count[b] += 1;
    sums.velocity[b] += state.v[k].dot(surface.downhill);
  }
}

DepthProfile depth_profile(const DepthProfileSums& sums, double R) {
  DepthProfile p;
  const std::size_t nb = sums.count.size();
  const double width = nb > 0 ? R / static_cast<double>(nb) : 0.0;
  for (std::size_t b = 0; b < nb; ++b) {
    p.depth.push_back((static_cast<double>(b) + 0.5) * width);
    p.velocity.push_back(sums.count[b] > 0 ? sums.velocity[b] / sums.count[b] : 0.0);
    p.count.push_back(sums.samples > 0 ? sums.count[b] / sums.samples : 0.0);
  }
  // Bins without grains (above the surface's roughness, or beyond the bed) are skipped.
  std::size_t top = 0;
  while (top < nb && sums.count[top] == 0) ++top;
  if (top == nb) return p;
  p.surface_velocity = p.velocity[top];
  std::size_t prev = top;
  for (std::size_t b = top + 1; b < nb; ++b) {
    if (sums.count[b] == 0) continue;
    const double v0 = p.velocity[prev], v1 = p.velocity[b];
    if ((v0 > 0) != (v1 > 0) && v0 != v1) {
      p.fluidized_depth = p.depth[prev] + (p.depth[b] - p.depth[prev]) * v0 / (v0 - v1);
      break;
    }
    prev = b;
  }
  return p;
}

}  // namespace sweep::engine
