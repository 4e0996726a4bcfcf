// Parameters and initial states of the two slurry scenarios: the rotating drum and the
// incline with a dam (docs/model.md "Passive slurry").

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>

#include "parameter_checks.hpp"
#include "sweep/engine/random_stream.hpp"
#include "sweep/engine/simulation.hpp"
#include "sweep/engine/slurry.hpp"

namespace sweep::engine {
namespace {

// Area fraction of disks on a triangular lattice of spacing d: the densest 2-D packing.
constexpr double kHexagonalPacking = std::numbers::pi / (2 * std::numbers::sqrt3);

double gravity(const ModelParams& model) {
  return std::hypot(model.gx, model.gy);
}

// Wall particles at rest from `from` to `to`, both ends included, at most `spacing` apart.
void add_wall_line(ParticleState& state, Vec2 from, Vec2 to, double spacing) {
  const int gaps = std::max(1, static_cast<int>(std::ceil((to - from).norm() / spacing)));
  for (int k = 0; k <= gaps; ++k) {
    state.r.push_back(from + (to - from) * (static_cast<double>(k) / gaps));
    state.v.push_back(Vec2::Zero());
  }
}

// Lets the grains settle under g with the walls at rest. The contacts have no damping and
// the drag only damps motion relative to the neighbourhood, so a bed dropped onto itself
// would ring for seconds with far more energy than a slow drum's flow. So the fall is
// damped as in FIRE's simplest form: whenever the power F.v of all grains turns negative
// (the bed starts to bounce back), every velocity is set to zero.
constexpr int kCheckSteps = 5;       // steps between power checks
constexpr double kSettleTime = 0.4;  // [s]: a few fall times over the lattice gaps

ParticleState settle(ModelParams model, double gx, double gy, ParticleState state) {
  model.gx = gx;
  model.gy = gy;
  model.wall_omega = 0;
  const double dt = model.contact_time() / 20;
  const std::size_t n = state.n_agents;
  const std::vector<Vec2> wall_v(state.v.begin() + static_cast<long>(n), state.v.end());
  std::fill(state.v.begin(), state.v.end(), Vec2::Zero());
  const long checks = std::lround(kSettleTime / (kCheckSteps * dt));
  auto simulation = std::make_unique<Simulation>(model, dt, state, 1, model.d);
  for (long c = 0; c < checks; ++c) {
    simulation->advance(kCheckSteps);
    state = simulation->state();
    double power = 0;
    for (std::size_t k = 0; k < n; ++k) power += state.a[k].dot(state.v[k]);
    if (power >= 0) continue;
    std::fill(state.v.begin(), state.v.end(), Vec2::Zero());
    std::fill(state.a.begin(), state.a.end(), Vec2::Zero());  // forces again at rest
    std::fill(state.w.begin(), state.w.end(), 0.0);
    std::fill(state.alpha.begin(), state.alpha.end(), 0.0);
    simulation = std::make_unique<Simulation>(model, dt, state, 1, model.d);
  }
  state = simulation->state();
  std::fill(state.v.begin(), state.v.end(), Vec2::Zero());
  std::copy(wall_v.begin(), wall_v.end(), state.v.begin() + static_cast<long>(n));
  state.a.assign(state.size(), Vec2::Zero());
  state.r_binned.clear();
  state.w.clear(), state.alpha.clear(), state.springs.clear();  // at rest, unstretched
  state.time = 0;
  state.step = 0;
  return state;
}

}  // namespace

ModelParams slurry_model() {
  ModelParams m;
  m.d = 5e-3;
  // A sphere of 5 mm at 2500 kg/m^3: the thesis' grains are 3-D beads in a 2-D model.
  m.m = 2500.0 * std::numbers::pi / 6 * m.d * m.d * m.d;
  m.kn = 1000.0;
  m.alpha = 0;
  m.beta = 0;
  m.Cv = 0.02;
  m.eta = 1;
  m.h = 5 * m.d;
  m.gx = 0;
  m.gy = -9.81;
  return m;
}

double DrumParams::omega(const ModelParams& model) const {
  if (rpm > 0) return rpm * 2 * std::numbers::pi / 60;
  if (Fr > 0) return std::sqrt(Fr * gravity(model) / (D / 2));
  return 0;
}

int DrumParams::grain_count(const ModelParams& model) const {
  if (N > 0) return N;
  return static_cast<int>(std::lround(fill * packing * D * D / (model.d * model.d)));
}

void validate(const DrumParams& drum, const ModelParams& model) {
  const double d = model.d;
  require(drum.D >= 10 * d, "D", drum.D,
          "must be >= 10 d = " + format_parameter_value(10 * d) + " m");
  // Before grain_count() rounds it into an int: the grains and the wall ring it implies.
  const double particles =
      (drum.N > 0 ? drum.N : drum.fill * drum.packing * drum.D * drum.D / (d * d)) +
      std::numbers::pi * drum.D / (d / 2);
  require(particles <= kMaxParticles, "D", drum.D,
          "gives " + format_parameter_value(particles) +
              " grains and wall particles, which would need about " +
              format_parameter_value(particles * kBytesPerParticle / 1e9) +
              " GB of memory; at most " + format_parameter_value(kMaxParticles) +
              " particles are allowed");
  require(drum.fill > 0 && drum.fill <= 0.9, "fill", drum.fill, "must be in (0, 0.9]");
  require(drum.packing > 0 && drum.packing <= kHexagonalPacking, "packing", drum.packing,
          "must be in (0, " + format_parameter_value(kHexagonalPacking) + "] (hexagonal packing)");
  require(drum.N >= 0, "N", drum.N, "must be >= 1 (or 0 to derive it from fill)");
  const double fraction = drum.grain_count(model) * d * d / (drum.D * drum.D);
  require(drum.grain_count(model) >= 1 && fraction <= 0.9 * 0.8, drum.N > 0 ? "N" : "fill",
          drum.N > 0 ? drum.N : drum.fill,
          "gives " + std::to_string(drum.grain_count(model)) +
              " grains; must be >= 1 and fill at most 90% of the drum at packing 0.8 (<= " +
              format_parameter_value(0.72 * drum.D * drum.D / (d * d)) + " grains)");
  require(drum.rpm >= 0 && drum.rpm <= 600, "rpm", drum.rpm, "must be in [0, 600] rev/min");
  require(drum.Fr >= 0 && drum.Fr <= 50, "Fr", drum.Fr, "must be in [0, 50]");
  require(!(drum.rpm > 0 && drum.Fr > 0), "Fr", drum.Fr,
          "give rpm (" + format_parameter_value(drum.rpm) + ") or Fr, not both");
  require(drum.Fr == 0 || gravity(model) > 0, "Fr", drum.Fr, "needs gravity |g| > 0");
  require(drum.wall_spacing >= 0 && drum.wall_spacing <= d, "wall_spacing", drum.wall_spacing,
          "must be in (0, d = " + format_parameter_value(d) + "] m, or 0 for d");
}

ParticleState drum_state(const ModelParams& model, const DrumParams& drum) {
  const double d = model.d, R = drum.D / 2;
  const std::size_t n = static_cast<std::size_t>(drum.grain_count(model));
  RandomStream random(drum.seed);
  // A triangular lattice at the bed's packing (spacing a >= d), so that the bed fills the
  // requested fraction of the drum; the jitter stays within the spare room (a - d)/2.
  const double a = d * std::sqrt(kHexagonalPacking / std::min(drum.packing, kHexagonalPacking));
  const double jitter = 0.5 * (a - d) * (1 - 1e-9);
  const double rc = R - d / 2 - jitter;  // centres this far from the drum's centre at most
  const double row = a * std::numbers::sqrt3 / 2;
  std::vector<Vec2> sites;
  const int rows = static_cast<int>(std::ceil(rc / row)) + 1;
  const int cols = static_cast<int>(std::ceil(rc / a)) + 1;
  const double shift = random.uniform() * a;  // where the lattice sits along x
  for (int j = 0; j <= 2 * rows; ++j) {
    const double y = -rc + j * row;
    for (int i = -cols - 1; i <= cols + 1; ++i) {
      const Vec2 p((i + 0.5 * (j & 1)) * a + shift, y);
      if (p.norm() <= rc) sites.push_back(p);
    }
  }
  if (sites.size() < n)
    throw ParameterError(drum.N > 0 ? "N" : "fill", drum.N > 0 ? drum.N : drum.fill,
                         "the " + std::to_string(n) +
                             " grains do not fit in D = " + format_parameter_value(drum.D) +
                             " m at packing " + format_parameter_value(drum.packing));
  // The lowest sites first: a bed with a level surface, as after settling.
  std::stable_sort(sites.begin(), sites.end(), [](const Vec2& p, const Vec2& q) {
    return p.y() < q.y() || (p.y() == q.y() && p.x() < q.x());
  });
  ParticleState state;
  state.n_agents = n;
  for (std::size_t k = 0; k < n; ++k) {
    const double phi = 2 * std::numbers::pi * random.uniform();
    state.r.push_back(sites[k] +
                      jitter * std::sqrt(random.uniform()) * Vec2(std::cos(phi), std::sin(phi)));
    state.v.push_back(Vec2::Zero());
  }
  const double radius = R + d / 2;
  const double spacing = drum.wall_spacing > 0 ? drum.wall_spacing : slurry_wall_spacing(model);
  const int walls = static_cast<int>(std::ceil(2 * std::numbers::pi * radius / spacing));
  const double omega = drum.omega(model);
  for (int k = 0; k < walls; ++k) {
    const double phi = 2 * std::numbers::pi * k / walls;
    const Vec2 p(radius * std::cos(phi), radius * std::sin(phi));
    state.r.push_back(p);
    state.v.push_back(omega * Vec2(-p.y(), p.x()));
  }
  state.a.assign(state.r.size(), Vec2::Zero());
  return settle(model, model.gx, model.gy, std::move(state));
}

void validate(const InclineDamParams& dam, const ModelParams& model) {
  const double d = model.d;
  const std::string d4 = format_parameter_value(4 * d) + " m";
  require(dam.angle_deg >= 0 && dam.angle_deg < 90, "angle_deg", dam.angle_deg,
          "must be in [0, 90) deg");
  require(dam.flow_height >= 2 * d, "flow_height", dam.flow_height,
          "must be >= 2 d = " + format_parameter_value(2 * d) + " m");
  require(dam.release_length >= 4 * d, "release_length", dam.release_length,
          "must be >= 4 d = " + d4);
  require(dam.run_length >= 4 * d, "run_length", dam.run_length, "must be >= 4 d = " + d4);
  require(dam.H_over_h > 0 && dam.H_over_h <= 10, "H_over_h", dam.H_over_h, "must be in (0, 10]");
  require(dam.dam_height() >= d, "H_over_h", dam.H_over_h,
          "makes the dam lower than d = " + format_parameter_value(d) + " m");
  require(dam.runout_length >= 4 * d, "runout_length", dam.runout_length, "must be >= 4 d = " + d4);
  {
    // The layer's grains and the floor, box and dam's wall particles, before any is placed.
    const double grains = 0.82 * dam.flow_height * dam.release_length / (d * d);
    const double length = dam.release_length + dam.run_length + dam.runout_length;
    const double box_height =
        1.5 * (dam.flow_height + std::tan(dam.angle_deg * std::numbers::pi / 180) * length);
    const double walls = (2 * length + 2 * box_height + dam.dam_height()) / (d / 2);
    require(grains + walls <= kMaxParticles, "release_length", dam.release_length,
            "with flow_height and the lengths gives about " +
                format_parameter_value(grains + walls) + " particles, which would need about " +
                format_parameter_value((grains + walls) * kBytesPerParticle / 1e9) +
                " GB of memory; at most " + format_parameter_value(kMaxParticles) + " are allowed");
  }
  require(dam.wall_spacing >= 0 && dam.wall_spacing <= d, "wall_spacing", dam.wall_spacing,
          "must be in (0, d = " + format_parameter_value(d) + "] m, or 0 for d");
  require(dam.feed_length >= 0 && dam.feed_length <= dam.release_length, "feed_length",
          dam.feed_length,
          "must be in [0, release_length = " + format_parameter_value(dam.release_length) +
              "] m (0: no feed)");
}

namespace {

// The released layer's lattice: just looser than touching (spacing 1.02 d), its first row and
// column clear of the floor and the upstream wall by the jitter's room; sites up to x_end.
constexpr double kLayerSpacing = 1.02;

std::vector<Vec2> layer_sites(double d, double h, double x_end) {
  const double a = kLayerSpacing * d, row = a * std::numbers::sqrt3 / 2;
  const double lo = d / 2 + 0.5 * (a - d) * (1 - 1e-9);
  std::vector<Vec2> sites;
  for (int j = 0; lo + j * row <= h - d / 2 + 1e-12; ++j)
    for (int i = 0; lo + (i + 0.5 * (j & 1)) * a <= x_end - lo + 1e-12; ++i)
      sites.emplace_back(lo + (i + 0.5 * (j & 1)) * a, lo + j * row);
  return sites;
}

}  // namespace

bool feed_and_drain(ParticleState& state, const ModelParams& model, const InclineDamParams& dam) {
  if (dam.feed_length <= 0) return false;
  const double d = model.d, beyond = dam.dam_position() + 2 * d;
  std::vector<std::uint32_t> index(state.size());  // old index -> new (UINT32_MAX: gone)
  ParticleState out;
  for (std::size_t k = 0; k < state.size(); ++k) {
    const bool leaves = k < state.n_agents && state.r[k].x() > beyond;
    index[k] = leaves ? UINT32_MAX : static_cast<std::uint32_t>(out.r.size());
    if (leaves) continue;
    if (k == state.n_agents) out.n_agents = out.r.size();
    out.r.push_back(state.r[k]);
    out.v.push_back(state.v[k]);
    out.a.push_back(k < state.a.size() ? state.a[k] : Vec2::Zero());
    if (!state.w.empty()) out.w.push_back(state.w[k]), out.alpha.push_back(state.alpha[k]);
  }
  if (state.n_agents == state.size()) out.n_agents = out.r.size();
  // New grains go after the others, before the walls.
  std::vector<Vec2> added;
  const double d2 = d * d * (1 - 1e-9);
  for (const Vec2& site : layer_sites(d, dam.flow_height, dam.feed_length)) {
    bool empty = true;
    for (std::size_t k = 0; k < out.n_agents && empty; ++k)
      empty = (out.r[k] - site).squaredNorm() >= d2;
    for (const Vec2& p : added) empty = empty && (p - site).squaredNorm() >= d2;
    if (empty) added.push_back(site);
  }
  if (added.empty() && out.r.size() == state.size()) return false;
  const auto at = static_cast<long>(out.n_agents);
  out.r.insert(out.r.begin() + at, added.begin(), added.end());
  out.v.insert(out.v.begin() + at, added.size(), Vec2::Zero());
  out.a.insert(out.a.begin() + at, added.size(), Vec2::Zero());
  if (!out.w.empty()) {
    out.w.insert(out.w.begin() + at, added.size(), 0.0);
    out.alpha.insert(out.alpha.begin() + at, added.size(), 0.0);
  }
  const auto shift = [&](std::uint32_t i) {
    return i >= out.n_agents ? i + static_cast<std::uint32_t>(added.size()) : i;
  };
  for (const TangentialSpring& s : state.springs)
    if (index[s.i] != UINT32_MAX && index[s.j] != UINT32_MAX)
      out.springs.push_back({shift(index[s.i]), shift(index[s.j]), s.stretch});
  out.n_agents += added.size();
  // Every acceleration again from the new particles; positions binned afresh.
  std::fill(out.a.begin(), out.a.end(), Vec2::Zero());
  out.time = state.time;
  out.step = state.step;
  state = std::move(out);
  return true;
}

ParticleState incline_dam_state(const ModelParams& model, const InclineDamParams& dam) {
  const double d = model.d;
  RandomStream random(dam.seed);
  // The lattice jittered within the spare room.
  const double jitter = 0.5 * (kLayerSpacing * d - d) * (1 - 1e-9);
  ParticleState state;
  for (const Vec2& site : layer_sites(d, dam.flow_height, dam.release_length)) {
    const double phi = 2 * std::numbers::pi * random.uniform();
    state.r.push_back(site +
                      jitter * std::sqrt(random.uniform()) * Vec2(std::cos(phi), std::sin(phi)));
    state.v.push_back(Vec2::Zero());
  }
  state.n_agents = state.r.size();

  // Wall particle centres lie d/2 outside the free region, so that the grains' bodies meet
  // the floor at y = 0, the dam's face at x = dam_position() and its top at y = H.
  const double spacing = dam.wall_spacing > 0 ? dam.wall_spacing : slurry_wall_spacing(model);
  const double x_dam = dam.dam_position() + d / 2, x_end = dam.end_position() + d / 2;
  const double grain_area = static_cast<double>(state.n_agents) * std::numbers::pi * d * d / 4;
  // The box is closed: the end wall holds the whole release piled in the runout at packing
  // 0.5 above the dam, and the back and end walls are higher than a grain flies on its own
  // energy (released at rest at height <= h and x >= 0, it reaches at most
  // h + tan(angle) x), 1.5x for energy passed on in collisions; a roof at that height
  // catches the rare splash off the dam that gets more, which would otherwise fall past
  // a wall for ever.
  const double h = dam.flow_height;
  const double pile = 2 * (dam.dam_height() + grain_area / (0.5 * dam.runout_length)) + 2 * h;
  const double flight =
      1.5 * (h + std::tan(dam.angle_deg * std::numbers::pi / 180) * dam.end_position());
  const double end_height = std::max(pile, flight);
  ParticleState walls;
  add_wall_line(walls, Vec2(-d / 2, -d / 2), Vec2(x_end, -d / 2), spacing);  // floor
  add_wall_line(walls, Vec2(-d / 2, end_height), Vec2(-d / 2, -d / 2 + spacing),
                spacing);  // back
  add_wall_line(walls, Vec2(x_dam, -d / 2 + spacing), Vec2(x_dam, dam.dam_height() - d / 2),
                spacing);                                                                 // dam
  add_wall_line(walls, Vec2(x_end, -d / 2 + spacing), Vec2(x_end, end_height), spacing);  // end
  add_wall_line(walls, Vec2(x_end - spacing, end_height), Vec2(-d / 2 + spacing, end_height),
                spacing);  // roof

  // Settled on the floor under the normal part of g, behind a gate at the layer's front
  // (frictionless grains would slump forward otherwise); the gate is then lifted: the
  // layer is released at rest, as in a dam-break experiment.
  ParticleState gated = state;
  for (std::size_t k = 0; k < walls.size(); ++k)
    if (walls.r[k].x() <= dam.release_length + d) {
      gated.r.push_back(walls.r[k]);
      gated.v.push_back(Vec2::Zero());
    }
  add_wall_line(gated, Vec2(dam.release_length + d / 2, -d / 2 + spacing),
                Vec2(dam.release_length + d / 2, 2 * h), spacing);
  gated.a.assign(gated.size(), Vec2::Zero());
  const double g = gravity(model) > 0 ? gravity(model) : 9.81;
  const ParticleState settled =
      settle(model, 0.0, -g * std::cos(dam.angle_deg * std::numbers::pi / 180), gated);
  std::copy(settled.r.begin(), settled.r.begin() + static_cast<long>(state.n_agents),
            state.r.begin());
  state.r.insert(state.r.end(), walls.r.begin(), walls.r.end());
  state.v.insert(state.v.end(), walls.v.begin(), walls.v.end());
  state.a.assign(state.r.size(), Vec2::Zero());
  return state;
}

void set_incline_gravity(ModelParams& model, double angle_deg, double g) {
  const double angle = angle_deg * std::numbers::pi / 180;
  model.gx = g * std::sin(angle);
  model.gy = -g * std::cos(angle);
}

std::string scenario_name(const SlurryScenario& scenario) {
  return std::holds_alternative<DrumParams>(scenario) ? "drum" : "incline_dam";
}

}  // namespace sweep::engine
