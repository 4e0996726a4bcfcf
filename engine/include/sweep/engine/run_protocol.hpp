#pragma once
// One run from a given state: wait for a steady state, then measure (docs/model.md
// "Observables"). Resumable: its whole progress fits in a checkpoint.

#include <cstdint>
#include <memory>
#include <vector>

#include "sweep/engine/observables.hpp"
#include "sweep/engine/parameters.hpp"
#include "sweep/engine/particle_state.hpp"
#include "sweep/engine/resumable_run.hpp"

namespace sweep::engine {

/// Steady state: after min_time, consecutive windows of V and of the mean speed whose means
/// agree within z combined standard errors (or abs_tol, in units of U) for both series.
struct SteadyStateRule {
  double min_time = 20.0;   ///< [s] simulated before the first test
  double window = 20.0;     ///< [s] length of each of the two windows compared
  double z = 2.0;           ///< allowed difference in combined standard errors
  double abs_tol = 0.01;    ///< allowed difference in any case [U]
  double max_time = 500.0;  ///< [s] cap: measure anyway after this, converged = false
};

/// The rule's test on a series of samples (min_time is the caller's): the last
/// 2 x `per_window` samples, split in two windows, have means of V and of the speed that
/// agree within max(abs_tol, z x the combined block-mean standard errors). False with
/// fewer than 4 samples per window or fewer than 2 windows of samples.
bool steady_state_met(const std::vector<Sample>& series, std::size_t per_window,
                      const SteadyStateRule& rule);

struct RunControl {
  double sample_interval = 0.5;  ///< [s] between samples of V, profiles, histograms, MSD
  bool wait_for_steady = true;   ///< apply the steady-state rule before measuring
  SteadyStateRule steady;
  double equilibration_time = 0.0;  ///< [s] fixed equilibration when wait_for_steady is false
  double measurement_time = 50.0;   ///< [s] window over which results are averaged
  int profile_bins = 20;            ///< radial bins over r/R in [0, 1]
  int histogram_bins = 40;          ///< bins of the v_r and v_theta histograms
  double histogram_range = 3.0;     ///< histograms span [-range, range] in units of U
  int msd_frames = 256;             ///< positions kept for the MSD (evenly in the window)
  /// [s] between frames (particle states) kept for export, 0 for none. The protocol itself
  /// ignores it: whoever drives the run takes the frames (the orchestrator stores them).
  double frame_interval = 0.0;
};

struct RunResult {
  double Vavg = 0, Vavg_err = 0;  ///< time mean of V and its standard error
  double G = 0;                   ///< Binder cumulant of V over the window
  double speed = 0;               ///< mean speed / U
  double vtheta = 0;              ///< mean <v_theta> / U
  double polarization = 0;        ///< mean |<v>| / U
  int rotation_sense = 0;         ///< sign of the mean <v_theta>
  Phase phase = Phase::thermal_like;
  bool converged = false;   ///< steady-state rule met before the cap
  double steady_time = -1;  ///< [s] simulated time at which it was met (-1: never)
  double measure_start = 0, measure_end = 0;  ///< [s] measurement window
  std::int64_t steps = 0;
  std::vector<Sample> series;  ///< every sample, equilibration and measurement
  RadialProfile profile;
  Histogram hist_vr, hist_vtheta;
  MsdCurve msd;
  ParticleState final_state;
};

struct RunProgress {
  bool measuring = false;
  double time = 0;      ///< simulated [s]
  double fraction = 0;  ///< rough fraction of the run done, for ETA
  std::int64_t steps = 0;
};

class RunProtocol final : public ResumableRun {
 public:
  /// Validates control; `params` must have passed validate() or come from a state file.
  RunProtocol(const SimulationParams& params, const RunControl& control, ParticleState initial,
              int threads = 1);
  ~RunProtocol() override;
  RunProtocol(RunProtocol&&) noexcept;
  RunProtocol& operator=(RunProtocol&&) noexcept;

  /// Advances by up to `samples` sample intervals; returns true once the run is finished.
  bool advance(int samples = 1) override;
  bool finished() const override;
  RunProgress progress() const;
  RunPosition position() const override;
  /// Results of a finished run.
  RunResult result() const;
  ParticleState state() const override;
  /// The whole progress (particles, samples, accumulators) as a versioned blob.
  std::vector<std::uint8_t> checkpoint() const override;
  /// Continues a run from checkpoint(); bit-identical to never having stopped.
  static RunProtocol resume(const SimulationParams& params, const RunControl& control,
                            const std::vector<std::uint8_t>& checkpoint, int threads = 1);
  /// Set the number of threads of the underlying simulation.
  void set_threads(int threads) override;
  /// Threads the simulation uses: the ones asked for, at most one per 1000 particles.
  int threads() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  explicit RunProtocol(std::unique_ptr<Impl> impl);
};

/// Validates a RunControl; throws ParameterError naming the field.
void validate(const RunControl& control);

}  // namespace sweep::engine
