#include "sweep/engine/run_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "sweep/engine/circular_arena.hpp"
#include "sweep/engine/simulation.hpp"
#include "sweep/engine/state_io.hpp"

namespace sweep::engine {
namespace {

// "SWEEPRUN" as a little-endian 64-bit word.
constexpr std::uint64_t kRunMagic = 0x4E55525045455753ULL;
constexpr std::uint32_t kRunVersion = 2;  // 2: the particles carry the held v_c; 1 is read
constexpr double kCoreRadius = 0.15;      // r/R below which the central density is measured

enum class Stage : std::uint32_t { equilibrating = 0, measuring = 1, done = 2 };

std::vector<double> column(const std::vector<Sample>& samples, std::size_t from,
                           double Sample::*field) {
  std::vector<double> out;
  for (std::size_t k = from; k < samples.size(); ++k) out.push_back(samples[k].*field);
  return out;
}

// Time-averaged sums over the measurement window, per radial bin and per histogram bin.
struct Accumulators {
  std::vector<double> count, vr, vtheta, speed, panic;  // per radial bin
  std::vector<double> hist_vr, hist_vtheta;
  double hist_outside_vr = 0, hist_outside_vtheta = 0, hist_total = 0;
  double samples = 0;
  std::vector<std::vector<Vec2>> frames;  // agent positions for the MSD
  std::vector<double> frame_times;

  void reset(const RunControl& c) {
    for (auto* v : {&count, &vr, &vtheta, &speed, &panic})
      v->assign(static_cast<std::size_t>(c.profile_bins), 0.0);
    hist_vr.assign(static_cast<std::size_t>(c.histogram_bins), 0.0);
    hist_vtheta.assign(static_cast<std::size_t>(c.histogram_bins), 0.0);
    hist_outside_vr = hist_outside_vtheta = hist_total = samples = 0;
    frames.clear();
    frame_times.clear();
  }

  std::vector<std::vector<double>*> arrays() {
    return {&count, &vr, &vtheta, &speed, &panic, &hist_vr, &hist_vtheta, &frame_times};
  }
};

}  // namespace

void validate(const RunControl& c) {
  auto require = [](bool ok, const std::string& name, double value, const std::string& allowed) {
    if (!ok) throw ParameterError(name, value, allowed);
  };
  require(c.sample_interval > 0, "run.sample_interval", c.sample_interval, "must be > 0 s");
  require(c.measurement_time >= c.sample_interval, "run.measurement_time", c.measurement_time,
          "must be >= sample_interval");
  require(c.equilibration_time >= 0, "run.equilibration_time", c.equilibration_time,
          "must be >= 0 s");
  require(c.steady.min_time >= 0, "steady.min_time", c.steady.min_time, "must be >= 0 s");
  require(c.steady.window >= 4 * c.sample_interval, "steady.window", c.steady.window,
          "must be >= 4 sample intervals");
  require(c.steady.z > 0, "steady.z", c.steady.z, "must be > 0");
  require(c.steady.abs_tol >= 0, "steady.abs_tol", c.steady.abs_tol, "must be >= 0");
  require(c.steady.max_time >= c.steady.min_time, "steady.max_time", c.steady.max_time,
          "must be >= min_time");
  require(c.profile_bins >= 1, "run.profile_bins", c.profile_bins, "must be >= 1");
  require(c.histogram_bins >= 1, "run.histogram_bins", c.histogram_bins, "must be >= 1");
  require(c.histogram_range > 0, "run.histogram_range", c.histogram_range, "must be > 0");
  require(c.msd_frames >= 2, "run.msd_frames", c.msd_frames, "must be >= 2");
  require(c.frame_interval >= 0, "run.frame_interval", c.frame_interval,
          "must be >= 0 s (0: no frames)");
}

// Consecutive windows of V and mean speed agree within z combined standard errors.
bool steady_state_met(const std::vector<Sample>& series, std::size_t per_window,
                      const SteadyStateRule& rule) {
  if (per_window < 4 || series.size() < 2 * per_window) return false;
  const std::size_t first = series.size() - 2 * per_window;
  for (double Sample::*field : {&Sample::V, &Sample::speed}) {
    std::vector<double> all = column(series, first, field);
    const std::vector<double> a(all.begin(), all.begin() + static_cast<long>(per_window));
    const std::vector<double> b(all.begin() + static_cast<long>(per_window), all.end());
    const MeanWithError ma = block_mean(a, 4), mb = block_mean(b, 4);
    const double allowed = std::max(rule.abs_tol, rule.z * std::hypot(ma.error, mb.error));
    if (std::abs(ma.mean - mb.mean) > allowed) return false;
  }
  return true;
}

struct RunProtocol::Impl {
  SimulationParams params;
  RunControl control;
  double R = 0, U = 0;
  long steps_per_sample = 1;
  Simulation simulation;
  Stage stage = Stage::equilibrating;
  std::vector<Sample> series;
  std::size_t measure_from = 0;  // index of the first measured sample
  bool converged = false;
  double steady_time = -1;
  double measure_start = 0;
  long frame_stride = 1;
  Accumulators acc;

  Impl(const SimulationParams& p, const RunControl& c, ParticleState initial, int threads)
      : params(p),
        control(c),
        R(initial.n_walls() > 0 ? arena_radius(initial, p.model.d) : p.arena.R),
        U(p.model.characteristic_speed(R)),
        steps_per_sample(std::max(1L, std::lround(c.sample_interval / p.time_step()))),
        simulation(p.model, p.time_step(), std::move(initial), threads, p.skin, p.crowd_interval) {
    validate(c);
    const long measure_samples = std::lround(c.measurement_time / c.sample_interval);
    frame_stride = std::max(1L, (measure_samples + c.msd_frames - 1) / c.msd_frames);
    acc.reset(c);
  }

  double sample_time() const { return static_cast<double>(steps_per_sample) * simulation.dt(); }

  bool steady() const {
    const auto per_window =
        static_cast<std::size_t>(std::lround(control.steady.window / sample_time()));
    return steady_state_met(series, per_window, control.steady);
  }

  void start_measuring(bool met) {
    converged = met;
    steady_time = met ? simulation.time() : -1;
    stage = Stage::measuring;
    measure_start = simulation.time();
    measure_from = series.size();
  }

  void accumulate(const ParticleState& state, const Sample&) {
    const ForceField forces = simulation.last_forces();
    const double mb = params.model.m * params.model.beta;
    const double cd = params.model.Cv * params.model.d;
    const int bins = control.profile_bins;
    const int hbins = control.histogram_bins;
    const double range = control.histogram_range;
    auto hist_bin = [&](double x) {
      return static_cast<int>(std::floor((x + range) / (2 * range) * hbins));
    };
    for (std::size_t k = 0; k < state.n_agents; ++k) {
      const Vec2& r = state.r[k];
      const Vec2& v = state.v[k];
      const double rn = r.norm();
      const double vr = rn > 0 ? r.dot(v) / rn / U : 0.0;
      const double vt = rn > 0 ? (r.x() * v.y() - r.y() * v.x()) / rn / U : 0.0;
      const int bin = std::min(bins - 1, static_cast<int>(rn / R * bins));
      acc.count[bin] += 1;
      acc.vr[bin] += vr;
      acc.vtheta[bin] += vt;
      acc.speed[bin] += v.norm() / U;
      const double denominator = mb + cd * forces.crowd_velocity[k].norm();
      acc.panic[bin] += denominator > 0 ? mb / denominator : 1.0;
      const int hr = hist_bin(vr), ht = hist_bin(vt);
      if (hr >= 0 && hr < hbins)
        acc.hist_vr[hr] += 1;
      else
        acc.hist_outside_vr += 1;
      if (ht >= 0 && ht < hbins)
        acc.hist_vtheta[ht] += 1;
      else
        acc.hist_outside_vtheta += 1;
      acc.hist_total += 1;
    }
    acc.samples += 1;
    const long measured = static_cast<long>(series.size() - measure_from) - 1;
    if (measured % frame_stride == 0 && static_cast<int>(acc.frames.size()) < control.msd_frames) {
      acc.frames.emplace_back(state.r.begin(), state.r.begin() + static_cast<long>(state.n_agents));
      acc.frame_times.push_back(state.time);
    }
  }

  bool advance(int samples) {
    for (int k = 0; k < samples && stage != Stage::done; ++k) {
      simulation.advance(steps_per_sample);
      const ParticleState state = simulation.state();
      const Sample sample = measure_sample(state, U);
      series.push_back(sample);
      // Sample times are whole steps, a little off the requested interval: half a sample of
      // slack keeps a 2 s window 2 s long.
      const double t = simulation.time() + 0.5 * sample_time();
      if (stage == Stage::equilibrating) {
        if (!control.wait_for_steady) {
          if (t >= control.equilibration_time) start_measuring(false);
        } else if (t >= control.steady.min_time && steady()) {
          start_measuring(true);
        } else if (t >= control.steady.max_time) {
          start_measuring(false);
        }
        continue;  // the sample that ends equilibration is not measured
      }
      accumulate(state, sample);
      if (t >= measure_start + control.measurement_time) stage = Stage::done;
    }
    return stage == Stage::done;
  }

  RunProgress progress() const {
    RunProgress p;
    p.measuring = stage != Stage::equilibrating;
    p.time = simulation.time();
    p.steps = simulation.step();
    const double equilibration =
        control.wait_for_steady ? control.steady.max_time : control.equilibration_time;
    if (stage == Stage::equilibrating) {
      // Upper bound: the cap. Reported as a fraction of the longest possible run.
      p.fraction = p.time / (equilibration + control.measurement_time);
    } else if (stage == Stage::measuring) {
      const double done = p.time - measure_start;
      p.fraction = (measure_start + done) / (measure_start + control.measurement_time);
    } else {
      p.fraction = 1.0;
    }
    p.fraction = std::clamp(p.fraction, 0.0, 1.0);
    return p;
  }

  MsdCurve msd() const {
    MsdCurve curve;
    const std::size_t frames = acc.frames.size();
    if (frames < 2) return curve;
    std::vector<std::size_t> lags;
    for (double l = 1; l < static_cast<double>(frames); l *= 1.25) {
      const auto lag = static_cast<std::size_t>(std::lround(l));
      if (lag < frames && (lags.empty() || lag != lags.back())) lags.push_back(lag);
    }
    for (std::size_t lag : lags) {
      double sum = 0;
      std::size_t terms = 0;
      for (std::size_t origin = 0; origin + lag < frames; ++origin) {
        const auto& a = acc.frames[origin];
        const auto& b = acc.frames[origin + lag];
        for (std::size_t k = 0; k < a.size(); ++k) sum += (b[k] - a[k]).squaredNorm();
        terms += a.size();
      }
      curve.lag.push_back(acc.frame_times[lag] - acc.frame_times[0]);
      curve.msd.push_back(sum / static_cast<double>(terms));
    }
    return curve;
  }

  RunResult result() const {
    if (stage != Stage::done) throw std::logic_error("RunProtocol::result: run not finished");
    RunResult out;
    const std::vector<double> V = column(series, measure_from, &Sample::V);
    const MeanWithError Vm = block_mean(V);
    out.Vavg = Vm.mean;
    out.Vavg_err = Vm.error;
    out.G = binder_cumulant(V);
    out.speed = block_mean(column(series, measure_from, &Sample::speed)).mean;
    out.vtheta = block_mean(column(series, measure_from, &Sample::vtheta)).mean;
    out.polarization = block_mean(column(series, measure_from, &Sample::polarization)).mean;
    out.rotation_sense = out.vtheta > 0 ? 1 : (out.vtheta < 0 ? -1 : 0);
    out.converged = converged;
    out.steady_time = steady_time;
    out.measure_start = measure_start;
    out.measure_end = simulation.time();
    out.steps = simulation.step();
    out.series = series;

    const int bins = control.profile_bins;
    const double mean_density =
        static_cast<double>(simulation.n_agents()) / (std::numbers::pi * R * R);
    double core_count = 0;
    RadialProfile& p = out.profile;
    for (int b = 0; b < bins; ++b) {
      const double lo = static_cast<double>(b) / bins, hi = static_cast<double>(b + 1) / bins;
      const double area = std::numbers::pi * R * R * (hi * hi - lo * lo);
      const double n = acc.count[b];
      p.r_over_R.push_back(0.5 * (lo + hi));
      p.vr.push_back(n > 0 ? acc.vr[b] / n : 0.0);
      p.vtheta.push_back(n > 0 ? acc.vtheta[b] / n : 0.0);
      p.speed.push_back(n > 0 ? acc.speed[b] / n : 0.0);
      p.panic.push_back(n > 0 ? acc.panic[b] / n : 0.0);
      p.density.push_back(n / std::max(1.0, acc.samples) / area / mean_density);
      if (hi <= kCoreRadius + 1e-12) core_count += n;
    }
    double core_hi = 0;
    for (int b = 0; b < bins; ++b)
      if (static_cast<double>(b + 1) / bins <= kCoreRadius + 1e-12) core_hi = (b + 1.0) / bins;
    if (core_hi == 0) {  // bins coarser than the core: use the first bin
      core_hi = 1.0 / bins;
      core_count = acc.count[0];
    }
    const double central_density = core_count / std::max(1.0, acc.samples) /
                                   (std::numbers::pi * R * R * core_hi * core_hi) / mean_density;
    out.phase = classify_phase(out.Vavg, out.polarization, out.speed, central_density);

    const double range = control.histogram_range;
    const double width = 2 * range / control.histogram_bins;
    for (auto [hist, counts, outside] :
         {std::tuple{&out.hist_vr, &acc.hist_vr, acc.hist_outside_vr},
          std::tuple{&out.hist_vtheta, &acc.hist_vtheta, acc.hist_outside_vtheta}}) {
      hist->lo = -range;
      hist->hi = range;
      const double total = std::max(1.0, acc.hist_total);
      for (double c : *counts) hist->density.push_back(c / total / width);
      hist->outside = outside / total;
    }
    out.msd = msd();
    out.final_state = simulation.state();
    return out;
  }

  std::vector<std::uint8_t> checkpoint() const {
    BinaryWriter out;
    out.u64(kRunMagic);
    out.u32(kRunVersion);
    out.i64(steps_per_sample);
    out.f64(simulation.dt());
    write_particles(out, simulation.state());
    out.u32(static_cast<std::uint32_t>(stage));
    out.u64(series.size());
    for (const Sample& s : series)
      for (double x : {s.t, s.V, s.vr, s.vtheta, s.speed, s.polarization}) out.f64(x);
    out.u64(measure_from);
    out.u32(converged ? 1 : 0);
    out.f64(steady_time);
    out.f64(measure_start);
    Accumulators copy = acc;
    for (std::vector<double>* array : copy.arrays()) out.f64s(*array);
    for (double x : {acc.hist_outside_vr, acc.hist_outside_vtheta, acc.hist_total, acc.samples})
      out.f64(x);
    out.u64(acc.frames.size());
    for (const auto& frame : acc.frames) out.vec2s(frame);
    return out.bytes();
  }

  void restore(BinaryReader& in) {
    stage = static_cast<Stage>(in.u32());
    if (stage > Stage::done) throw StateFileError("run checkpoint: bad stage");
    series.resize(in.u64());
    for (Sample& s : series)
      for (double* x : {&s.t, &s.V, &s.vr, &s.vtheta, &s.speed, &s.polarization}) *x = in.f64();
    measure_from = in.u64();
    converged = in.u32() != 0;
    steady_time = in.f64();
    measure_start = in.f64();
    for (std::vector<double>* array : acc.arrays()) *array = in.f64s();
    for (double* x :
         {&acc.hist_outside_vr, &acc.hist_outside_vtheta, &acc.hist_total, &acc.samples})
      *x = in.f64();
    acc.frames.resize(in.u64());
    for (auto& frame : acc.frames) frame = in.vec2s();
    if (!in.at_end()) throw StateFileError("run checkpoint has trailing bytes");
  }
};

RunProtocol::RunProtocol(const SimulationParams& params, const RunControl& control,
                         ParticleState initial, int threads) {
  initial.time = 0;
  initial.step = 0;
  impl_ = std::make_unique<Impl>(params, control, std::move(initial), threads);
}

RunProtocol::RunProtocol(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RunProtocol::~RunProtocol() = default;
RunProtocol::RunProtocol(RunProtocol&&) noexcept = default;
RunProtocol& RunProtocol::operator=(RunProtocol&&) noexcept = default;

bool RunProtocol::advance(int samples) {
  return impl_->advance(samples);
}
bool RunProtocol::finished() const {
  return impl_->stage == Stage::done;
}
RunPosition RunProtocol::position() const {
  const RunProgress p = progress();
  return {p.fraction, p.time};
}

RunProgress RunProtocol::progress() const {
  return impl_->progress();
}
RunResult RunProtocol::result() const {
  return impl_->result();
}
ParticleState RunProtocol::state() const {
  return impl_->simulation.state();
}
std::vector<std::uint8_t> RunProtocol::checkpoint() const {
  return impl_->checkpoint();
}
int RunProtocol::threads() const {
  return impl_->simulation.threads();
}

void RunProtocol::set_threads(int threads) {
  impl_->simulation.set_threads(threads);
}

RunProtocol RunProtocol::resume(const SimulationParams& params, const RunControl& control,
                                const std::vector<std::uint8_t>& bytes, int threads) {
  BinaryReader in(bytes);
  if (bytes.size() < 12 || in.u64() != kRunMagic)
    throw StateFileError("not a sweep run checkpoint (bad magic)");
  const std::uint32_t version = in.u32();
  if (version < 1 || version > kRunVersion)
    throw StateFileError("run checkpoint version " + std::to_string(version) +
                         " is not supported (this build reads 1 to " + std::to_string(kRunVersion) +
                         ")");
  const long steps_per_sample = in.i64();
  const double dt = in.f64();
  ParticleState state = read_particles(in, version >= 2);
  auto impl = std::make_unique<Impl>(params, control, std::move(state), threads);
  if (impl->steps_per_sample != steps_per_sample || impl->simulation.dt() != dt)
    throw StateFileError("run checkpoint was written with another dt or sample interval");
  impl->restore(in);
  return RunProtocol(std::move(impl));
}

}  // namespace sweep::engine
