#pragma once
// Passive slurries (docs/model.md "Passive slurry", thesis ch. 2 and 4): the crowd force law
// with no thrust and gravity, Cv the fluid coupling. Two scenarios, each with its own
// geometry, observables and resumable run:
//   drum         a drum of rotating wall particles, partly filled (fig. 4.1, 4.2);
//   incline_dam  a dense slurry released down a 35 degree incline onto a dam (fig. 4.3-4.6).
// SI units throughout; the drum's centre is the origin, rotation counter-clockwise.

#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "sweep/engine/parameters.hpp"
#include "sweep/engine/particle_state.hpp"
#include "sweep/engine/resumable_run.hpp"

namespace sweep::engine {

/// Grain defaults (our choice, documented in docs/model.md, "Passive slurry"): 5 mm grains of
/// density 2500 kg/m^3 counted as spheres (m = 1.636e-4 kg), kn = 1000 N/m (a 0.1 m deep bed
/// compresses a contact by < 1% of d), beta = alpha = 0, Cv = 0.02 Pa s (20 mPa s),
/// eta = 1, h = 5 d, g = (0, -9.81) m/s^2.
ModelParams slurry_model();

/// The default centre spacing of a slurry's wall particles: d, a ring (or line) of touching
/// particles, the plain reading of the thesis' "fixed particles with the same diameter as
/// the particles" (docs/model.md "Walls of a slurry"). Crowds keep d/2. With frictionless
/// grains the wall's bumps are the bed's only grip: spacing d/2 lets Liao's drum slip
/// where spacing d makes it roll. No grain passes between two touching wall particles: it
/// would have to overlap each by d/2, against kn d/2 per contact.
inline double slurry_wall_spacing(const ModelParams& model) {
  return model.d;
}

// ---------------------------------------------------------------------------------------
// Rotating drum

struct DrumParams {
  double D = 0.2;           ///< inner diameter (free disk for the grains' bodies) [m]
  double fill = 0.5;        ///< fraction of the drum's area the settled bed fills [-]
  double packing = 0.82;    ///< area fraction of the bed, to turn fill into a grain count [-]
  int N = 0;                ///< grains; 0 = round(fill * packing * D^2 / d^2)
  double rpm = 0;           ///< drum speed [rev/min]; give rpm or Fr, not both
  double Fr = 0;            ///< Froude number omega^2 (D/2) / |g|
  double wall_spacing = 0;  ///< wall particle spacing [m]; 0 = slurry_wall_spacing(), d
  std::uint64_t seed = 1;   ///< seed of the initial placement

  /// Angular velocity [rad/s] (counter-clockwise) from rpm or Fr.
  double omega(const ModelParams& model) const;
  int grain_count(const ModelParams& model) const;
};

/// Throws ParameterError naming the field (e.g. "fill = 1.2: must be in (0, 0.9]").
void validate(const DrumParams& drum, const ModelParams& model);

/// Grains settled at rest in the lower part of the drum, the wall ring on radius D/2 + d/2
/// moving with v = omega z x r. The grains start without overlap on a jittered triangular
/// lattice at the bed's packing below the fill line, then settle under g with the walls at
/// rest (damped: all velocities zeroed whenever the grains' power F.v turns negative, for
/// 0.4 s), so that the run does not start with the bed ringing on undamped contacts; the
/// overlaps left are the static ones that carry the bed's weight (< 5% d at kn = 1000 N/m;
/// D = 0.2 m half full settles to fill 0.484 at packing 0.847). Run it with ModelParams
/// whose wall_omega = drum.omega(model) (SlurryRun does so).
ParticleState drum_state(const ModelParams& model, const DrumParams& drum);

enum class DrumRegime { slipping, rolling, cataracting, centrifuging };
std::string regime_name(DrumRegime regime);  ///< "slipping", "rolling", ...

/// Instantaneous (or time-averaged) indicators of the drum's regime. The criteria that
/// turn them into a regime are in DrumRegimeThresholds and docs/model.md.
struct DrumMetrics {
  double wall_follow = 0;    ///< grains within 2 d of the wall: mean v_theta / (omega R)
  double airborne = 0;       ///< fraction of grains with no centre within 1.2 d (free flight)
  double coverage = 0;       ///< fraction of 36 angular sectors of the wall layer holding grains
  double bed_angle = 0;      ///< angle of the bed's centroid from straight down [rad], + with omega
  double surface_speed = 0;  ///< mean speed of the free-surface layer / (omega R)
};

struct DrumRegimeThresholds {
  double centrifuging_coverage = 0.9;  ///< coverage at or above, and wall_follow >= 0.9
  double cataracting_airborne = 0.03;  ///< airborne fraction at or above
  double slipping_follow = 0.5;        ///< wall_follow below: the bed slides on the wall
};

/// centrifuging > cataracting > slipping > rolling, tested in that order.
DrumRegime classify_drum(const DrumMetrics& metrics, const DrumRegimeThresholds& t = {});

/// Metrics of one state of a drum of inner radius R turning at omega.
DrumMetrics measure_drum(const ParticleState& state, const ModelParams& model, double R,
                         double omega);

/// Mean velocity along the free surface vs depth below it, through the middle of the bed
/// (the strip within R/4 of the bed's mid-line), time-averaged over samples.
struct DepthProfile {
  std::vector<double> depth;     ///< bin centres, depth below the free surface [m]
  std::vector<double> velocity;  ///< mean velocity along the surface, downhill + [m/s]
  std::vector<double> count;     ///< grains per sample in the bin
  /// V_s: mean velocity along the surface of the top grain layer (centres less than d below
  /// the free surface, in the strip) [m/s], and its standard error over the blocks.
  double surface_velocity = 0, surface_velocity_err = 0;
  /// delta: depth where the mean-velocity profile first crosses 0 below V_s [m] (0: it does
  /// not), and its standard error over the blocks in which it crosses (0 with fewer than 2).
  double fluidized_depth = 0, fluidized_depth_err = 0;
  int blocks = 0;        ///< blocks of consecutive samples the window was split into
  int delta_blocks = 0;  ///< of them, those whose profile crosses 0
};

/// The bed's free surface, found from the bed's geometry alone: the direction from the
/// bed's centroid to the drum's centre is normal to it (exact for a flat surface), and its
/// level is the top of the highest grain in contact with others in the strip within R/4
/// of the mid-line (the line through the centre along the normal).
struct BedSurface {
  Vec2 normal = Vec2(0, 1);     ///< unit normal out of the bed
  Vec2 downhill = Vec2(-1, 0);  ///< unit tangent, against the drum's motion: sign(omega) z x n
  double top = 0;               ///< level of the free surface, as r . normal [m]
  bool found = false;           ///< false: no grains in contact in the strip
};
BedSurface find_bed_surface(const ParticleState& state, const ModelParams& model, double R,
                            double omega);

/// The sums behind a DepthProfile, one sample at a time (SlurryRun keeps them in its
/// checkpoint), per block of consecutive samples (block-major: block k's bins are
/// [k bins, (k + 1) bins)). Bins of equal width over depths [0, R].
struct DepthProfileSums {
  int bins = 0, blocks = 0;
  std::vector<double> count;     ///< grains per bin, summed over samples
  std::vector<double> velocity;  ///< their velocity along the surface (downhill +), summed
  std::vector<double> layer_count, layer_velocity;  ///< per block: the top grain layer's
  std::vector<double> samples;                      ///< per block
};
/// Adds one sample to block `block` of `blocks` (all the same for a run).
void accumulate_depth_profile(DepthProfileSums& sums, const ParticleState& state,
                              const ModelParams& model, double R, double omega, int bins,
                              int block = 0, int blocks = 1);
/// The profile of all blocks together; V_s and delta from it, their errors from the spread
/// of the blocks' own values (standard error of the mean). delta is found by linear
/// interpolation between the centres of the first bins on either side of the sign change.
DepthProfile depth_profile(const DepthProfileSums& sums, double R);

// ---------------------------------------------------------------------------------------
// Incline with a dam

struct InclineDamParams {
  double angle_deg = 35;        ///< incline angle [deg]; gravity is tilted, the bed lies on y = 0
  double flow_height = 0.05;    ///< h: height of the released slurry layer [m]
  double release_length = 1.0;  ///< length of the released layer along the incline [m]
  double run_length = 1.0;      ///< distance from the layer's front to the dam [m]
  double H_over_h = 1.0;        ///< dam height over h [-]
  double runout_length = 0.5;   ///< floor beyond the dam, closed by an end wall [m]
  double wall_spacing = 0;      ///< [m]; 0 = slurry_wall_spacing(), d
  std::uint64_t seed = 1;
  /// A steady feed instead of one surge: > 0, the length [m] of an inlet at the upstream end
  /// that is topped up to the layer's height h with grains at rest after every sample, while
  /// grains that have passed the dam leave; 0, the layer is released once (a dam break).
  double feed_length = 0;

  double dam_height() const { return H_over_h * flow_height; }
  /// Position of the dam along the incline [m] (the layer starts at x = 0).
  double dam_position() const { return release_length + run_length; }
  /// The gauge of the incoming flow: midway between the released layer's front and the
  /// dam, far enough from both that neither the release nor the dam's backwater shows.
  double gauge_position() const { return release_length + 0.5 * run_length; }
  /// Position of the end wall that closes the runout [m].
  double end_position() const { return dam_position() + runout_length; }
};

void validate(const InclineDamParams& dam, const ModelParams& model);

/// The released layer at rest on a floor of wall particles along y = 0, closed upstream;
/// the dam a column of wall particles at dam_position(); a runout floor and end wall
/// beyond; the back wall, end wall and a roof close the box (nothing can leave). Wall particle
/// centres lie d/2 outside the free region (floor at y = -d/2, dam at x = dam_position() + d/2 up
/// to y = H - d/2), so bodies meet the floor at y = 0 and the dam's face and top at dam_position()
/// and H. The layer (triangular lattice, spacing 1.02 d) settles under the normal part of g behind
/// a gate at its front, which is then removed (a dam break). Gravity comes from
/// set_incline_gravity() (SlurryRun does so).
ParticleState incline_dam_state(const ModelParams& model, const InclineDamParams& dam);

/// The steady feed (dam.feed_length > 0), applied after a sample: grains beyond the dam's
/// column (x > dam_position() + 2 d) leave, and every empty site of the initial layer's
/// lattice over the inlet [0, feed_length) below h (no centre within d) gets a grain at rest.
/// Returns whether the particles changed (their springs follow their new indices).
bool feed_and_drain(ParticleState& state, const ModelParams& model, const InclineDamParams& dam);

/// g rotated into the incline's frame: (|g| sin angle, -|g| cos angle).
void set_incline_gravity(ModelParams& model, double angle_deg, double g = 9.81);

/// Free surface along the incline, time-averaged: height of the top of the flow per bin of
/// x (grains within h of the surface define it), with the incoming flow measured at a gauge
/// upstream of the dam.
struct FreeSurfaceProfile {
  std::vector<double> x;             ///< bin centres along the incline [m]
  std::vector<double> height;        ///< mean free-surface height [m] (0 where no grains)
  double incoming_height = 0;        ///< h_in at the gauge [m]
  double incoming_speed = 0;         ///< depth-averaged speed at the gauge [m/s]
  double froude = 0;                 ///< u / sqrt(|g| cos angle h_in) at the gauge
  std::vector<double> nfs;           ///< height / incoming_height
  std::vector<double> L_star;        ///< (x - x_gauge) / (dam_position - x_gauge)
  std::vector<double> speed;         ///< mean velocity along the incline of the bin's grains [m/s]
  std::vector<double> local_froude;  ///< speed / sqrt(|g| cos angle height) per bin
  bool dead_zone =
      false;  ///< grains below the crest at rest on average (mean v < 0.05 u) at the dam
  double dead_zone_length = 0;  ///< its extent upstream of the dam [m]
};

/// The flow at the gauge at one instant: grains within 5 d of gauge_position().
struct GaugeReading {
  bool flowing = false;  ///< grains in contact with others there
  double height = 0;     ///< free-surface height [m]
  double speed = 0;      ///< mean velocity along the incline [m/s]
  double froude = 0;     ///< speed / sqrt(|g| cos angle height), |g| cos angle = -gy
};
GaugeReading read_gauge(const ParticleState& state, const ModelParams& model,
                        const InclineDamParams& dam);
/// Free-surface height of the grains with x in [x0, x1): the mean, over columns of width
/// d, of the top of the highest grain in contact with others (0 for an empty column).
double surface_height(const ParticleState& state, const ModelParams& model, double x0, double x1);
/// Position of the flow front: the largest x of a grain in contact with others [m].
double flow_front(const ParticleState& state, const ModelParams& model);

/// The sums behind a FreeSurfaceProfile, one sample at a time (kept in checkpoints).
/// Bins of equal width over [0, end_position()].
struct FreeSurfaceSums {
  std::vector<double> height;      ///< per bin: free-surface height summed over samples with grains
  std::vector<double> filled;      ///< per bin: samples with grains
  std::vector<double> low_grains;  ///< per bin: touching grains below the dam's crest (y < H)
  std::vector<double> low_velocity;  ///< per bin: their velocity along the incline, summed
  std::vector<double> moving;        ///< per bin: touching grains, summed over samples
  std::vector<double> velocity;      ///< per bin: their velocity along the incline, summed
  double gauge_height = 0, gauge_speed = 0, gauge_samples = 0;  ///< sums while flowing
  double samples = 0;
};
void accumulate_free_surface(FreeSurfaceSums& sums, const ParticleState& state,
                             const ModelParams& model, const InclineDamParams& dam, int bins);
/// Time means. A bin upstream of the dam is dead when the grains below the dam's crest
/// have a mean velocity under 0.05 u (u: incoming speed): the time mean, because with
/// undamped contacts the grains of a deposit keep jiggling at a few % of u. The dead zone
/// is the run of dead bins that ends at the dam.
FreeSurfaceProfile free_surface_profile(const FreeSurfaceSums& sums, const ModelParams& model,
                                        const InclineDamParams& dam);

// ---------------------------------------------------------------------------------------
// A slurry run: equilibrate, then sample over a measurement window.

using SlurryScenario = std::variant<DrumParams, InclineDamParams>;
std::string scenario_name(const SlurryScenario& scenario);  ///< "drum" or "incline_dam"

/// What a run of `scenario` starts from, as SlurryRun sets it up (and a cost estimate
/// times): the force law as the scenario runs it (the drum's walls turning, the incline's
/// g tilted, of the model's magnitude or 9.81), the scenario's initial state for that law,
/// and the cell-list skin, one grain diameter (bins then rebuild every d/2 of travel,
/// instead of the crowd default 0.1 m = 20 d that would sweep ~8x the candidates).
ModelParams scenario_model(const ModelParams& model, const SlurryScenario& scenario);
ParticleState scenario_state(const ModelParams& scenario_model, const SlurryScenario& scenario);
inline double scenario_skin(const ModelParams& model) {
  return model.d;
}

/// A drum's steady state (docs/model.md "Drum: steady state and windows"): from min_turns
/// on, the last two windows of window_turns each have means of wall_follow and of
/// bed_angle [rad] that agree within max(abs_tol, z x their combined block-mean standard
/// errors), as the crowd's rule does for V and the speed; by max_turns it is measured
/// anyway (converged = false).
struct DrumSteadyRule {
  double min_turns = 0.5;
  double window_turns = 0.25;
  double z = 2;
  double abs_tol = 0.02;
  double max_turns = 4;
};

struct SlurryControl {
  double dt = 0;  ///< [s]; 0 = contact_time / dt_per_contact
  double dt_per_contact = 20;
  double equilibration_time = 20;  ///< [s] dam: from the release to the window
  double measurement_time = 20;    ///< [s] dam
  double sample_interval = 0.05;   ///< [s] dam
  int depth_bins = 30;             ///< drum: bins of the depth profile over [0, R]
  int surface_bins = 60;           ///< dam: bins along the incline
  double frame_interval = 0;       ///< [s] between frames kept for export (0: none; as RunControl)
  // A drum's windows are in turns of the drum, 2 pi / omega, whatever its speed.
  bool steady_state = true;  ///< drum: wait for `steady` (false: measure from min_turns on)
  DrumSteadyRule steady;
  double measurement_turns = 1;  ///< drum: the window, at least one full turn
  int samples_per_turn = 200;    ///< drum
  int delta_blocks = 10;         ///< drum: blocks of the window for the errors of V_s, delta
  /// Steps between refreshes of v_c, the fluid's velocity (docs/model.md "Two clocks"):
  /// 1, the exact engine, by default; > 1 only without the grain contact law, and for at
  /// most kMaxHoldOverRelaxation of the fluid's relaxation time m/(Cv d).
  int crowd_interval = 1;
};

/// The longest hold of v_c a slurry run takes, over the fluid's relaxation time m/(Cv d)
/// (docs/slurry-results.md "Slurries on the second clock").
inline constexpr double kMaxHoldOverRelaxation = 0.1;
void validate(const SlurryControl& control, const ModelParams& model);

/// Seconds between samples: the dam's sample_interval, a drum's turn / samples_per_turn
/// (rounded to whole steps by the run).
double sample_interval(const SlurryControl& control, const SlurryScenario& scenario,
                       const ModelParams& model);
/// Simulated time a run takes [s]: expected (a drum steady at its first test) and at most.
double expected_sim_time(const SlurryControl& control, const SlurryScenario& scenario,
                         const ModelParams& model);
double max_sim_time(const SlurryControl& control, const SlurryScenario& scenario,
                    const ModelParams& model);

struct SlurrySample {
  double t = 0;
  DrumMetrics drum;           ///< drum runs
  double front = 0;           ///< dam runs: position of the flow front [m]
  double froude = 0;          ///< dam runs: incoming Froude number at the gauge
  double kinetic_energy = 0;  ///< [J]
};

struct SlurryResult {
  std::string scenario;  ///< scenario_name()
  double omega = 0;      ///< drum [rad/s]
  double Fr = 0;         ///< drum: omega^2 R / g; dam: incoming Froude number
  int grains = 0;
  DrumMetrics drum_metrics;  ///< drum: time means over the window
  DrumRegime regime = DrumRegime::rolling;
  DepthProfile depth;                         ///< drum
  FreeSurfaceProfile surface;                 ///< dam
  bool converged = false;                     ///< drum: steady-state rule met (dam: true)
  double steady_time = -1;                    ///< drum: [s] when it was met (-1: never)
  double measure_start = 0, measure_end = 0;  ///< [s] the window
  std::vector<SlurrySample> series;
  std::int64_t steps = 0;
  ParticleState final_state;
};

class SlurryRun final : public ResumableRun {
 public:
  /// Builds the scenario's initial state (drum_state / incline_dam_state) unless
  /// `initial` has particles, and sets wall_omega / gravity as the scenario needs.
  SlurryRun(const ModelParams& model, const SlurryScenario& scenario, const SlurryControl& control,
            ParticleState initial = {}, int threads = 1);
  ~SlurryRun() override;
  SlurryRun(SlurryRun&&) noexcept;
  SlurryRun& operator=(SlurryRun&&) noexcept;

  /// Advances by up to `samples` sample intervals; true once the run is finished.
  bool advance(int samples = 1) override;
  bool finished() const override;
  double time() const;
  double fraction_done() const;
  RunPosition position() const override;
  SlurryResult result() const;
  ParticleState state() const override;
  std::vector<std::uint8_t> checkpoint() const override;
  static SlurryRun resume(const ModelParams& model, const SlurryScenario& scenario,
                          const SlurryControl& control, const std::vector<std::uint8_t>& blob,
                          int threads = 1);
  void set_threads(int threads) override;
  /// Threads the simulation uses: the ones asked for, at most one per 1000 particles.
  int threads() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  explicit SlurryRun(std::unique_ptr<Impl> impl);
};

}  // namespace sweep::engine
