// The `units` table: per table or view and column, the unit and what the column holds, for
// readers of the database (python/sweep_results, docs/database.md). Parameters take their
// units from the parameter tables (parameter_table.cpp); the results, series and views from
// the list below. Units as the parameter table writes them ("m", "s", "Pa s", "m/s^2");
// besides SI: "U" a velocity in units of U = sqrt(beta R), "1/U" a probability density over
// such velocities, "d" a length in particle diameters, "R" a length in arena radii, "omega
// R" a velocity in units of the drum's wall speed; a count names what it counts ("agents",
// "steps"); "" a dimensionless number or no quantity at all (ids, labels, flags, text).

#include "store_units.hpp"

#include <map>
#include <utility>

#include "sweep/orchestrator/config/parameter_table.hpp"
#include "sweep/orchestrator/store/sqlite_connection.hpp"

namespace sweep::orchestrator::store_detail {
namespace {

// nullptr as the unit: the parameter table's.
struct Declared {
  const char* table;  ///< "*": a column of this name in any table or view
  const char* column;
  const char* unit;
  const char* description;
};

constexpr const char* kParameter = nullptr;

// clang-format off
constexpr Declared kDeclared[] = {
  // Identities, labels and bookkeeping, wherever they appear.
  {"*", "run_id", "", "run id: FNV-1a hash of everything that determines the run (16 hex digits)"},
  {"*", "study", "", "study name"},
  {"*", "parent_run_id", "", "run whose final state this run starts from (NULL: fresh start)"},
  {"*", "base_run_id", "", "run whose final state the impulse probe kicks"},
  {"*", "status", "", "pending, running, done, failed or blocked"},
  {"*", "start", "", "fresh, parent or impulse"},
  {"*", "direction", "", "branch direction: forward (Cv up) or backward (Cv down)"},
  {"*", "branch", "", "branch of the run graph"},
  {"*", "position", "", "order along the branch (coarse points first)"},
  {"*", "phase", "", "phase label (thermal_like, rotary, ...)"},
  {"*", "converged", "", "1: the steady-state rule was met before its cap"},
  {"*", "rotation_sense", "", "sign of the mean v_theta (+1 counter-clockwise)"},
  {"*", "sample", "", "sample index (equilibration included)"},
  {"*", "bin", "", "bin index"},
  {"*", "point", "", "point index"},
  {"*", "frame", "", "frame index k (the sample nearest k x frame_interval)"},
  {"*", "format_version", "", "version of the blob's particle encoding (docs/database.md)"},
  {"*", "scenario", "", "slurry scenario: drum or incline_dam"},
  {"*", "regime", "", "drum regime: slipping, rolling, cataracting or centrifuging"},
  {"*", "mode", "", "impulse mode: dispersed, stripe, centre or offcentre"},
  {"*", "search", "", "impulse search (one bisection of the fraction)"},
  {"*", "created", "", "time written (UTC, ISO 8601)"},
  {"*", "updated", "", "time last written (UTC, ISO 8601)"},
  // Parameters (units from the parameter table) as runs and views name them.
  {"*", "d", kParameter, "particle diameter"},
  {"*", "m", kParameter, "particle mass"},
  {"*", "kn", kParameter, "normal contact stiffness"},
  {"*", "alpha", kParameter, "contact damping rate"},
  {"*", "beta", kParameter, "thrust (self-propulsion) per unit mass"},
  {"*", "Cv", kParameter, "coordination: drag toward the neighbours' mean velocity"},
  {"*", "eta", kParameter, "noise strength"},
  {"*", "h", kParameter, "width of the Gaussian weight of the neighbours"},
  {"*", "R", kParameter, "arena radius (a drum's: D/2)"},
  {"*", "R_over_d", "d", "arena radius in particle diameters"},
  {"*", "N", kParameter, "number of agents (slurry runs: grains)"},
  {"*", "density", kParameter, "number density of agents in the arena"},
  {"*", "dt", kParameter, "time step"},
  {"*", "seed", kParameter, "seed of the initial state's random draws"},
  {"*", "crowd_interval", kParameter, "steps between refreshes of the crowd velocity v_c"},
  // runs
  {"runs", "config_json", "", "canonical run config (JSON), the run id's hash input"},
  {"runs", "engine_version", "", "engine version the run id names"},
  {"runs", "est_particle_steps", "particle steps", "estimated cost: particles x steps"},
  {"runs", "started", "", "time first started (UTC, ISO 8601)"},
  {"runs", "finished", "", "time finished (UTC, ISO 8601)"},
  {"runs", "wall_s", "s", "wall-clock time the run took"},
  {"runs", "threads", "threads", "most engine threads the run used"},
  {"runs", "steps", "steps", "time steps done"},
  {"runs", "sim_time_s", "s", "simulated time at the end of the run"},
  {"runs", "steady_time_s", "s", "simulated time at which the steady-state rule was met"},
  {"runs", "error", "", "why the run failed or was blocked"},
  // results and samples: crowd runs
  {"*", "Vavg", "U", "time mean of the order parameter V over the measurement window"},
  {"*", "Vavg_err", "U", "standard error of Vavg (block averages)"},
  {"*", "G", "", "Binder cumulant of V: 1 - <V^4> / (3 <V^2>^2)"},
  {"*", "speed", "U", "mean agent speed <|v|>"},
  {"*", "vtheta", "U", "mean azimuthal velocity <v_theta> (> 0: counter-clockwise)"},
  {"*", "vr", "U", "mean radial velocity <v_r>"},
  {"*", "polarization", "U", "modulus of the Cartesian mean velocity |<v>|"},
  {"*", "V", "U", "order parameter |(<v_r>, <v_theta>)| at one sample"},
  {"*", "t_s", "s", "simulated time of the sample"},
  {"results", "steady_time_s", "s", "simulated time at which the steady-state rule was met"},
  {"results", "measure_start_s", "s", "start of the measurement window (simulated time)"},
  {"results", "measure_end_s", "s", "end of the measurement window (simulated time)"},
  {"results", "hist_vr_outside", "", "fraction of v_r samples outside the histogram's range"},
  {"results", "hist_vtheta_outside", "",
   "fraction of v_theta samples outside the histogram's range"},
  {"profiles", "r_over_R", "R", "bin centre: distance from the arena's centre"},
  {"profiles", "density", "", "number density / the arena's mean density"},
  {"profiles", "panic", "", "panic factor m beta / (m beta + Cv d |v_c|)"},
  {"histograms", "component", "", "velocity component: vr or vtheta"},
  {"histograms", "centre", "U", "bin centre"},
  {"histograms", "density", "1/U", "probability density of the component"},
  {"msd", "lag_s", "s", "time lag"},
  {"msd", "msd_m2", "m^2", "mean square displacement of the agents"},
  // blobs
  {"final_states", "n_agents", "agents", "moving particles (slurry runs: grains), stored first"},
  {"final_states", "n_walls", "wall particles", "wall particles, stored after the agents"},
  {"final_states", "sim_time_s", "s", "simulated time of the state"},
  {"final_states", "state", "", "sealed particle state (blob; docs/database.md)"},
  {"checkpoints", "written", "", "time written (UTC, ISO 8601)"},
  {"checkpoints", "sim_time_s", "s", "simulated time of the checkpoint"},
  {"checkpoints", "wall_s", "s", "wall-clock time the run had taken"},
  {"checkpoints", "blob", "", "sealed run checkpoint (blob; docs/database.md)"},
  {"frames", "sim_time_s", "s", "simulated time of the frame"},
  {"frames", "state", "", "particle state (blob, unsealed; docs/database.md)"},
  // the build of a run
  {"run_provenance", "sweep_version", "", "sweep and engine version"},
  {"run_provenance", "git_revision", "", "git revision at build time"},
  {"run_provenance", "git_dirty", "", "1: tracked files differed from the revision; NULL: unknown"},
  {"run_provenance", "compiler", "", "compiler and version"},
  {"run_provenance", "flags", "", "compile flags"},
  {"run_provenance", "kernel", "", "crowd kernel clone (x86-64-v4, x86-64-v3, x86-64)"},
  {"run_provenance", "host", "", "host name"},
  {"run_provenance", "cpu", "", "CPU model name"},
  // impulse probes
  {"*", "r0_over_R", "R", "stripe mode: radius of the kicked annulus"},
  {"*", "x0_over_R", "R", "offcentre mode: x of the kicked pocket"},
  {"*", "y0_over_R", "R", "offcentre mode: y of the kicked pocket"},
  {"*", "u", "U", "kick speed"},
  {"probes", "fraction", "", "fraction of the agents kicked"},
  {"probes", "ordered", "", "1: the base state was ordered"},
  {"probes", "transitioned", "", "1: the kick changed the phase"},
  // slurry runs
  {"*", "D", "m", "drum diameter"},
  // SQLite's name for the view's r.d beside s.D (column names are case-insensitive).
  {"drum_regimes", "d:1", "m", "particle diameter (runs.d)"},
  // drum measurement (drum_measures) and its summary over seeds (drum_depth_summary)
  {"drum_measures", "V_s_err", "m/s", "standard error of V_s over blocks of the window"},
  {"drum_measures", "fluidized_depth_err", "m", "standard error of delta over blocks of the window"},
  {"drum_measures", "blocks", "blocks", "blocks of the window for the errors"},
  {"drum_measures", "delta_blocks", "blocks", "blocks with a zero crossing of the depth profile"},
  {"drum_measures", "steady_time_s", "s", "time the bed met the drum's steady-state test"},
  {"drum_measures", "measure_start_s", "s", "start of the measured window"},
  {"drum_measures", "measure_end_s", "s", "end of the measured window"},
  {"*", "turns_measured", "turns", "drum turns in the measured window"},
  {"*", "wall_spacing", "m", "largest centre spacing of wall particles"},
  {"*", "friction", "", "Coulomb friction coefficient of grain contacts (NULL: frictionless)"},
  {"*", "restitution", "", "coefficient of restitution of grain contacts (NULL: undamped)"},
  {"drum_depth_summary", "delta", "m", "fluidized depth delta, mean over seeds"},
  {"drum_depth_summary", "delta_spread", "m", "sample standard deviation of delta over seeds"},
  {"drum_depth_summary", "delta_err_mean", "m", "mean of the runs' own errors of delta"},
  {"drum_depth_summary", "delta_thesis", "m", "the thesis' delta for Liao's drum (0.027 m)"},
  {"drum_depth_summary", "V_s_spread", "m/s", "sample standard deviation of V_s over seeds"},
  {"drum_depth_summary", "wall_follow_spread", "omega R", "sample standard deviation of wall_follow over seeds"},
  {"drum_depth_summary", "regimes", "", "the regimes of the seeds' runs"},
  {"drum_depth_summary", "steady_runs", "runs", "runs whose bed met the steady-state test"},
  {"dam_froude", "feed_length", "m", "upstream part of the layer kept topped up to h"},
  {"*", "fill", "", "fraction of the drum filled"},
  {"*", "packing", "", "packing fraction of the initial bed"},
  {"*", "rpm", "rev/min", "drum speed"},
  {"*", "Fr", "", "Froude number (drum: omega^2 R / g; incline: incoming, at the gauge)"},
  {"*", "omega", "rad/s", "drum angular velocity"},
  {"*", "angle_deg", "deg", "incline angle"},
  {"*", "flow_height", "m", "height of the released layer"},
  {"slurry_runs", "release_length", "m", "length of the released layer"},
  {"slurry_runs", "run_length", "m", "incline length from the release to the dam"},
  {"*", "H_over_h", "", "dam height / flow height"},
  {"*", "dam_height", "m", "dam height"},
  {"slurry_runs", "dam_position", "m", "dam position along the incline"},
  {"slurry_runs", "runout_length", "m", "incline length beyond the dam"},
  {"slurry_runs", "wall_spacing", "m", "spacing of the wall particles"},
  {"slurry_runs", "equilibration_time_s", "s", "equilibration time (simulated)"},
  {"slurry_runs", "measurement_time_s", "s", "measurement window (simulated)"},
  {"slurry_runs", "scenario_json", "", "resolved scenario (JSON)"},
  {"*", "grains", "grains", "number of grains"},
  {"slurry_results", "steps", "steps", "time steps done"},
  {"*", "wall_follow", "omega R", "mean v_theta of the grains within 2 d of the wall"},
  {"*", "airborne", "", "fraction of grains in free flight (no neighbour centre within 1.2 d)"},
  {"*", "coverage", "", "fraction of 36 sectors of the wall layer holding grains"},
  {"*", "bed_angle", "rad", "angle of the bed's centroid from straight down (+ with omega)"},
  {"*", "surface_speed", "omega R", "mean speed of the free-surface layer"},
  {"*", "V_s", "m/s", "velocity of the top bin of the depth profile"},
  {"*", "fluidized_depth", "m", "fluidized depth delta (first sign change of the depth profile)"},
  {"*", "incoming_height", "m", "flow height at the upstream gauge"},
  {"*", "incoming_speed", "m/s", "flow speed at the upstream gauge"},
  {"*", "froude", "", "incoming Froude number at the gauge"},
  {"*", "dead_zone", "", "1: a dead zone formed upstream of the dam"},
  {"*", "dead_zone_length", "m", "length of the dead zone"},
  {"depth_profiles", "depth", "m", "bin centre: depth below the free surface"},
  {"depth_profiles", "velocity", "m/s", "mean velocity along the surface (downhill +)"},
  {"depth_profiles", "count", "grains", "grains in the bin per sample"},
  {"free_surface_profiles", "x", "m", "bin centre along the incline"},
  {"free_surface_profiles", "height", "m", "free-surface height (0 where no grains)"},
  {"free_surface_profiles", "nfs", "", "height / incoming height"},
  {"free_surface_profiles", "L_star", "", "(x - x_gauge) / (x_dam - x_gauge)"},
  {"free_surface_profiles", "speed", "m/s", "mean velocity along the incline of the bin's grains"},
  {"free_surface_profiles", "local_froude", "", "speed / sqrt(|g| cos angle height)"},
  {"slurry_samples", "front", "m", "position of the flow front"},
  {"slurry_samples", "kinetic_energy", "J", "kinetic energy of the grains"},
  // views
  {"critical_points", "Cv_crit_forward", "Pa s", "forward branch: midpoint of the critical pair"},
  {"critical_points", "Cv_crit_backward", "Pa s", "backward branch: midpoint of the critical pair"},
  {"critical_points", "Cv_crit_mean", "Pa s", "mean of the two critical points"},
  {"*", "Cv_crit", "Pa s", "midpoint of the critical pair"},
  {"*", "Cv_below", "Pa s", "the critical pair's lower Cv"},
  {"*", "Cv_above", "Pa s", "the critical pair's upper Cv"},
  {"*", "width", "Pa s", "Cv_above - Cv_below"},
  {"*", "V_below", "U", "Vavg at Cv_below"},
  {"*", "V_above", "U", "Vavg at Cv_above"},
  {"*", "err_below", "U", "Vavg_err at Cv_below"},
  {"*", "err_above", "U", "Vavg_err at Cv_above"},
  {"*", "V_before", "U", "Vavg of the critical pair's first run in visit order"},
  {"*", "V_after", "U", "Vavg of the critical pair's second run in visit order"},
  {"*", "err_before", "U", "Vavg_err of the critical pair's first run in visit order"},
  {"*", "err_after", "U", "Vavg_err of the critical pair's second run in visit order"},
  // results columns from the samples (layout 4; also in the hysteresis view) and the views
  // over seeds and rules (store_ensemble_views.cpp)
  {"*", "tau_V_s", "s", "integrated autocorrelation time of V over the window (Sokal's window)"},
  {"*", "window_over_tau", "", "measurement window length / tau_V_s"},
  {"*", "short_window", "", "1: window < 20 tau_V_s, or no Sokal window (G and errors rough)"},
  {"*", "Vavg_err_tau", "U", "standard error of Vavg from its autocorrelation, sqrt(2 tau s^2 / n)"},
  {"*", "G_err", "", "standard error of G from the autocorrelation of its linearisation"},
  {"*", "speed_err", "U", "standard error of the mean speed from its autocorrelation"},
  {"*", "vtheta_err", "U", "standard error of the mean v_theta from its autocorrelation"},
  {"*", "polarization_err", "U", "standard error of the mean polarization from its autocorrelation"},
  {"*", "transition", "", "orders or disorders: the run changed state (NULL: it did not)"},
  {"*", "transition_time_s", "s", "when the 10 s centred mean of V crossed halfway to Vavg"},
  {"hysteresis", "measure_end_s", "s", "end of the measurement window (the run's length)"},
  {"*", "rule", "", "which rule located the point: jump or half_height"},
  {"*", "Cv_crit_err", "Pa s", "error of Cv_crit (jump: half the bracket; half_height: from Vavg_err)"},
  {"*", "plateau", "U", "half_height rule: the branch's largest Vavg"},
  {"*", "plateau_err", "U", "half_height rule: Vavg_err of the plateau's run"},
  {"*", "level", "U", "half_height rule: plateau / 2, the level crossed"},
  {"*", "seeds", "seeds", "seeds with the branch (loop_widths: with both points)"},
  {"*", "seeds_with_point", "seeds", "seeds whose branch has a point by the rule"},
  {"transition_points", "Cv_crit", "Pa s", "the point: jump midpoint, or half-height crossing"},
  {"critical_point_ensembles", "Cv_crit", "Pa s", "mean of Cv_crit over the seeds with a point"},
  {"*", "Cv_crit_sd", "Pa s", "standard deviation of Cv_crit over seeds (n - 1)"},
  {"*", "Cv_crit_se", "Pa s", "standard error of the mean Cv_crit over seeds"},
  {"*", "Cv_crit_min", "Pa s", "smallest Cv_crit over seeds"},
  {"*", "Cv_crit_max", "Pa s", "largest Cv_crit over seeds"},
  {"*", "Cv_crit_err_mean", "Pa s", "mean of the seeds' own Cv_crit_err"},
  {"loop_widths", "width", "Pa s", "loop width forward - backward Cv_crit, mean over seeds"},
  {"*", "width_sd", "Pa s", "standard deviation of the loop width over seeds"},
  {"*", "width_se", "Pa s", "standard error of the mean loop width"},
  {"*", "width_min", "Pa s", "smallest loop width over seeds"},
  {"*", "width_max", "Pa s", "largest loop width over seeds"},
  {"loop_widths", "Cv_crit_mean", "Pa s", "(forward + backward) / 2, mean over seeds"},
  {"*", "Cv_crit_mean_sd", "Pa s", "standard deviation of (forward + backward) / 2 over seeds"},
  {"*", "Cv_crit_mean_se", "Pa s", "standard error of the mean of (forward + backward) / 2"},
  {"*", "Cv_crit_mean_min", "Pa s", "smallest (forward + backward) / 2 over seeds"},
  {"*", "Cv_crit_mean_max", "Pa s", "largest (forward + backward) / 2 over seeds"},
  {"ordering_times", "runs", "runs",
   "runs at this R/d, direction and Cv (over seeds) that started in the other state (forward: "
   "from a disordered parent or a fresh start)"},
  {"*", "changed", "runs", "of those, runs that passed into the branch's state (forward: ordered)"},
  {"*", "changed_other_way", "runs",
   "runs that started in the branch's state and left it (forward: a rotating parent, disordered)"},
  {"*", "time_s", "s", "mean transition_time_s of the runs that changed"},
  {"*", "time_s_sd", "s", "standard deviation of the time to change over seeds"},
  {"*", "time_s_se", "s", "standard error of the mean time to change"},
  {"*", "time_s_min", "s", "shortest time to change"},
  {"*", "time_s_max", "s", "longest time to change"},
  {"*", "watched_s", "s",
   "mean length of the runs counted (a run that did not change is censored there)"},
  {"*", "short_windows", "runs", "runs counted with short_window = 1"},
  {"impulse_thresholds", "f_low", "", "largest kicked fraction without a transition"},
  {"impulse_thresholds", "f_high", "", "smallest kicked fraction with a transition"},
  {"impulse_thresholds", "f_crit", "", "(f_low + f_high) / 2"},
  {"impulse_thresholds", "probes", "probes", "probes run in the search"},
  // the rest of the small tables
  {"meta", "key", "", "key"},
  {"meta", "value", "", "value (schema_version: the layout)"},
  {"studies", "name", "", "study name"},
  {"studies", "kind", "", "study kind (hysteresis, grid, impulse_bisection)"},
  {"studies", "description", "", "study description"},
  {"studies", "file", "", "study file it was read from"},
  {"studies", "study_json", "", "the study as read (JSON)"},
};
// clang-format on

// critical_points names each branch's columns with a prefix: forward_Cv_below.
std::string strip_direction(const std::string& column) {
  for (const char* prefix : {"forward_", "backward_"}) {
    const std::string p = prefix;
    if (column.rfind(p, 0) == 0) return column.substr(p.size());
  }
  return column;
}

std::optional<std::string> parameter_unit(const std::string& column) {
  for (const Parameter& p : parameter_table()) {
    if (p.name == column) return p.unit;
    if (!p.per_d_column.empty() && p.per_d_column == column) return std::string("d");
  }
  return std::nullopt;
}

const Declared* declared(const std::string& table, const std::string& column) {
  const Declared* any = nullptr;
  for (const Declared& d : kDeclared) {
    if (column != d.column) continue;
    if (table == d.table) return &d;
    if (std::string("*") == d.table) any = &d;
  }
  return any;
}

}  // namespace

ColumnUnit unit_of(const std::string& table, const std::string& column) {
  const Declared* d = declared(table, column);
  if (!d) {
    const std::string plain = strip_direction(column);
    if (plain != column) {
      ColumnUnit unit = unit_of(table, plain);
      unit.description =
          column.substr(0, column.size() - plain.size() - 1) + " branch: " + unit.description;
      return unit;
    }
    return {std::nullopt, ""};
  }
  if (d->unit) return {std::string(d->unit), d->description};
  return {parameter_unit(column), d->description};
}

void create_units(SqliteConnection& db) {
  db.execute("DROP TABLE IF EXISTS units");
  db.execute(R"sql(
CREATE TABLE units (
  table_name  TEXT NOT NULL,
  column_name TEXT NOT NULL,
  unit        TEXT,
  description TEXT NOT NULL,
  PRIMARY KEY (table_name, column_name)
) WITHOUT ROWID)sql");
  std::vector<std::pair<std::string, std::string>> columns;
  {
    SqliteStatement q = db.prepare(
        "SELECT m.name, c.name FROM sqlite_master m, pragma_table_info(m.name) c "
        "WHERE m.type IN ('table', 'view') AND m.name NOT LIKE 'sqlite_%' "
        "AND m.name <> 'units' ORDER BY m.name, c.cid");
    while (q.step()) columns.emplace_back(q.column_text(0), q.column_text(1));
  }
  columns.emplace_back("units", "table_name");
  columns.emplace_back("units", "column_name");
  columns.emplace_back("units", "unit");
  columns.emplace_back("units", "description");
  SqliteStatement insert = db.prepare(
      "INSERT INTO units (table_name, column_name, unit, description) VALUES (?1, ?2, ?3, ?4)");
  for (const auto& [table, column] : columns) {
    ColumnUnit unit = unit_of(table, column);
    if (table == "units") unit = {std::string(""), "the units table itself"};
    insert.bind(1, table).bind(2, column).bind(4, unit.description);
    if (unit.unit)
      insert.bind(3, *unit.unit);
    else
      insert.bind_null(3);
    insert.run();
  }
}

}  // namespace sweep::orchestrator::store_detail
