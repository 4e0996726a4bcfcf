// A slurry run (drum or incline with a dam): equilibrate, then sample the scenario's
// observables over a measurement window. Resumable bit for bit from checkpoint().

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "parameter_checks.hpp"
#include "sweep/engine/observables.hpp"
#include "sweep/engine/simulation.hpp"
#include "sweep/engine/slurry.hpp"
#include "sweep/engine/state_io.hpp"

namespace sweep::engine {
namespace {

// "SWEEPSLR" as a little-endian 64-bit word.
constexpr std::uint64_t kSlurryMagic = 0x524C535045455753ULL;
// 3: a drum's windows in turns, its steady state and the depth profile's blocks. Slurry
// run ids changed with it, so no run resumes from an older checkpoint.
constexpr std::uint32_t kSlurryVersion = 3;

enum class Stage : std::uint32_t { equilibrating = 0, measuring = 1, done = 2 };

double time_step(const SlurryControl& c, const ModelParams& model) {
  return c.dt > 0 ? c.dt : model.contact_time() / c.dt_per_contact;
}

double gravity(const ModelParams& model) {
  return std::hypot(model.gx, model.gy);
}

// The grain contact law's spins and springs (ParticleState::w, alpha, springs), which the
// particle format does not hold.
void write_grain_state(BinaryWriter& out, const ParticleState& state) {
  out.f64s(state.w);
  out.f64s(state.alpha);
  out.u64(state.springs.size());
  for (const TangentialSpring& s : state.springs) {
    out.u32(s.i);
    out.u32(s.j);
    out.f64(s.stretch.x());
    out.f64(s.stretch.y());
  }
}

void read_grain_state(BinaryReader& in, ParticleState& state) {
  state.w = in.f64s();
  state.alpha = in.f64s();
  const std::uint64_t springs = in.u64();
  if (springs > 64 * state.size()) throw StateFileError("slurry checkpoint: bad spring count");
  state.springs.resize(springs);
  for (TangentialSpring& s : state.springs) {
    s.i = in.u32();
    s.j = in.u32();
    const double x = in.f64();
    s.stretch = Vec2(x, in.f64());
  }
  const auto size = [&](const std::vector<double>& v) {
    return v.empty() || v.size() == state.size();
  };
  if (!size(state.w) || !size(state.alpha))
    throw StateFileError("slurry checkpoint: spins of another particle count");
}

// One turn of a drum [s] (0 for a drum at rest, which validate() refuses to run).
double turn_time(const SlurryScenario& scenario, const ModelParams& model) {
  const auto* drum = std::get_if<DrumParams>(&scenario);
  const double omega = drum ? std::abs(drum->omega(model)) : 0.0;
  return omega > 0 ? 2 * std::numbers::pi / omega : 0.0;
}

}  // namespace

double sample_interval(const SlurryControl& c, const SlurryScenario& scenario,
                       const ModelParams& model) {
  if (!std::holds_alternative<DrumParams>(scenario)) return c.sample_interval;
  return turn_time(scenario, model) / c.samples_per_turn;
}

double expected_sim_time(const SlurryControl& c, const SlurryScenario& scenario,
                         const ModelParams& model) {
  if (!std::holds_alternative<DrumParams>(scenario))
    return c.equilibration_time + c.measurement_time;
  const double first_test = std::max(c.steady.min_turns, 2 * c.steady.window_turns);
  return turn_time(scenario, model) *
         ((c.steady_state ? first_test : c.steady.min_turns) + c.measurement_turns);
}

double max_sim_time(const SlurryControl& c, const SlurryScenario& scenario,
                    const ModelParams& model) {
  if (!std::holds_alternative<DrumParams>(scenario) || !c.steady_state)
    return expected_sim_time(c, scenario, model);
  return turn_time(scenario, model) *
         (std::max(c.steady.max_turns, c.steady.min_turns) + c.measurement_turns);
}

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
  require(c.samples_per_turn >= 20 && c.samples_per_turn <= 100000, "samples_per_turn",
          c.samples_per_turn, "must be in [20, 100000]");
  const DrumSteadyRule& s = c.steady;
  require(s.min_turns >= 0, "min_turns", s.min_turns, "must be >= 0 turns");
  require(s.window_turns > 0, "window_turns", s.window_turns, "must be > 0 turns");
  require(s.window_turns * c.samples_per_turn >= 4, "window_turns", s.window_turns,
          "must hold >= 4 samples (samples_per_turn = " + std::to_string(c.samples_per_turn) + ")");
  require(s.z > 0, "steady_z", s.z, "must be > 0");
  require(s.abs_tol >= 0, "steady_abs_tol", s.abs_tol, "must be >= 0");
  require(s.max_turns >= s.min_turns, "max_turns", s.max_turns,
          "must be >= min_turns = " + format_parameter_value(s.min_turns));
  require(c.measurement_turns >= 1, "measurement_turns", c.measurement_turns,
          "must be >= 1 (a window of at least one full turn)");
  require_crowd_interval(c.crowd_interval);
  require(c.crowd_interval == 1 || !model.grain_contacts(), "crowd_interval", c.crowd_interval,
          "must be 1 with damped or frictional grains (restitution < 1, friction or "
          "wall_friction > 0): the grain contact law runs in the exact engine only");
  // The hold's bias grows with the hold over the fluid's relaxation time m/(Cv d): measured
  // on the drum at 0.055 within the seeds' spread, at 0.14 10% off, at 0.55 another bed.
  const double relaxation = model.m / (model.Cv * model.d), dt = time_step(c, model);
  const double hold = c.crowd_interval * dt, longest = kMaxHoldOverRelaxation * relaxation;
  if (c.crowd_interval > 1 && hold > longest) {  // relaxation is finite then (Cv > 0)
    const double most = std::clamp(std::floor(longest / dt), 1.0, 1.0 * kMaxCrowdInterval);
    throw ParameterError(
        "crowd_interval", c.crowd_interval,
        "must hold v_c for at most " + format_parameter_value(kMaxHoldOverRelaxation) +
            " of the fluid's relaxation time m/(Cv d) = " + format_parameter_value(relaxation) +
            " s, so at most " + std::to_string(static_cast<int>(most)) +
            " here (k dt = " + format_parameter_value(hold) + " s)");
  }
  require(c.delta_blocks >= 1 && c.delta_blocks <= 1000, "delta_blocks", c.delta_blocks,
          "must be in [1, 1000]");
}

struct SlurryRun::Impl {
  ModelParams model;  // as the scenario runs it (scenario_model)
  SlurryScenario scenario;
  SlurryControl control;
  double R = 0, omega = 0;
  double turn = 0;  // drum: one turn [s]
  long steps_per_sample = 1;
  long measure_samples = 1;  // samples the window is expected to hold (for the blocks)
  Simulation simulation;
  Stage stage = Stage::equilibrating;
  bool converged = false;
  double steady_time = -1;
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
        turn(turn_time(s, m)),
        steps_per_sample(std::max(1L, std::lround(sample_interval(c, s, m) / time_step(c, m)))),
        simulation(m, time_step(c, m), std::move(initial), threads, scenario_skin(m),
                   c.crowd_interval) {
    measure_samples = std::max(1L, std::lround(window_length() / sample_time()));
    if (equilibration_length() <= 0 && !(is_drum() && control.steady_state)) begin_window(false);
  }

  double sample_time() const { return static_cast<double>(steps_per_sample) * simulation.dt(); }
  bool is_drum() const { return std::holds_alternative<DrumParams>(scenario); }
  // [s]: the dam's fixed times; a drum's in turns (its equilibration the rule's minimum).
  double equilibration_length() const {
    return is_drum() ? control.steady.min_turns * turn : control.equilibration_time;
  }
  double window_length() const {
    return is_drum() ? control.measurement_turns * turn : control.measurement_time;
  }

  void begin_window(bool steady) {
    converged = steady;
    steady_time = steady ? simulation.time() : -1;
    stage = Stage::measuring;
    measure_start = simulation.time();
    measure_from = series.size();
  }

  // The drum's steady-state rule on the samples so far (DrumSteadyRule).
  bool drum_steady() const {
    const auto per_window =
        static_cast<std::size_t>(std::lround(control.steady.window_turns * turn / sample_time()));
    if (per_window < 4 || series.size() < 2 * per_window) return false;
    const std::size_t first = series.size() - 2 * per_window;
    for (double DrumMetrics::*field : {&DrumMetrics::wall_follow, &DrumMetrics::bed_angle}) {
      std::vector<double> a, b;
      for (std::size_t k = first; k < series.size(); ++k)
        (k < first + per_window ? a : b).push_back(series[k].drum.*field);
      const MeanWithError ma = block_mean(a, 4), mb = block_mean(b, 4);
      const double allowed =
          std::max(control.steady.abs_tol, control.steady.z * std::hypot(ma.error, mb.error));
      if (std::abs(ma.mean - mb.mean) > allowed) return false;
    }
    return true;
  }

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

  // The dam's steady feed, after a sample (feed_and_drain): the simulation goes on from the
  // topped-up particles.
  void feed() {
    const auto* dam = std::get_if<InclineDamParams>(&scenario);
    if (!dam || dam->feed_length <= 0) return;
    ParticleState next = simulation.state();
    if (!feed_and_drain(next, model, *dam)) return;
    simulation = Simulation(model, simulation.dt(), std::move(next), simulation.threads(),
                            scenario_skin(model), control.crowd_interval);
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
      const long index = static_cast<long>(series.size() - measure_from) - 1;
      const int blocks = control.delta_blocks;
      const auto block = static_cast<int>(index * blocks / measure_samples);
      accumulate_depth_profile(depth, state, model, R, omega, control.depth_bins, block, blocks);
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
      feed();
      // Sample times are whole steps: half a sample of slack keeps a window its length.
      const double t = simulation.time() + 0.5 * sample_time();
      if (stage == Stage::equilibrating) {
        if (is_drum() && control.steady_state) {
          if (t >= equilibration_length() && drum_steady())
            begin_window(true);
          else if (t >= std::max(control.steady.max_turns, control.steady.min_turns) * turn)
            begin_window(false);
        } else if (t >= equilibration_length()) {
          begin_window(!is_drum());
        }
        continue;  // the sample that ends equilibration is not measured
      }
      accumulate(state, sample);
      if (t >= measure_start + window_length()) stage = Stage::done;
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
    out.converged = converged;
    out.steady_time = steady_time;
    out.measure_start = measure_start;
    out.measure_end = simulation.time();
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
    const ParticleState state = simulation.state();
    write_particles(out, state);
    write_grain_state(out, state);
    out.u32(static_cast<std::uint32_t>(stage));
    out.u32(converged ? 1 : 0);
    out.f64(steady_time);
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
    out.i64(depth.bins);
    out.i64(depth.blocks);
    for (const auto* v :
         {&depth.count, &depth.velocity, &depth.layer_count, &depth.layer_velocity, &depth.samples})
      out.f64s(*v);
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
    converged = in.u32() != 0;
    steady_time = in.f64();
    measure_start = in.f64();
    measure_from = in.u64();
    series.resize(in.u64());
    for (SlurrySample& s : series) {
      for (double* x : fields(s.drum)) *x = in.f64();
      for (double* x : {&s.t, &s.front, &s.froude, &s.kinetic_energy}) *x = in.f64();
    }
    for (double* x : fields(metric_sums)) *x = in.f64();
    metric_samples = in.f64();
    depth.bins = static_cast<int>(in.i64());
    depth.blocks = static_cast<int>(in.i64());
    for (auto* v :
         {&depth.count, &depth.velocity, &depth.layer_count, &depth.layer_velocity, &depth.samples})
      *v = in.f64s();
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
  if (const auto* drum = std::get_if<DrumParams>(&scenario)) {
    // Its windows are in turns: a drum must turn, and a sample be at least a step.
    require(drum->omega(model) != 0, drum->Fr > 0 ? "Fr" : "rpm", drum->rpm,
            "must be > 0: a drum's windows are measured in turns");
    const double interval = sample_interval(control, scenario, model);
    require(interval >= time_step(control, model), "samples_per_turn", control.samples_per_turn,
            "gives samples " + format_parameter_value(interval) + " s apart, less than dt = " +
                format_parameter_value(time_step(control, model)) + " s");
  }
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
  const Impl& run = *impl_;
  const double total = run.stage == Stage::measuring
                           ? run.measure_start + run.window_length()
                           : expected_sim_time(run.control, run.scenario, run.model);
  return std::clamp(run.simulation.time() / total, 0.0, 0.999);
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
  if (version != kSlurryVersion)
    throw StateFileError("slurry checkpoint version " + std::to_string(version) +
                         " is not supported (this build reads " + std::to_string(kSlurryVersion) +
                         ")");
  const std::string name = in.str();
  if (name != scenario_name(scenario))
    throw StateFileError("slurry checkpoint is of a '" + name + "' run, not '" +
                         scenario_name(scenario) + "'");
  const long steps_per_sample = in.i64();
  const double dt = in.f64();
  ParticleState state = read_particles(in, true);
  read_grain_state(in, state);
  const ModelParams m = checked_model(model, scenario, control);
  auto impl = std::make_unique<Impl>(m, scenario, control, std::move(state), threads);
  if (impl->steps_per_sample != steps_per_sample || impl->simulation.dt() != dt)
    throw StateFileError("slurry checkpoint was written with another dt or sample interval");
  impl->restore(in);
  return SlurryRun(std::move(impl));
}

}  // namespace sweep::engine
