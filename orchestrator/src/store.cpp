// The store's core: opening (schema in store_schema.cpp), statuses, checkpoints, final
// states and what readers ask. Registration is in store_runs.cpp, finished runs in
// store_crowd_records.cpp and store_slurry_records.cpp, the views in store_views.cpp.

#include "sweep/orchestrator/store.hpp"

#include <filesystem>

#include "store_impl.hpp"
#include "sweep/engine/state_io.hpp"
#include "sweep/orchestrator/store_schema.hpp"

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
  if (access == Access::read_only) {
    require_current_schema(db);
    db.execute("PRAGMA query_only = ON");
    return;
  }
  // A file that is not one of sweep's is refused before anything is written to it.
  stored_schema_version(db);
  db.execute("PRAGMA journal_mode = WAL");
  // WAL + NORMAL: a killed process loses nothing committed (only power loss could).
  db.execute("PRAGMA synchronous = NORMAL");
  create_or_migrate(db);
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
      .bind(6, engine::encode_checkpoint(state));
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

void Store::record(const RunNode& node, const AnyRunResult& result, double wall_s, int threads,
                   const OutputOptions& output, bool keep_final_state,
                   const std::optional<ProbeOutcome>& probe) {
  std::lock_guard lock(impl_->mutex);
  SqliteConnection& db = *impl_->db;
  SqliteTransaction transaction(db);
  if (const auto* crowd = std::get_if<engine::RunResult>(&result)) {
    store_detail::record_crowd(db, node, *crowd, wall_s, threads, output, keep_final_state, probe);
  } else if (const auto* drum = std::get_if<DrumResult>(&result)) {
    store_detail::record_slurry(db, node, drum->slurry, true, wall_s, threads, output,
                                keep_final_state);
  } else {
    store_detail::record_slurry(db, node, std::get<InclineDamResult>(result).slurry, false, wall_s,
                                threads, output, keep_final_state);
  }
  store_detail::insert_provenance(db, node.run_id);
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
    SELECT Vavg, rotation_sense, phase, Vavg_err FROM results WHERE run_id = ?1
    UNION ALL
    SELECT 0, 0, COALESCE(regime, scenario), 0 FROM slurry_results WHERE run_id = ?1)sql");
  q.bind(1, run_id);
  if (!q.step()) return std::nullopt;
  return RunSummary{q.is_null(0) ? 0.0 : q.column_double(0), static_cast<int>(q.column_int(1)),
                    q.column_text(2), q.is_null(3) ? 0.0 : q.column_double(3)};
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
