// A slurry run (drum or incline with a dam): equilibrate, then sample the scenario's
// observables over a measurement window. Resumable bit for bit from checkpoint().

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "parameter_checks.hpp"
#include "sweep/engine/simulation.hpp"
#include "sweep/engine/slurry.hpp"
#include "sweep/engine/state_io.hpp"

namespace sweep::engine {
namespace {

// "SWEEPSLR" as a little-endian 64-bit word.
constexpr std::uint64_t kSlurryMagic = 0x524C535045455753ULL;
constexpr std::uint32_t kSlurryVersion = 2;  // 2: the particles carry the held v_c; 1 is read

enum class Stage : std::uint32_t { equilibrating = 0, measuring = 1, done = 2 };

double time_step(const SlurryControl& c, const ModelParams& model) {
  return c.dt > 0 ? c.dt : model.contact_time() / c.dt_per_contact;
}

double gravity(const ModelParams& model) {
  return std::hypot(model.gx, model.gy);
}

}  // namespace

ModelParams scenario_model(const ModelParams& model, const SlurryScenario& scenario) {
  ModelParams m = model;
  if (const auto* drum = std::get_if<DrumParams>(&scenario)) {
    m.wall_omega = drum->omega(model);
  } else {
    const auto& dam = std::get<InclineDamParams>(scenario);
    set_incline_gravity(m, dam.angle_deg, gravity(model) > 0 ? gravity(model) : 9.81);
    m.wall_omega = 0;
  }
  return m;
}

ParticleState scenario_state(const ModelParams& model, const SlurryScenario& scenario) {
  if (const auto* drum = std::get_if<DrumParams>(&scenario)) return drum_state(model, *drum);
  return incline_dam_state(model, std::get<InclineDamParams>(scenario));
}

namespace {

double drum_radius(const SlurryScenario& scenario) {
  const auto* drum = std::get_if<DrumParams>(&scenario);
  return drum ? drum->D / 2 : 0.0;
}

// The five drum metrics as one array, for sums and checkpoints.
std::vector<double*> fields(DrumMetrics& m) {
  return {&m.wall_follow, &m.airborne, &m.coverage, &m.bed_angle, &m.surface_speed};
}

}  // namespace

void validate(const SlurryControl& c, const ModelParams& model) {
  require(c.dt >= 0, "dt", c.dt, "must be > 0 s (or 0 for t_contact/dt_per_contact)");
  require(c.dt_per_contact >= 10, "dt_per_contact", c.dt_per_contact, "must be >= 10");
  const double t_contact = model.contact_time();
  require(time_step(c, model) <= t_contact / 10, "dt", time_step(c, model),
          "must be <= t_contact/10 = " + format_parameter_value(t_contact / 10) +
              " s (t_contact = pi sqrt(m/(2 kn)) = " + format_parameter_value(t_contact) + " s)");
  require(c.equilibration_time >= 0, "equilibration_time", c.equilibration_time, "must be >= 0 s");
  require(c.sample_interval >= time_step(c, model), "sample_interval", c.sample_interval,
          "must be >= dt = " + format_parameter_value(time_step(c, model)) + " s");
  require(c.measurement_time >= c.sample_interval, "measurement_time", c.measurement_time,
          "must be >= sample_interval = " + format_parameter_value(c.sample_interval) + " s");
  require(c.depth_bins >= 2 && c.depth_bins <= 10000, "depth_bins", c.depth_bins,
          "must be in [2, 10000]");
  require(c.surface_bins >= 2 && c.surface_bins <= 10000, "surface_bins", c.surface_bins,
          "must be in [2, 10000]");
  require(c.frame_interval >= 0, "frame_interval", c.frame_interval,
          "must be >= 0 s (0: no frames)");
}

struct SlurryRun::Impl {
  ModelParams model;  // as the scenario runs it (scenario_model)
  SlurryScenario scenario;
  SlurryControl control;
  double R = 0, omega = 0;
  long steps_per_sample = 1;
  Simulation simulation;
  Stage stage = Stage::equilibrating;
  double measure_start = 0;
  std::size_t measure_from = 0;  // index of the first measured sample
  std::vector<SlurrySample> series;
  DrumMetrics metric_sums;
  double metric_samples = 0;
  DepthProfileSums depth;
  FreeSurfaceSums surface;

  Impl(const ModelParams& m, const SlurryScenario& s, const SlurryControl& c, ParticleState initial,
       int threads)
      : model(m),
        scenario(s),
        control(c),
        R(drum_radius(s)),
        omega(m.wall_omega),
        steps_per_sample(std::max(1L, std::lround(c.sample_interval / time_step(c, m)))),
        simulation(m, time_step(c, m), std::move(initial), threads, scenario_skin(m)) {
    if (control.equilibration_time <= 0) stage = Stage::measuring;
  }

  double sample_time() const { return static_cast<double>(steps_per_sample) * simulation.dt(); }
  bool is_drum() const { return std::holds_alternative<DrumParams>(scenario); }

  // A grain that got past the incline's walls would fall for ever (and grow the cell grid
  // without bound): stop with a clear message instead.
  void check_contained(const ParticleState& state) const {
    if (is_drum()) return;
    const auto& dam = std::get<InclineDamParams>(scenario);
    const double d = model.d;
    for (std::size_t k = 0; k < state.n_agents; ++k) {
      const Vec2& r = state.r[k];
      if (r.x() < -d || r.x() > dam.end_position() + d || r.y() < -d)
        throw BlowUpError("grain " + std::to_string(k) +
                          " left the incline at t = " + std::to_string(state.time) +
                          " s (x = " + std::to_string(r.x()) + " m, y = " + std::to_string(r.y()) +
                          " m): contacts too soft for its speed, or dt too large");
    }
  }

  SlurrySample measure(const ParticleState& state) const {
    SlurrySample s;
    s.t = state.time;
    for (std::size_t k = 0; k < state.n_agents; ++k)
      s.kinetic_energy += 0.5 * model.m * state.v[k].squaredNorm();
    if (is_drum()) {
      s.drum = measure_drum(state, model, R, omega);
    } else {
      const auto& dam = std::get<InclineDamParams>(scenario);
      s.front = flow_front(state, model);
      s.froude = read_gauge(state, model, dam).froude;
    }
    return s;
  }

  void accumulate(const ParticleState& state, SlurrySample& sample) {
    if (is_drum()) {
      DrumMetrics& m = sample.drum;
      const std::vector<double*> add = fields(m), sum = fields(metric_sums);
      for (std::size_t k = 0; k < add.size(); ++k) *sum[k] += *add[k];
      metric_samples += 1;
      accumulate_depth_profile(depth, state, model, R, omega, control.depth_bins);
    } else {
      accumulate_free_surface(surface, state, model, std::get<InclineDamParams>(scenario),
                              control.surface_bins);
    }
  }

  bool advance(int samples) {
    for (int k = 0; k < samples && stage != Stage::done; ++k) {
      simulation.advance(steps_per_sample);
      const ParticleState state = simulation.state();
      check_contained(state);
      SlurrySample sample = measure(state);
      series.push_back(sample);
      // Sample times are whole steps: half a sample of slack keeps a window its length.
      const double t = simulation.time() + 0.5 * sample_time();
      if (stage == Stage::equilibrating) {
        if (t >= control.equilibration_time) {
          stage = Stage::measuring;
          measure_start = simulation.time();
          measure_from = series.size();
        }
        continue;  // the sample that ends equilibration is not measured
      }
      accumulate(state, sample);
      if (t >= measure_start + control.measurement_time) stage = Stage::done;
    }
    return stage == Stage::done;
  }

  SlurryResult result() const {
    if (stage != Stage::done) throw std::logic_error("SlurryRun::result: run not finished");
    SlurryResult out;
    out.scenario = scenario_name(scenario);
    out.grains = static_cast<int>(simulation.n_agents());
    out.series = series;
    out.steps = simulation.step();
    out.final_state = simulation.state();
    if (is_drum()) {
      out.omega = omega;
      const double g = gravity(model);
      out.Fr = g > 0 ? omega * omega * R / g : 0.0;
      DrumMetrics mean = metric_sums;
      for (double* x : fields(mean)) *x /= std::max(1.0, metric_samples);
      out.drum_metrics = mean;
      out.regime = classify_drum(mean);
      out.depth = depth_profile(depth, R);
    } else {
      out.surface = free_surface_profile(surface, model, std::get<InclineDamParams>(scenario));
      out.Fr = out.surface.froude;
    }
    return out;
  }

  std::vector<std::uint8_t> checkpoint() const {
    BinaryWriter out;
    out.u64(kSlurryMagic);
    out.u32(kSlurryVersion);
    out.str(scenario_name(scenario));
    out.i64(steps_per_sample);
    out.f64(simulation.dt());
    write_particles(out, simulation.state());
    out.u32(static_cast<std::uint32_t>(stage));
    out.f64(measure_start);
    out.u64(measure_from);
    out.u64(series.size());
    for (SlurrySample s : series) {
      for (double* x : fields(s.drum)) out.f64(*x);
      for (double x : {s.t, s.front, s.froude, s.kinetic_energy}) out.f64(x);
    }
    DrumMetrics sums = metric_sums;
    for (double* x : fields(sums)) out.f64(*x);
    out.f64(metric_samples);
    out.f64s(depth.count);
    out.f64s(depth.velocity);
    out.f64(depth.samples);
    for (const auto* v : {&surface.height, &surface.filled, &surface.low_grains,
                          &surface.low_velocity, &surface.moving, &surface.velocity})
      out.f64s(*v);
    for (double x :
         {surface.gauge_height, surface.gauge_speed, surface.gauge_samples, surface.samples})
      out.f64(x);
    return out.bytes();
  }

  void restore(BinaryReader& in) {
    stage = static_cast<Stage>(in.u32());
    if (stage > Stage::done) throw StateFileError("slurry checkpoint: bad stage");
    measure_start = in.f64();
    measure_from = in.u64();
    series.resize(in.u64());
    for (SlurrySample& s : series) {
      for (double* x : fields(s.drum)) *x = in.f64();
      for (double* x : {&s.t, &s.front, &s.froude, &s.kinetic_energy}) *x = in.f64();
    }
    for (double* x : fields(metric_sums)) *x = in.f64();
    metric_samples = in.f64();
    depth.count = in.f64s();
    depth.velocity = in.f64s();
    depth.samples = in.f64();
    for (auto* v : {&surface.height, &surface.filled, &surface.low_grains, &surface.low_velocity,
                    &surface.moving, &surface.velocity})
      *v = in.f64s();
    for (double* x :
         {&surface.gauge_height, &surface.gauge_speed, &surface.gauge_samples, &surface.samples})
      *x = in.f64();
    if (!in.at_end()) throw StateFileError("slurry checkpoint has trailing bytes");
  }
};

namespace {

// Validates everything at the door and returns the model the scenario runs.
ModelParams checked_model(const ModelParams& model, const SlurryScenario& scenario,
                          const SlurryControl& control) {
  validate(model);
  std::visit([&](const auto& s) { validate(s, model); }, scenario);
  validate(control, model);
  return scenario_model(model, scenario);
}

}  // namespace

SlurryRun::SlurryRun(const ModelParams& model, const SlurryScenario& scenario,
                     const SlurryControl& control, ParticleState initial, int threads) {
  const ModelParams m = checked_model(model, scenario, control);
  if (initial.size() == 0) initial = scenario_state(m, scenario);
  initial.time = 0;
  initial.step = 0;
  impl_ = std::make_unique<Impl>(m, scenario, control, std::move(initial), threads);
}

SlurryRun::SlurryRun(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SlurryRun::~SlurryRun() = default;
SlurryRun::SlurryRun(SlurryRun&&) noexcept = default;
SlurryRun& SlurryRun::operator=(SlurryRun&&) noexcept = default;

bool SlurryRun::advance(int samples) {
  return impl_->advance(samples);
}
bool SlurryRun::finished() const {
  return impl_->stage == Stage::done;
}
RunPosition SlurryRun::position() const {
  return {fraction_done(), time()};
}

double SlurryRun::time() const {
  return impl_->simulation.time();
}
double SlurryRun::fraction_done() const {
  if (impl_->stage == Stage::done) return 1.0;
  const double total = impl_->control.equilibration_time + impl_->control.measurement_time;
  return std::clamp(impl_->simulation.time() / total, 0.0, 0.999);
}
SlurryResult SlurryRun::result() const {
  return impl_->result();
}
ParticleState SlurryRun::state() const {
  return impl_->simulation.state();
}
std::vector<std::uint8_t> SlurryRun::checkpoint() const {
  return impl_->checkpoint();
}
int SlurryRun::threads() const {
  return impl_->simulation.threads();
}

void SlurryRun::set_threads(int threads) {
  impl_->simulation.set_threads(std::max(1, threads));
}

SlurryRun SlurryRun::resume(const ModelParams& model, const SlurryScenario& scenario,
                            const SlurryControl& control, const std::vector<std::uint8_t>& bytes,
                            int threads) {
  BinaryReader in(bytes);
  if (bytes.size() < 12 || in.u64() != kSlurryMagic)
    throw StateFileError("not a sweep slurry checkpoint (bad magic)");
  const std::uint32_t version = in.u32();
  if (version < 1 || version > kSlurryVersion)
    throw StateFileError("slurry checkpoint version " + std::to_string(version) +
                         " is not supported (this build reads 1 to " +
                         std::to_string(kSlurryVersion) + ")");
  const std::string name = in.str();
  if (name != scenario_name(scenario))
    throw StateFileError("slurry checkpoint is of a '" + name + "' run, not '" +
                         scenario_name(scenario) + "'");
  const long steps_per_sample = in.i64();
  const double dt = in.f64();
  ParticleState state = read_particles(in, version >= 2);
  const ModelParams m = checked_model(model, scenario, control);
  auto impl = std::make_unique<Impl>(m, scenario, control, std::move(state), threads);
  if (impl->steps_per_sample != steps_per_sample || impl->simulation.dt() != dt)
    throw StateFileError("slurry checkpoint was written with another dt or sample interval");
  impl->restore(in);
  return SlurryRun(std::move(impl));
}

}  // namespace sweep::engine
