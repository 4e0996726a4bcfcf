// The store's core: opening (schema in store_schema.cpp), statuses, checkpoints, final
// states and what readers ask. Registration is in store_runs.cpp, finished runs in
// store_crowd_records.cpp and store_slurry_records.cpp, the views in store_views.cpp.

#include "sweep/orchestrator/store/store.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "store_impl.hpp"
#include "sweep/engine/file_checks.hpp"
#include "sweep/engine/state_io.hpp"
#include "sweep/orchestrator/store/database_path.hpp"
#include "sweep/orchestrator/store/store_schema.hpp"

namespace sweep::orchestrator {

using store_detail::kNow;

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

namespace {

// `sweep run` writes into no damaged file.
void require_intact(SqliteConnection& db) {
  const std::string problems = quick_check_problems(db);
  if (!problems.empty())
    throw StoreError(db.path() + ": the database is damaged (quick_check: " + problems +
                     "), so `sweep run` writes nothing into it. Recover what it holds with "
                     "`sqlite3 " +
                     db.path() +
                     " .recover | sqlite3 recovered.db`, then run with --db "
                     "recovered.db (or move the file away to start afresh)");
}

}  // namespace

Store::Store(const std::string& path, Access access) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  check_single_name(path, access == Access::read_write);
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
    impl_->db = open_for_reading(path, SQLITE_OPEN_FULLMUTEX);
  }
  SqliteConnection& db = *impl_->db;
  if (access == Access::read_only) {
    require_current_schema(db);
    db.execute("PRAGMA query_only = ON");
    db.allow_reads_only();
    return;
  }
  // A file that is not one of sweep's, or a damaged one, is refused before anything is
  // written to it.
  writable_schema_version(db);
  require_intact(db);
  db.execute("PRAGMA journal_mode = WAL");
  // WAL + NORMAL: a killed process loses nothing committed (only power loss could).
  db.execute("PRAGMA synchronous = NORMAL");
  create_or_migrate(db);
}

void Store::finish_writing() {
  std::lock_guard lock(impl_->mutex);
  // Best effort: a reader that has the file open keeps it in WAL mode (no waiting for it).
  sqlite3_busy_timeout(impl_->db->handle(), 0);
  sqlite3_exec(impl_->db->handle(), "PRAGMA journal_mode = DELETE", nullptr, nullptr, nullptr);
}

Store::~Store() = default;

const std::string& Store::path() const {
  return impl_->path;
}

namespace store_detail {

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
      .bind(6, engine::seal_blob(engine::encode_checkpoint(state)));
  q.run();
}

void delete_checkpoint(SqliteConnection& db, const std::string& run_id) {
  SqliteStatement q = db.prepare("DELETE FROM checkpoints WHERE run_id = ?1");
  q.bind(1, run_id);
  q.run();
}

}  // namespace store_detail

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
  q.bind(1, run_id).bind(2, sim_time_s).bind(3, wall_s).bind(4, engine::seal_blob(blob));
  q.run();
}

std::optional<InFlightCheckpoint> Store::checkpoint(const std::string& run_id) {
  std::lock_guard lock(impl_->mutex);
  SqliteStatement q = impl_->db->prepare("SELECT blob, wall_s FROM checkpoints WHERE run_id = ?1");
  q.bind(1, run_id);
  if (!q.step()) return std::nullopt;
  InFlightCheckpoint saved{{}, q.column_double(1), ""};
  try {
    saved.blob = engine::unseal_blob(q.column_blob(0));
  } catch (const engine::StateFileError& error) {
    saved.damage = error.what();  // the run starts afresh rather than from damaged bytes
    saved.wall_s = 0;
  }
  return saved;
}

void Store::record(const FinishedRun& run, const AnyRunResult& result) {
  std::lock_guard lock(impl_->mutex);
  SqliteConnection& db = *impl_->db;
  SqliteTransaction transaction(db);
  if (const auto* crowd = std::get_if<engine::RunResult>(&result)) {
    store_detail::record_crowd(db, run, *crowd);
  } else if (const auto* drum = std::get_if<DrumResult>(&result)) {
    store_detail::record_slurry(db, run, drum->slurry, true);
  } else {
    store_detail::record_slurry(db, run, std::get<InclineDamResult>(result).slurry, false);
  }
  store_detail::insert_provenance(db, run.node.run_id);
  transaction.commit();
}

void Store::record_failed(const std::string& run_id, const std::string& reason, double wall_s) {
  std::lock_guard lock(impl_->mutex);
  SqliteTransaction transaction(*impl_->db);
  SqliteStatement q = impl_->db->prepare(
      std::string("UPDATE runs SET status = 'failed', error = ?2, wall_s = ?3, finished = ") +
      kNow + " WHERE run_id = ?1");
  q.bind(1, run_id).bind(2, reason).bind(3, wall_s);
  q.run();
  // A failed run is not resumed: --retry-failed starts it afresh, not from the state it
  // failed in.
  store_detail::delete_checkpoint(*impl_->db, run_id);
  transaction.commit();
}

std::optional<engine::ParticleState> Store::final_state(const std::string& run_id) {
  std::lock_guard lock(impl_->mutex);
  SqliteStatement q = impl_->db->prepare("SELECT state FROM final_states WHERE run_id = ?1");
  q.bind(1, run_id);
  if (!q.step()) return std::nullopt;
  try {
    return engine::decode_checkpoint(q.column_blob(0));
  } catch (const engine::StateFileError& error) {
    throw DamagedBlobError(impl_->path + ": the final state of run " + run_id +
                           " cannot be used: " + error.what());
  }
}

std::optional<RunSummary> Store::summary(const std::string& run_id) {
  std::lock_guard lock(impl_->mutex);
  // A slurry run's regime (or its scenario, on the incline) stands for the phase.
  SqliteStatement q = impl_->db->prepare(R"sql(
    SELECT Vavg, rotation_sense, phase, Vavg_err, measure_start_s, measure_end_s
    FROM results WHERE run_id = ?1
    UNION ALL
    SELECT 0, 0, COALESCE(regime, scenario), 0, NULL, NULL FROM slurry_results WHERE run_id = ?1)sql");
  q.bind(1, run_id);
  if (!q.step()) return std::nullopt;
  RunSummary summary{q.is_null(0) ? 0.0 : q.column_double(0), static_cast<int>(q.column_int(1)),
                     q.column_text(2), q.is_null(3) ? 0.0 : q.column_double(3), std::nullopt};
  // A crowd run's window range, from its stored samples as from the engine's series.
  if (!q.is_null(4) && !q.is_null(5)) {
    const double start = q.column_double(4), end = q.column_double(5);
    std::vector<engine::Sample> series;
    SqliteStatement samples = impl_->db->prepare(
        "SELECT t_s, V FROM samples WHERE run_id = ?1 AND t_s IS NOT NULL AND V IS NOT NULL "
        "ORDER BY sample");
    samples.bind(1, run_id);
    while (samples.step()) {
      engine::Sample sample;
      sample.t = samples.column_double(0);
      sample.V = samples.column_double(1);
      series.push_back(sample);
    }
    summary.window = engine::window_range(series, start, end);
  }
  return summary;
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
  return parse_canonical_config(nlohmann::json::parse(config_json),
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
  QueryTable table;
  query(
      sql, [&](const std::vector<std::string>& columns) { table.columns = columns; },
      [&](const std::vector<std::optional<std::string>>& row) { table.rows.push_back(row); });
  return table;
}

void Store::query(
    const std::string& sql, const std::function<void(const std::vector<std::string>&)>& on_columns,
    const std::function<void(const std::vector<std::optional<std::string>>&)>& on_row) {
  std::lock_guard lock(impl_->mutex);
  SqliteStatement q = impl_->db->prepare(sql);
  std::vector<std::string> columns;
  for (int c = 0; c < q.columns(); ++c) columns.push_back(q.column_name(c));
  on_columns(columns);
  std::vector<std::optional<std::string>> row(columns.size());
  while (q.step()) {
    for (int c = 0; c < q.columns(); ++c) {
      if (q.is_null(c)) {
        row[c].reset();
      } else if (q.is_blob(c)) {
        row[c] = "<blob " + std::to_string(q.column_bytes(c)) + " bytes>";
      } else {
        row[c] = q.column_text_exact(c);
      }
    }
    on_row(row);
  }
}

void Store::set_query_timeout(double seconds) {
  std::lock_guard lock(impl_->mutex);
  impl_->db->set_deadline(seconds);
}

Store::SteadyStateLateness Store::steady_state_lateness(const std::string& study) {
  std::lock_guard lock(impl_->mutex);
  SqliteStatement q = impl_->db->prepare(R"sql(
    SELECT COUNT(*), SUM(1.0 * r.steps * r.N) / SUM(r.est_particle_steps)
    FROM runs r
    WHERE r.status = 'done' AND r.est_particle_steps > 0
      AND json_type(r.config_json, '$.run.steady_state') = 'object'
      AND (?1 = '' OR r.run_id IN (SELECT run_id FROM study_runs WHERE study = ?1))
  )sql");
  q.bind(1, study);
  SteadyStateLateness lateness;
  if (q.step() && q.column_int(0) > 0) {
    lateness.runs = static_cast<long>(q.column_int(0));
    lateness.factor = q.column_double(1);
  }
  return lateness;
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

std::string Store::quick_check() {
  std::lock_guard lock(impl_->mutex);
  const std::string problems = quick_check_problems(*impl_->db);
  return problems.empty() ? "ok" : problems;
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
