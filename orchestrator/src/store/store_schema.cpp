#include "sweep/orchestrator/store/store_schema.hpp"

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "store_result_statistics.hpp"
#include "store_units.hpp"
#include "store_views.hpp"
#include "sweep/orchestrator/config/parameter_table.hpp"
#include "sweep/orchestrator/config/run_config.hpp"
#include "sweep/orchestrator/store/sqlite_connection.hpp"

namespace sweep::orchestrator {
namespace {

// Layout 1. Units: times in s (suffix _s), lengths in m, Cv in Pa s, kn in N/m, m in kg,
// beta in m/s^2, velocities in units of U = sqrt(beta R) unless the name says otherwise.
// Never edited: later layouts are migrations below.
constexpr const char* kTablesV1 = R"sql(
CREATE TABLE IF NOT EXISTS meta (
  key   TEXT PRIMARY KEY,
  value TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS studies (
  name        TEXT PRIMARY KEY,
  kind        TEXT NOT NULL,
  description TEXT,
  file        TEXT,
  study_json  TEXT NOT NULL,
  created     TEXT NOT NULL,
  updated     TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS runs (
  run_id             TEXT PRIMARY KEY,
  study              TEXT NOT NULL,
  parent_run_id      TEXT,
  status             TEXT NOT NULL
                     CHECK (status IN ('pending', 'running', 'done', 'failed', 'blocked')),
  start              TEXT NOT NULL CHECK (start IN ('fresh', 'parent', 'impulse')),
  direction          TEXT,
  branch             TEXT,
  d REAL, m REAL, kn REAL, alpha REAL, beta REAL, Cv REAL, eta REAL, h REAL,
  R REAL, R_over_d REAL, N INTEGER, density REAL, dt REAL, seed INTEGER,
  config_json        TEXT NOT NULL,
  engine_version     TEXT NOT NULL,
  est_particle_steps REAL,
  created            TEXT NOT NULL,
  started            TEXT,
  finished           TEXT,
  wall_s             REAL,
  threads            INTEGER,
  steps              INTEGER,
  sim_time_s         REAL,
  converged          INTEGER,
  steady_time_s      REAL,
  error              TEXT
);
CREATE INDEX IF NOT EXISTS runs_by_status ON runs (status);
CREATE INDEX IF NOT EXISTS runs_by_parent ON runs (parent_run_id);
CREATE INDEX IF NOT EXISTS runs_by_Cv ON runs (Cv);
CREATE INDEX IF NOT EXISTS runs_by_R_over_d ON runs (R_over_d);
CREATE INDEX IF NOT EXISTS runs_by_beta ON runs (beta);
CREATE INDEX IF NOT EXISTS runs_by_kn ON runs (kn);
CREATE INDEX IF NOT EXISTS runs_by_m ON runs (m);
CREATE TABLE IF NOT EXISTS study_runs (
  study     TEXT NOT NULL,
  run_id    TEXT NOT NULL,
  branch    TEXT,
  direction TEXT,
  position  INTEGER,
  PRIMARY KEY (study, run_id)
) WITHOUT ROWID;
CREATE INDEX IF NOT EXISTS study_runs_by_run ON study_runs (run_id);
CREATE TABLE IF NOT EXISTS results (
  run_id              TEXT PRIMARY KEY,
  Vavg                REAL,
  Vavg_err            REAL,
  G                   REAL,
  speed               REAL,
  vtheta              REAL,
  polarization        REAL,
  rotation_sense      INTEGER,
  phase               TEXT,
  converged           INTEGER,
  steady_time_s       REAL,
  measure_start_s     REAL,
  measure_end_s       REAL,
  hist_vr_outside     REAL,
  hist_vtheta_outside REAL
);
CREATE TABLE IF NOT EXISTS samples (
  run_id       TEXT NOT NULL,
  sample       INTEGER NOT NULL,
  t_s          REAL,
  V            REAL,
  vr           REAL,
  vtheta       REAL,
  speed        REAL,
  polarization REAL,
  PRIMARY KEY (run_id, sample)
) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS profiles (
  run_id   TEXT NOT NULL,
  bin      INTEGER NOT NULL,
  r_over_R REAL,
  vr       REAL,
  vtheta   REAL,
  speed    REAL,
  density  REAL,
  panic    REAL,
  PRIMARY KEY (run_id, bin)
) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS histograms (
  run_id    TEXT NOT NULL,
  component TEXT NOT NULL CHECK (component IN ('vr', 'vtheta')),
  bin       INTEGER NOT NULL,
  centre    REAL,
  density   REAL,
  PRIMARY KEY (run_id, component, bin)
) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS msd (
  run_id TEXT NOT NULL,
  point  INTEGER NOT NULL,
  lag_s  REAL,
  msd_m2 REAL,
  PRIMARY KEY (run_id, point)
) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS final_states (
  run_id         TEXT PRIMARY KEY,
  format_version INTEGER NOT NULL,
  n_agents       INTEGER NOT NULL,
  n_walls        INTEGER NOT NULL,
  sim_time_s     REAL,
  state          BLOB NOT NULL
);
CREATE TABLE IF NOT EXISTS checkpoints (
  run_id     TEXT PRIMARY KEY,
  written    TEXT NOT NULL,
  sim_time_s REAL,
  wall_s     REAL,
  blob       BLOB NOT NULL
);
CREATE TABLE IF NOT EXISTS probes (
  run_id       TEXT PRIMARY KEY,
  study        TEXT NOT NULL,
  search       TEXT NOT NULL,
  direction    TEXT NOT NULL,
  mode         TEXT NOT NULL,
  r0_over_R    REAL,
  x0_over_R    REAL,
  y0_over_R    REAL,
  u            REAL NOT NULL,
  fraction     REAL NOT NULL,
  base_run_id  TEXT NOT NULL,
  ordered      INTEGER,
  transitioned INTEGER,
  Vavg         REAL
);
CREATE INDEX IF NOT EXISTS probes_by_search ON probes (study, search);

-- Passive slurries (thesis ch. 4): lengths in m, speeds in m/s, omega in rad/s.
CREATE TABLE IF NOT EXISTS slurry_runs (
  run_id         TEXT PRIMARY KEY,
  scenario       TEXT NOT NULL CHECK (scenario IN ('drum', 'incline_dam')),
  D REAL, fill REAL, packing REAL, rpm REAL, Fr REAL, omega REAL,
  angle_deg REAL, flow_height REAL, release_length REAL, run_length REAL, H_over_h REAL,
  dam_height REAL, dam_position REAL, runout_length REAL,
  wall_spacing   REAL,
  seed           INTEGER,
  equilibration_time_s REAL,
  measurement_time_s   REAL,
  scenario_json  TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS slurry_results (
  run_id           TEXT PRIMARY KEY,
  scenario         TEXT NOT NULL,
  grains           INTEGER,
  steps            INTEGER,
  omega            REAL,
  Fr               REAL,
  regime           TEXT,
  wall_follow      REAL,
  airborne         REAL,
  coverage         REAL,
  bed_angle        REAL,
  surface_speed    REAL,
  V_s              REAL,
  fluidized_depth  REAL,
  incoming_height  REAL,
  incoming_speed   REAL,
  froude           REAL,
  dead_zone        INTEGER,
  dead_zone_length REAL
);
CREATE TABLE IF NOT EXISTS depth_profiles (
  run_id   TEXT NOT NULL,
  bin      INTEGER NOT NULL,
  depth    REAL,
  velocity REAL,
  count    REAL,
  PRIMARY KEY (run_id, bin)
) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS free_surface_profiles (
  run_id TEXT NOT NULL,
  bin    INTEGER NOT NULL,
  x      REAL,
  height REAL,
  nfs    REAL,
  L_star REAL,
  speed  REAL,
  local_froude REAL,
  PRIMARY KEY (run_id, bin)
) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS slurry_samples (
  run_id         TEXT NOT NULL,
  sample         INTEGER NOT NULL,
  t_s            REAL,
  wall_follow    REAL,
  airborne       REAL,
  coverage       REAL,
  bed_angle      REAL,
  surface_speed  REAL,
  front          REAL,
  froude         REAL,
  kinetic_energy REAL,
  PRIMARY KEY (run_id, sample)
) WITHOUT ROWID;

)sql";

int user_version(SqliteConnection& db) {
  SqliteStatement q = db.prepare("PRAGMA user_version");
  return q.step() ? static_cast<int>(q.column_int(0)) : 0;
}

std::set<std::string> columns_of(SqliteConnection& db, const std::string& table) {
  SqliteStatement q = db.prepare("SELECT name FROM pragma_table_info(?1)");
  q.bind(1, table);
  std::set<std::string> names;
  while (q.step()) names.insert(q.column_text(0));
  return names;
}

// Layout 2: a `runs` column for every stored parameter of the table that layout 1 lacked
// (crowd_interval); crowd runs of before ran what the engine had then, slurry runs none.
void add_parameter_columns(SqliteConnection& db) {
  const std::set<std::string> present = columns_of(db, "runs");
  RunConfig defaults;
  defaults.sim.crowd_interval = 1;  // layout 1 predates the second clock: the exact engine
  for (const Parameter& p : parameter_table()) {
    if (!p.stored || present.count(p.name)) continue;
    db.execute("ALTER TABLE runs ADD COLUMN " + p.name + " " +
               (p.type == ParameterType::whole ? "INTEGER" : "REAL"));
    SqliteStatement fill = db.prepare("UPDATE runs SET " + p.name + " = :" + p.name +
                                      " WHERE run_id NOT IN (SELECT run_id FROM slurry_runs)");
    const ColumnValue value = p.column(defaults);
    if (const auto* i = std::get_if<std::int64_t>(&value))
      fill.bind(":" + p.name, *i);
    else if (const auto* x = std::get_if<double>(&value))
      fill.bind(":" + p.name, *x);
    else
      continue;
    fill.run();
  }
}

// Layout 3: the frames a run's config asks for ("frame_interval"), each a particle state in
// the checkpoint encoding, and the build each finished run came from (provenance.hpp).
constexpr const char* kTablesV3 = R"sql(
CREATE TABLE IF NOT EXISTS frames (
  run_id         TEXT NOT NULL,
  frame          INTEGER NOT NULL,
  sim_time_s     REAL NOT NULL,
  format_version INTEGER NOT NULL,
  state          BLOB NOT NULL,
  PRIMARY KEY (run_id, frame)
) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS run_provenance (
  run_id        TEXT PRIMARY KEY,
  sweep_version TEXT NOT NULL,
  git_revision  TEXT NOT NULL,
  git_dirty     INTEGER,
  compiler      TEXT NOT NULL,
  flags         TEXT NOT NULL,
  kernel        TEXT NOT NULL,
  host          TEXT NOT NULL,
  cpu           TEXT NOT NULL
);
)sql";

void add_frames_and_provenance(SqliteConnection& db) {
  db.execute(kTablesV3);
}

// Layout 4: per crowd run, from its samples (store_result_statistics.hpp): the integrated
// autocorrelation time of V, the window in units of it and the short-window flag, errors
// of Vavg, G and the other means from the autocorrelation, and when the run changed state.
// The runs already there get them from their stored samples (NULL without samples).
void add_result_statistics(SqliteConnection& db) {
  const std::set<std::string> present = columns_of(db, "results");
  for (const char* column :
       {"tau_V_s REAL", "window_over_tau REAL", "short_window INTEGER", "Vavg_err_tau REAL",
        "G_err REAL", "speed_err REAL", "vtheta_err REAL", "polarization_err REAL",
        "transition TEXT", "transition_time_s REAL"}) {
    const std::string definition = column;
    if (!present.count(definition.substr(0, definition.find(' '))))
      db.execute("ALTER TABLE results ADD COLUMN " + definition);
  }
  store_detail::fill_result_statistics(db);
}

// Layout 5: a drum run's measurement as a physicist reports it: V_s and delta with their
// errors over blocks of the window, and whether and when the bed was steady.
constexpr const char* kTablesV5 = R"sql(
CREATE TABLE IF NOT EXISTS drum_measures (
  run_id              TEXT PRIMARY KEY,
  V_s                 REAL,
  V_s_err             REAL,
  fluidized_depth     REAL,
  fluidized_depth_err REAL,
  blocks              INTEGER,
  delta_blocks        INTEGER,
  converged           INTEGER,
  steady_time_s       REAL,
  measure_start_s     REAL,
  measure_end_s       REAL,
  turns_measured      REAL
);
)sql";

void add_drum_measures(SqliteConnection& db) {
  db.execute(kTablesV5);
}

struct Migration {
  int to;  ///< the layout it leads to, from to - 1
  std::function<void(SqliteConnection&)> apply;
};

const std::vector<Migration>& migrations() {
  static const std::vector<Migration> steps = {{2, add_parameter_columns},
                                               {3, add_frames_and_provenance},
                                               {4, add_result_statistics},
                                               {5, add_drum_measures}};
  return steps;
}

}  // namespace

const char* schema_v1_tables() {
  return kTablesV1;
}

int stored_schema_version(SqliteConnection& db) {
  // A file that is not a database fails here, before anything is written to it.
  {
    SqliteStatement count = db.prepare("SELECT COUNT(*) FROM sqlite_master");
    count.step();
    if (count.column_int(0) == 0) return 0;
  }
  {
    SqliteStatement meta =
        db.prepare("SELECT COUNT(*) FROM sqlite_master WHERE type = 'table' AND name = 'meta'");
    meta.step();
    if (meta.column_int(0) == 0)
      throw StoreError(db.path() +
                       ": an SQLite database, but not one of sweep's (no meta table); "
                       "pass another --db");
  }
  const int stored = user_version(db);
  SqliteStatement version = db.prepare("SELECT value FROM meta WHERE key = 'schema_version'");
  const std::string found = version.step() ? version.column_text(0) : "";
  if (stored == 0 && found != "1")
    throw StoreError(db.path() + ": PRAGMA user_version is 0 but meta.schema_version says '" +
                     found +
                     "': only a layout-1 database of an old sweep has no user_version, so "
                     "another tool changed this file; pass another --db");
  const int layout = stored > 0 ? stored : 1;
  // Every layout has the tables of layout 1; a file without them is no sweep database,
  // whatever its version says (found here, not as SQLite's "no such table" later).
  for (const char* table : {"studies", "runs", "results"}) {
    SqliteStatement has =
        db.prepare("SELECT COUNT(*) FROM sqlite_master WHERE type = 'table' AND name = ?1");
    has.bind(1, std::string(table));
    has.step();
    if (has.column_int(0) == 0)
      throw StoreError(db.path() + ": schema version " + std::to_string(layout) + " but no '" +
                       table + "' table: not a whole sweep database; pass another --db");
  }
  return layout;
}

int writable_schema_version(SqliteConnection& db) {
  const int version = stored_schema_version(db);
  if (version > kSchemaVersion)
    throw StoreError(db.path() + ": schema version " + std::to_string(version) +
                     " is newer than this sweep's " + std::to_string(kSchemaVersion) +
                     "; use the sweep that wrote it (nothing was written to the file)");
  return version;
}

void create_or_migrate(SqliteConnection& db) {
  SqliteTransaction transaction(db);
  int version = writable_schema_version(db);
  if (version == 0) {
    db.execute(kTablesV1);
    version = 1;
  }
  for (const Migration& step : migrations())
    if (step.to > version) {
      step.apply(db);
      version = step.to;
    }
  store_detail::create_views(db);
  store_detail::create_units(db);
  db.execute("PRAGMA user_version = " + std::to_string(kSchemaVersion));
  db.execute("INSERT OR REPLACE INTO meta (key, value) VALUES ('schema_version', '" +
             std::to_string(kSchemaVersion) + "')");
  transaction.commit();
}

void require_current_schema(SqliteConnection& db) {
  const int version = stored_schema_version(db);
  if (version == 0)
    throw StoreError(db.path() + ": an empty database (no study has run into it yet)");
  if (version < kSchemaVersion)
    throw StoreError(db.path() + ": schema version " + std::to_string(version) +
                     ", older than this sweep's " + std::to_string(kSchemaVersion) +
                     "; `sweep run` with this --db upgrades it");
  if (version > kSchemaVersion)
    throw StoreError(db.path() + ": schema version " + std::to_string(version) +
                     " is newer than this sweep's " + std::to_string(kSchemaVersion) +
                     "; use the sweep that wrote it");
}

}  // namespace sweep::orchestrator
