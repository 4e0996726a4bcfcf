#include "sweep/orchestrator/store.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>

#include "sqlite_connection.hpp"
#include "sweep/engine/state_io.hpp"
#include "sweep/orchestrator/cost_estimate.hpp"

namespace sweep::orchestrator {
namespace {

// Units: times in s (suffix _s), lengths in m, Cv in Pa s, kn in N/m, m in kg, beta in
// m/s^2, velocities in units of U = sqrt(beta R) unless the name says otherwise.
constexpr const char* kSchema = R"sql(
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

CREATE VIEW IF NOT EXISTS drum_regimes AS
SELECT sr.study, r.Cv, s.Fr, s.rpm, s.omega, s.D, s.fill, r.d, r.seed, res.regime,
       res.wall_follow, res.airborne, res.coverage, res.bed_angle, res.surface_speed,
       res.V_s, res.fluidized_depth, res.grains, r.run_id
FROM study_runs sr
JOIN runs r ON r.run_id = sr.run_id
JOIN slurry_runs s ON s.run_id = r.run_id AND s.scenario = 'drum'
JOIN slurry_results res ON res.run_id = r.run_id
ORDER BY sr.study, s.D, s.fill, r.Cv, s.Fr, r.seed;

CREATE VIEW IF NOT EXISTS dam_froude AS
SELECT sr.study, r.Cv, s.H_over_h, s.angle_deg, s.flow_height, s.dam_height, r.seed,
       res.froude AS Fr, res.incoming_height, res.incoming_speed, res.dead_zone,
       res.dead_zone_length, res.grains, r.run_id
FROM study_runs sr
JOIN runs r ON r.run_id = sr.run_id
JOIN slurry_runs s ON s.run_id = r.run_id AND s.scenario = 'incline_dam'
JOIN slurry_results res ON res.run_id = r.run_id
ORDER BY sr.study, r.Cv, s.H_over_h, r.seed;

CREATE VIEW IF NOT EXISTS hysteresis AS
SELECT sr.study, r.R_over_d, r.seed, sr.direction, sr.position, r.Cv,
       res.Vavg, res.Vavg_err, res.G, res.speed, res.rotation_sense, res.phase,
       r.converged, r.run_id
FROM study_runs sr
JOIN studies s ON s.name = sr.study AND s.kind = 'hysteresis'
JOIN runs r ON r.run_id = sr.run_id
JOIN results res ON res.run_id = r.run_id
ORDER BY sr.study, r.R_over_d, r.seed,
         CASE sr.direction WHEN 'forward' THEN 0 ELSE 1 END, sr.position;

CREATE VIEW IF NOT EXISTS critical_points AS
WITH h AS (
  SELECT study, R_over_d, seed, direction, Cv, phase IN ('rotary', 'rotary-core') AS ordered
  FROM hysteresis),
sizes AS (SELECT DISTINCT study, R_over_d, seed FROM h),
fwd AS (
  SELECT z.study, z.R_over_d, z.seed,
         (SELECT MIN(Cv) FROM h WHERE h.study = z.study AND h.R_over_d = z.R_over_d
            AND h.seed = z.seed AND h.direction = 'forward' AND h.ordered) AS above
  FROM sizes z),
fwd2 AS (
  SELECT f.*,
         (SELECT MAX(Cv) FROM h WHERE h.study = f.study AND h.R_over_d = f.R_over_d
            AND h.seed = f.seed AND h.direction = 'forward' AND h.Cv < f.above) AS below
  FROM fwd f),
bwd AS (
  SELECT z.study, z.R_over_d, z.seed,
         (SELECT MAX(Cv) FROM h WHERE h.study = z.study AND h.R_over_d = z.R_over_d
            AND h.seed = z.seed AND h.direction = 'backward' AND NOT h.ordered) AS below
  FROM sizes z),
bwd2 AS (
  SELECT b.*,
         (SELECT MIN(Cv) FROM h WHERE h.study = b.study AND h.R_over_d = b.R_over_d
            AND h.seed = b.seed AND h.direction = 'backward' AND h.Cv > b.below) AS above
  FROM bwd b),
both AS (
  SELECT f.study, f.R_over_d, f.seed,
         (f.below + f.above) / 2 AS Cv_crit_forward,
         (b.below + b.above) / 2 AS Cv_crit_backward,
         f.below AS forward_last_disordered, f.above AS forward_first_ordered,
         b.above AS backward_last_ordered, b.below AS backward_first_disordered
  FROM fwd2 f JOIN bwd2 b USING (study, R_over_d, seed))
SELECT study, R_over_d, seed, Cv_crit_forward, Cv_crit_backward,
       (Cv_crit_forward + Cv_crit_backward) / 2 AS Cv_crit_mean,
       forward_last_disordered, forward_first_ordered,
       backward_last_ordered, backward_first_disordered
FROM both
ORDER BY study, R_over_d, seed;

CREATE VIEW IF NOT EXISTS phase_map AS
SELECT sr.study, r.Cv, r.beta, r.kn, r.m, r.R_over_d, r.seed,
       res.Vavg, res.Vavg_err, res.G, res.speed, res.rotation_sense, res.phase,
       r.converged, r.run_id
FROM study_runs sr
JOIN studies s ON s.name = sr.study AND s.kind = 'grid'
JOIN runs r ON r.run_id = sr.run_id
JOIN results res ON res.run_id = r.run_id
ORDER BY sr.study, r.R_over_d, r.m, r.kn, r.beta, r.Cv, r.seed;

CREATE VIEW IF NOT EXISTS impulse_thresholds AS
WITH p AS (
  SELECT p.study, p.search, p.direction, p.mode, p.r0_over_R, p.x0_over_R, p.y0_over_R,
         p.u, r.seed, p.fraction, p.transitioned
  FROM probes p
  JOIN study_runs sr ON sr.study = p.study AND sr.run_id = p.run_id
  JOIN runs r ON r.run_id = p.run_id
  WHERE p.transitioned IS NOT NULL),
s AS (
  SELECT study, search, direction, mode, r0_over_R, x0_over_R, y0_over_R, u, seed,
         COUNT(*) AS probes,
         MIN(CASE WHEN transitioned THEN fraction END) AS f_high
  FROM p GROUP BY study, search),
b AS (
  SELECT s.*,
         (SELECT MAX(fraction) FROM p WHERE p.study = s.study AND p.search = s.search
            AND NOT p.transitioned AND (s.f_high IS NULL OR p.fraction < s.f_high)) AS f_low
  FROM s)
SELECT study, direction, mode, r0_over_R, x0_over_R, y0_over_R, u, seed,
       f_low, f_high, (f_low + f_high) / 2 AS f_crit, probes, search
FROM b
ORDER BY study, direction, mode, u, seed;
)sql";

const char* kNow = "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')";

std::string start_kind(const RunNode& node) {
  if (node.impulse) return "impulse";
  return node.parent ? "parent" : "fresh";
}

}  // namespace

std::string status_name(RunStatus status) {
  switch (status) {
    case RunStatus::pending:
      return "pending";
    case RunStatus::running:
      return "running";
    case RunStatus::done:
      return "done";
    case RunStatus::failed:
      return "failed";
    case RunStatus::blocked:
      return "blocked";
  }
  return "pending";
}

RunStatus status_from_name(const std::string& name) {
  for (RunStatus s : {RunStatus::pending, RunStatus::running, RunStatus::done, RunStatus::failed,
                      RunStatus::blocked})
    if (status_name(s) == name) return s;
  throw StoreError("unknown run status '" + name + "' in the database");
}

struct Store::Impl {
  std::mutex mutex;
  std::unique_ptr<SqliteConnection> db;
  std::string path;
};

Store::Store(const std::string& path, Access access) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  if (access == Access::read_write) {
    const std::filesystem::path folder = std::filesystem::path(path).parent_path();
    std::error_code error;
    if (!folder.empty() && !std::filesystem::exists(folder))
      std::filesystem::create_directories(folder, error);
    if (error)
      throw StoreError(path + ": cannot create the folder " + folder.string() + ": " +
                       error.message());
    impl_->db = std::make_unique<SqliteConnection>(
        path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX);
  } else {
    impl_->db =
        std::make_unique<SqliteConnection>(path, SQLITE_OPEN_READONLY | SQLITE_OPEN_FULLMUTEX);
  }
  SqliteConnection& db = *impl_->db;

  // A file that is not a database fails here, before anything is written to it.
  bool has_tables = false;
  {
    SqliteStatement count = db.prepare("SELECT COUNT(*) FROM sqlite_master");
    count.step();
    has_tables = count.column_int(0) > 0;
  }
  bool has_meta = false;
  if (has_tables) {
    SqliteStatement meta =
        db.prepare("SELECT COUNT(*) FROM sqlite_master WHERE type = 'table' AND name = 'meta'");
    meta.step();
    has_meta = meta.column_int(0) > 0;
    if (!has_meta)
      throw StoreError(path +
                       ": an SQLite database, but not one of sweep's (no meta table); "
                       "pass another --db");
    SqliteStatement version = db.prepare("SELECT value FROM meta WHERE key = 'schema_version'");
    const std::string found = version.step() ? version.column_text(0) : "";
    if (found != std::to_string(kSchemaVersion))
      throw StoreError(path + ": schema version '" + found + "', this sweep reads version " +
                       std::to_string(kSchemaVersion));
  }

  if (access == Access::read_only) {
    db.execute("PRAGMA query_only = ON");
    if (!has_tables) throw StoreError(path + ": an empty database (no study has run into it yet)");
    return;
  }
  db.execute("PRAGMA journal_mode = WAL");
  // WAL + NORMAL: a killed process loses nothing committed (only power loss could).
  db.execute("PRAGMA synchronous = NORMAL");
  SqliteTransaction transaction(db);
  db.execute(kSchema);
  db.execute("INSERT OR IGNORE INTO meta (key, value) VALUES ('schema_version', '" +
             std::to_string(kSchemaVersion) + "')");
  transaction.commit();
}

Store::~Store() = default;

const std::string& Store::path() const {
  return impl_->path;
}

namespace {

const auto finite = [](double x) { return std::isfinite(x) ? std::optional(x) : std::nullopt; };

void insert_slurry_run(SqliteStatement& q, const RunNode& node) {
  const SlurryConfig& slurry = *node.config.slurry;
  const engine::ModelParams& model = node.config.sim.model;
  const nlohmann::json canonical = canonical_json(node.config);
  q.bind(1, node.run_id).bind(2, engine::scenario_name(slurry.scenario));
  for (int column = 3; column <= 17; ++column) q.bind(column, std::optional<double>());
  if (const auto* drum = std::get_if<engine::DrumParams>(&slurry.scenario)) {
    // Speed both ways, the one the config gave exactly (queries match it) and the other
    // resolved: maps read Fr, people rpm.
    const double omega = drum->omega(model);
    const double g = std::hypot(model.gx, model.gy);
    const std::optional<double> Fr = drum->Fr > 0 ? std::optional(drum->Fr)
                                     : g > 0      ? std::optional(omega * omega * drum->D / 2 / g)
                                                  : std::nullopt;
    q.bind(3, drum->D)
        .bind(4, drum->fill)
        .bind(5, drum->packing)
        .bind(6, drum->rpm > 0 ? drum->rpm : omega * 60 / (2 * M_PI))
        .bind(7, Fr)
        .bind(8, omega)
        .bind(17, drum->wall_spacing > 0 ? drum->wall_spacing : model.d / 2)
        .bind(18, static_cast<std::int64_t>(drum->seed));
  } else {
    const auto& dam = std::get<engine::InclineDamParams>(slurry.scenario);
    q.bind(9, dam.angle_deg)
        .bind(10, dam.flow_height)
        .bind(11, dam.release_length)
        .bind(12, dam.run_length)
        .bind(13, dam.H_over_h)
        .bind(14, dam.dam_height())
        .bind(15, dam.dam_position())
        .bind(16, dam.runout_length)
        .bind(17, dam.wall_spacing > 0 ? dam.wall_spacing : model.d / 2)
        .bind(18, static_cast<std::int64_t>(dam.seed));
  }
  q.bind(19, slurry.control.equilibration_time)
      .bind(20, slurry.control.measurement_time)
      .bind(21, canonical.at("scenario").dump());
  q.run();
}

// The state a run ended in, in the checkpoint encoding (later runs start from it).
void insert_final_state(SqliteConnection& db, const std::string& id,
                        const engine::ParticleState& state) {
  SqliteStatement q = db.prepare(
      "INSERT OR REPLACE INTO final_states (run_id, format_version, n_agents, n_walls, "
      "sim_time_s, state) VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  q.bind(1, id)
      .bind(2, static_cast<std::int64_t>(engine::kCheckpointVersion))
      .bind(3, static_cast<std::int64_t>(state.n_agents))
      .bind(4, static_cast<std::int64_t>(state.n_walls()))
      .bind(5, state.time)
      .bind(6, engine::encode_checkpoint(state));
  q.run();
}

void insert_runs(SqliteConnection& db, const StudyDefinition& study, const RunGraph& graph,
                 const std::vector<std::size_t>& indices) {
  SqliteStatement run = db.prepare(std::string(R"sql(
    INSERT OR IGNORE INTO runs (run_id, study, parent_run_id, status, start, direction, branch,
      d, m, kn, alpha, beta, Cv, eta, h, R, R_over_d, N, density, dt, seed,
      config_json, engine_version, est_particle_steps, created)
    VALUES (?1, ?2, ?3, 'pending', ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16,
      ?17, ?18, ?19, ?20, ?21, ?22, ?23, )sql") +
                                   kNow + ")");
  SqliteStatement member = db.prepare(
      "INSERT OR REPLACE INTO study_runs (study, run_id, branch, direction, position) "
      "VALUES (?1, ?2, ?3, ?4, ?5)");
  SqliteStatement probe = db.prepare(R"sql(
    INSERT OR IGNORE INTO probes (run_id, study, search, direction, mode, r0_over_R, x0_over_R,
      y0_over_R, u, fraction, base_run_id)
    VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11))sql");
  SqliteStatement slurry = db.prepare(R"sql(
    INSERT OR IGNORE INTO slurry_runs (run_id, scenario, D, fill, packing, rpm, Fr, omega,
      angle_deg, flow_height, release_length, run_length, H_over_h, dam_height, dam_position,
      runout_length, wall_spacing, seed, equilibration_time_s, measurement_time_s,
      scenario_json)
    VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18,
      ?19, ?20, ?21))sql");
  const std::string version = engine_version();
  for (std::size_t index : indices) {
    const RunNode& node = graph.node(index);
    if (node.external) continue;
    const engine::SimulationParams& sim = node.config.sim;
    const int N = sim.arena.agent_count();
    // A slurry run has no arena: R is the drum's radius (none on the incline), no density.
    const bool is_slurry = node.config.slurry.has_value();
    const std::optional<double> R =
        is_slurry && sim.arena.R <= 0 ? std::nullopt : std::optional(sim.arena.R);
    const std::optional<double> density =
        is_slurry ? std::nullopt
                  : std::optional(sim.arena.N == 0 ? sim.arena.density
                                                   : N / (M_PI * sim.arena.R * sim.arena.R));
    const std::string parent = node.parent ? graph.node(*node.parent).run_id : "";
    run.bind(1, node.run_id)
        .bind(2, study.name)
        .bind_or_null(3, parent)
        .bind(4, start_kind(node))
        .bind_or_null(5, node.direction)
        .bind_or_null(6, node.branch)
        .bind(7, sim.model.d)
        .bind(8, sim.model.m)
        .bind(9, sim.model.kn)
        .bind(10, sim.model.alpha)
        .bind(11, sim.model.beta)
        .bind(12, sim.model.Cv)
        .bind(13, sim.model.eta)
        .bind(14, sim.model.h)
        .bind(15, R)
        .bind(16, R ? std::optional(*R / sim.model.d) : std::nullopt)
        .bind(17, N)
        .bind(18, density)
        .bind(19, sim.time_step())
        .bind(20, static_cast<std::int64_t>(sim.arena.seed))
        .bind(21, canonical_json(node.config).dump())
        .bind(22, version)
        .bind(23, run_cost(node.config).expected_particle_steps());
    run.run();
    member.bind(1, study.name)
        .bind(2, node.run_id)
        .bind_or_null(3, node.branch)
        .bind_or_null(4, node.direction)
        .bind(5, node.position);
    member.run();
    if (is_slurry) insert_slurry_run(slurry, node);
    if (!node.search.empty() && node.impulse) {
      const engine::ImpulseSpec& spec = *node.impulse;
      probe.bind(1, node.run_id)
          .bind(2, study.name)
          .bind(3, node.search)
          .bind(4, node.direction)
          .bind(5, engine::impulse_mode_name(spec.mode))
          .bind(6, spec.mode == engine::ImpulseMode::stripe ? std::optional(spec.r0_over_R)
                                                            : std::nullopt)
          .bind(7, spec.mode == engine::ImpulseMode::offcentre ? std::optional(spec.x0_over_R)
                                                               : std::nullopt)
          .bind(8, spec.mode == engine::ImpulseMode::offcentre ? std::optional(spec.y0_over_R)
                                                               : std::nullopt)
          .bind(9, spec.u)
          .bind(10, spec.fraction)
          .bind(11, parent);
      probe.run();
    }
  }
}

}  // namespace

void Store::register_study(const StudyDefinition& study, const RunGraph& graph) {
  std::lock_guard lock(impl_->mutex);
  SqliteConnection& db = *impl_->db;
  SqliteTransaction transaction(db);
  SqliteStatement upsert = db.prepare(std::string(R"sql(
    INSERT INTO studies (name, kind, description, file, study_json, created, updated)
    VALUES (?1, ?2, ?3, ?4, ?5, )sql") +
                                      kNow + ", " + kNow + R"sql()
    ON CONFLICT (name) DO UPDATE SET kind = excluded.kind, description = excluded.description,
      file = excluded.file, study_json = excluded.study_json, updated = excluded.updated)sql");
  upsert.bind(1, study.name)
      .bind(2, study.kind)
      .bind(3, study.description)
      .bind(4, study.file)
      .bind(5, study.document.dump());
  upsert.run();
  // The study file may have changed: its membership is what the file says now.
  SqliteStatement forget = db.prepare("DELETE FROM study_runs WHERE study = ?1");
  forget.bind(1, study.name);
  forget.run();
  std::vector<std::size_t> all(graph.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  insert_runs(db, study, graph, all);
  transaction.commit();
}

void Store::add_runs(const StudyDefinition& study, const RunGraph& graph,
                     const std::vector<std::size_t>& indices) {
  std::lock_guard lock(impl_->mutex);
  SqliteTransaction transaction(*impl_->db);
  insert_runs(*impl_->db, study, graph, indices);
  transaction.commit();
}

std::optional<RunStatus> Store::status(const std::string& run_id) {
  std::lock_guard lock(impl_->mutex);
  SqliteStatement q = impl_->db->prepare("SELECT status FROM runs WHERE run_id = ?1");
  q.bind(1, run_id);
  if (!q.step()) return std::nullopt;
  return status_from_name(q.column_text(0));
}

void Store::set_status(const std::string& run_id, RunStatus status, const std::string& reason) {
  std::lock_guard lock(impl_->mutex);
  SqliteStatement q =
      impl_->db->prepare("UPDATE runs SET status = ?2, error = ?3 WHERE run_id = ?1");
  q.bind(1, run_id).bind(2, status_name(status)).bind_or_null(3, reason);
  q.run();
}

void Store::mark_running(const std::string& run_id, int threads) {
  std::lock_guard lock(impl_->mutex);
  SqliteStatement q = impl_->db->prepare(
      std::string("UPDATE runs SET status = 'running', threads = ?2, error = NULL, "
                  "started = COALESCE(started, ") +
      kNow + ") WHERE run_id = ?1");
  q.bind(1, run_id).bind(2, threads);
  q.run();
}

void Store::save_checkpoint(const std::string& run_id, const std::vector<std::uint8_t>& blob,
                            double sim_time_s, double wall_s) {
  std::lock_guard lock(impl_->mutex);
  SqliteStatement q = impl_->db->prepare(
      std::string("INSERT OR REPLACE INTO checkpoints (run_id, written, sim_time_s, wall_s, blob) "
                  "VALUES (?1, ") +
      kNow + ", ?2, ?3, ?4)");
  q.bind(1, run_id).bind(2, sim_time_s).bind(3, wall_s).bind(4, blob);
  q.run();
}

std::optional<InFlightCheckpoint> Store::checkpoint(const std::string& run_id) {
  std::lock_guard lock(impl_->mutex);
  SqliteStatement q = impl_->db->prepare("SELECT blob, wall_s FROM checkpoints WHERE run_id = ?1");
  q.bind(1, run_id);
  if (!q.step()) return std::nullopt;
  return InFlightCheckpoint{q.column_blob(0), q.column_double(1)};
}

void Store::record_done(const RunNode& node, const engine::RunResult& result, double wall_s,
                        int threads, const OutputOptions& output, bool keep_final_state,
                        const std::optional<ProbeOutcome>& probe) {
  std::lock_guard lock(impl_->mutex);
  SqliteConnection& db = *impl_->db;
  SqliteTransaction transaction(db);
  const std::string& id = node.run_id;
  {
    SqliteStatement q = db.prepare(std::string(R"sql(
      UPDATE runs SET status = 'done', error = NULL, finished = )sql") +
                                   kNow + R"sql(,
        wall_s = ?2, threads = ?3, steps = ?4, sim_time_s = ?5, converged = ?6,
        steady_time_s = ?7 WHERE run_id = ?1)sql");
    q.bind(1, id)
        .bind(2, wall_s)
        .bind(3, threads)
        .bind(4, static_cast<std::int64_t>(result.steps))
        .bind(5, result.measure_end)
        .bind(6, result.converged ? 1 : 0)
        .bind(7, result.steady_time >= 0 ? std::optional(result.steady_time) : std::nullopt);
    q.run();
  }
  {
    SqliteStatement q = db.prepare(R"sql(
      INSERT INTO results (run_id, Vavg, Vavg_err, G, speed, vtheta, polarization,
        rotation_sense, phase, converged, steady_time_s, measure_start_s, measure_end_s,
        hist_vr_outside, hist_vtheta_outside)
      VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15))sql");
    const auto finite = [](double x) { return std::isfinite(x) ? std::optional(x) : std::nullopt; };
    q.bind(1, id)
        .bind(2, finite(result.Vavg))
        .bind(3, finite(result.Vavg_err))
        .bind(4, finite(result.G))
        .bind(5, finite(result.speed))
        .bind(6, finite(result.vtheta))
        .bind(7, finite(result.polarization))
        .bind(8, result.rotation_sense)
        .bind(9, engine::phase_name(result.phase))
        .bind(10, result.converged ? 1 : 0)
        .bind(11, result.steady_time >= 0 ? std::optional(result.steady_time) : std::nullopt)
        .bind(12, result.measure_start)
        .bind(13, result.measure_end)
        .bind(14, result.hist_vr.outside)
        .bind(15, result.hist_vtheta.outside);
    q.run();
  }
  if (output.samples) {
    SqliteStatement q = db.prepare(
        "INSERT INTO samples (run_id, sample, t_s, V, vr, vtheta, speed, polarization) "
        "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
    for (std::size_t i = 0; i < result.series.size(); ++i) {
      const engine::Sample& s = result.series[i];
      q.bind(1, id)
          .bind(2, static_cast<std::int64_t>(i))
          .bind(3, s.t)
          .bind(4, s.V)
          .bind(5, s.vr)
          .bind(6, s.vtheta)
          .bind(7, s.speed)
          .bind(8, s.polarization);
      q.run();
    }
  }
  if (output.profiles) {
    const engine::RadialProfile& p = result.profile;
    SqliteStatement q = db.prepare(
        "INSERT INTO profiles (run_id, bin, r_over_R, vr, vtheta, speed, density, panic) "
        "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
    const auto at = [](const std::vector<double>& xs, std::size_t i) {
      return i < xs.size() ? std::optional(xs[i]) : std::nullopt;
    };
    for (std::size_t i = 0; i < p.r_over_R.size(); ++i) {
      q.bind(1, id)
          .bind(2, static_cast<std::int64_t>(i))
          .bind(3, p.r_over_R[i])
          .bind(4, at(p.vr, i))
          .bind(5, at(p.vtheta, i))
          .bind(6, at(p.speed, i))
          .bind(7, at(p.density, i))
          .bind(8, at(p.panic, i));
      q.run();
    }
  }
  if (output.histograms) {
    SqliteStatement q = db.prepare(
        "INSERT INTO histograms (run_id, component, bin, centre, density) "
        "VALUES (?1, ?2, ?3, ?4, ?5)");
    for (const auto& [name, h] :
         {std::pair<const char*, const engine::Histogram*>{"vr", &result.hist_vr},
          {"vtheta", &result.hist_vtheta}}) {
      for (std::size_t k = 0; k < h->density.size(); ++k) {
        q.bind(1, id)
            .bind(2, name)
            .bind(3, static_cast<std::int64_t>(k))
            .bind(4, h->bin_centre(k))
            .bind(5, h->density[k]);
        q.run();
      }
    }
  }
  if (output.msd) {
    SqliteStatement q =
        db.prepare("INSERT INTO msd (run_id, point, lag_s, msd_m2) VALUES (?1, ?2, ?3, ?4)");
    for (std::size_t i = 0; i < result.msd.lag.size() && i < result.msd.msd.size(); ++i) {
      q.bind(1, id)
          .bind(2, static_cast<std::int64_t>(i))
          .bind(3, result.msd.lag[i])
          .bind(4, result.msd.msd[i]);
      q.run();
    }
  }
  if (keep_final_state) {
    insert_final_state(db, id, result.final_state);
  }
  if (probe) {
    SqliteStatement q = db.prepare(
        "UPDATE probes SET ordered = ?2, transitioned = ?3, Vavg = ?4 WHERE run_id = ?1");
    q.bind(1, id)
        .bind(2, probe->ordered ? 1 : 0)
        .bind(3, probe->transitioned ? 1 : 0)
        .bind(4, result.Vavg);
    q.run();
  }
  {
    SqliteStatement q = db.prepare("DELETE FROM checkpoints WHERE run_id = ?1");
    q.bind(1, id);
    q.run();
  }
  transaction.commit();
}

void Store::record_slurry_done(const RunNode& node, const engine::SlurryResult& result,
                               double wall_s, int threads, const OutputOptions& output,
                               bool keep_final_state) {
  std::lock_guard lock(impl_->mutex);
  SqliteConnection& db = *impl_->db;
  SqliteTransaction transaction(db);
  const std::string& id = node.run_id;
  const bool drum = result.scenario == "drum";
  {
    // N: the grains the scenario really built (the incline's is estimated at registration).
    SqliteStatement q = db.prepare(std::string(R"sql(
      UPDATE runs SET status = 'done', error = NULL, finished = )sql") +
                                   kNow + R"sql(,
        wall_s = ?2, threads = ?3, steps = ?4, sim_time_s = ?5, converged = 1, N = ?6
        WHERE run_id = ?1)sql");
    q.bind(1, id)
        .bind(2, wall_s)
        .bind(3, threads)
        .bind(4, static_cast<std::int64_t>(result.steps))
        .bind(5, result.final_state.time)
        .bind(6, result.grains);
    q.run();
  }
  {
    SqliteStatement q = db.prepare(R"sql(
      INSERT INTO slurry_results (run_id, scenario, grains, steps, omega, Fr, regime,
        wall_follow, airborne, coverage, bed_angle, surface_speed, V_s, fluidized_depth,
        incoming_height, incoming_speed, froude, dead_zone, dead_zone_length)
      VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18,
        ?19))sql");
    const engine::DrumMetrics& m = result.drum_metrics;
    const engine::FreeSurfaceProfile& f = result.surface;
    const auto if_drum = [&](double x) { return drum ? finite(x) : std::nullopt; };
    const auto if_dam = [&](double x) { return drum ? std::nullopt : finite(x); };
    q.bind(1, id)
        .bind(2, result.scenario)
        .bind(3, result.grains)
        .bind(4, static_cast<std::int64_t>(result.steps))
        .bind(5, if_drum(result.omega))
        .bind(6, finite(result.Fr))
        .bind_or_null(7, drum ? engine::regime_name(result.regime) : std::string())
        .bind(8, if_drum(m.wall_follow))
        .bind(9, if_drum(m.airborne))
        .bind(10, if_drum(m.coverage))
        .bind(11, if_drum(m.bed_angle))
        .bind(12, if_drum(m.surface_speed))
        .bind(13, if_drum(result.depth.surface_velocity))
        .bind(14, if_drum(result.depth.fluidized_depth))
        .bind(15, if_dam(f.incoming_height))
        .bind(16, if_dam(f.incoming_speed))
        .bind(17, if_dam(f.froude))
        .bind(18, drum ? std::optional<double>() : std::optional<double>(f.dead_zone ? 1 : 0))
        .bind(19, if_dam(f.dead_zone_length));
    q.run();
  }
  if (output.profiles && drum) {
    const engine::DepthProfile& p = result.depth;
    SqliteStatement q = db.prepare(
        "INSERT INTO depth_profiles (run_id, bin, depth, velocity, count) "
        "VALUES (?1, ?2, ?3, ?4, ?5)");
    for (std::size_t i = 0; i < p.depth.size(); ++i) {
      q.bind(1, id)
          .bind(2, static_cast<std::int64_t>(i))
          .bind(3, p.depth[i])
          .bind(4, i < p.velocity.size() ? finite(p.velocity[i]) : std::nullopt)
          .bind(5, i < p.count.size() ? finite(p.count[i]) : std::nullopt);
      q.run();
    }
  }
  if (output.profiles && !drum) {
    const engine::FreeSurfaceProfile& p = result.surface;
    SqliteStatement q = db.prepare(
        "INSERT INTO free_surface_profiles (run_id, bin, x, height, nfs, L_star, speed, "
        "local_froude) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
    const auto at = [](const std::vector<double>& xs, std::size_t i) {
      return i < xs.size() && std::isfinite(xs[i]) ? std::optional(xs[i]) : std::nullopt;
    };
    for (std::size_t i = 0; i < p.x.size(); ++i) {
      q.bind(1, id)
          .bind(2, static_cast<std::int64_t>(i))
          .bind(3, p.x[i])
          .bind(4, at(p.height, i))
          .bind(5, at(p.nfs, i))
          .bind(6, at(p.L_star, i))
          .bind(7, at(p.speed, i))
          .bind(8, at(p.local_froude, i));
      q.run();
    }
  }
  if (output.samples) {
    SqliteStatement q = db.prepare(R"sql(
      INSERT INTO slurry_samples (run_id, sample, t_s, wall_follow, airborne, coverage,
        bed_angle, surface_speed, front, froude, kinetic_energy)
      VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11))sql");
    for (std::size_t i = 0; i < result.series.size(); ++i) {
      const engine::SlurrySample& s = result.series[i];
      const auto if_drum = [&](double x) { return drum ? finite(x) : std::nullopt; };
      const auto if_dam = [&](double x) { return drum ? std::nullopt : finite(x); };
      q.bind(1, id)
          .bind(2, static_cast<std::int64_t>(i))
          .bind(3, s.t)
          .bind(4, if_drum(s.drum.wall_follow))
          .bind(5, if_drum(s.drum.airborne))
          .bind(6, if_drum(s.drum.coverage))
          .bind(7, if_drum(s.drum.bed_angle))
          .bind(8, if_drum(s.drum.surface_speed))
          .bind(9, if_dam(s.front))
          .bind(10, if_dam(s.froude))
          .bind(11, finite(s.kinetic_energy));
      q.run();
    }
  }
  if (keep_final_state) {
    insert_final_state(db, id, result.final_state);
  }
  {
    SqliteStatement q = db.prepare("DELETE FROM checkpoints WHERE run_id = ?1");
    q.bind(1, id);
    q.run();
  }
  transaction.commit();
}

void Store::record_failed(const std::string& run_id, const std::string& reason, double wall_s) {
  std::lock_guard lock(impl_->mutex);
  SqliteStatement q = impl_->db->prepare(
      std::string("UPDATE runs SET status = 'failed', error = ?2, wall_s = ?3, finished = ") +
      kNow + " WHERE run_id = ?1");
  q.bind(1, run_id).bind(2, reason).bind(3, wall_s);
  q.run();
}

std::optional<engine::ParticleState> Store::final_state(const std::string& run_id) {
  std::lock_guard lock(impl_->mutex);
  SqliteStatement q = impl_->db->prepare("SELECT state FROM final_states WHERE run_id = ?1");
  q.bind(1, run_id);
  if (!q.step()) return std::nullopt;
  return engine::decode_checkpoint(q.column_blob(0));
}

std::optional<RunSummary> Store::summary(const std::string& run_id) {
  std::lock_guard lock(impl_->mutex);
  // A slurry run's regime (or its scenario, on the incline) stands for the phase.
  SqliteStatement q = impl_->db->prepare(R"sql(
    SELECT Vavg, rotation_sense, phase FROM results WHERE run_id = ?1
    UNION ALL
    SELECT 0, 0, COALESCE(regime, scenario) FROM slurry_results WHERE run_id = ?1)sql");
  q.bind(1, run_id);
  if (!q.step()) return std::nullopt;
  return RunSummary{q.is_null(0) ? 0.0 : q.column_double(0), static_cast<int>(q.column_int(1)),
                    q.column_text(2)};
}

std::optional<RunConfig> Store::done_run_config(const std::string& run_id) {
  std::string config_json;
  {
    std::lock_guard lock(impl_->mutex);
    SqliteStatement q = impl_->db->prepare(
        "SELECT r.config_json FROM runs r JOIN final_states f ON f.run_id = r.run_id "
        "WHERE r.run_id = ?1 AND r.status = 'done'");
    q.bind(1, run_id);
    if (!q.step()) return std::nullopt;
    config_json = q.column_text(0);
  }
  return parse_run_config(nlohmann::json::parse(config_json),
                          impl_->path + " (run " + run_id + ")");
}

std::vector<ProbeRecord> Store::probes(const std::string& study) {
  std::lock_guard lock(impl_->mutex);
  SqliteStatement q = impl_->db->prepare(
      "SELECT run_id, search, fraction FROM probes WHERE study = ?1 ORDER BY rowid");
  q.bind(1, study);
  std::vector<ProbeRecord> records;
  while (q.step()) records.push_back({q.column_text(0), q.column_text(1), q.column_double(2)});
  return records;
}

QueryTable Store::query(const std::string& sql) {
  std::lock_guard lock(impl_->mutex);
  SqliteStatement q = impl_->db->prepare(sql);
  QueryTable table;
  for (int c = 0; c < q.columns(); ++c) table.columns.push_back(q.column_name(c));
  while (q.step()) {
    std::vector<std::optional<std::string>> row;
    for (int c = 0; c < q.columns(); ++c) {
      if (q.is_null(c)) {
        row.emplace_back();
      } else if (q.is_blob(c)) {
        row.emplace_back("<blob " + std::to_string(q.column_blob(c).size()) + " bytes>");
      } else {
        row.emplace_back(q.column_text(c));
      }
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

std::vector<StudyProgress> Store::progress(const std::string& study) {
  std::lock_guard lock(impl_->mutex);
  SqliteStatement q = impl_->db->prepare(R"sql(
    SELECT s.name, s.kind, s.updated, r.status, COUNT(r.run_id),
           SUM(CASE WHEN r.status = 'done' THEN 0 ELSE r.est_particle_steps END),
           SUM(CASE WHEN r.status = 'done' THEN r.steps * r.N ELSE 0 END),
           SUM(CASE WHEN r.status = 'done' THEN r.wall_s ELSE 0 END),
           SUM(CASE WHEN r.status = 'done' THEN r.wall_s * COALESCE(r.threads, 1) ELSE 0 END)
    FROM studies s
    LEFT JOIN study_runs sr ON sr.study = s.name
    LEFT JOIN runs r ON r.run_id = sr.run_id
    WHERE ?1 = '' OR s.name = ?1
    GROUP BY s.name, r.status
    ORDER BY s.updated, s.name)sql");
  q.bind(1, study);
  std::vector<StudyProgress> out;
  while (q.step()) {
    const std::string name = q.column_text(0);
    if (out.empty() || out.back().name != name) {
      out.emplace_back();
      out.back().name = name;
      out.back().kind = q.column_text(1);
      out.back().updated = q.column_text(2);
    }
    StudyProgress& p = out.back();
    if (q.is_null(3)) continue;  // a study without runs
    const long n = static_cast<long>(q.column_int(4));
    p.runs_by_status[q.column_text(3)] += n;
    p.total += n;
    p.remaining_particle_steps += q.column_double(5);
    p.done_particle_steps += q.column_double(6);
    p.done_wall_s += q.column_double(7);
    p.done_thread_s += q.column_double(8);
  }
  return out;
}

std::string Store::integrity_check() {
  std::lock_guard lock(impl_->mutex);
  SqliteStatement q = impl_->db->prepare("PRAGMA integrity_check");
  std::string out;
  while (q.step()) {
    if (!out.empty()) out += '\n';
    out += q.column_text(0);
  }
  return out;
}

}  // namespace sweep::orchestrator
