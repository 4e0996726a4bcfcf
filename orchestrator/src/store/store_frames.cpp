// The store's trajectories (frames of runs in flight) and provenance (the build that
// finished a run); the tables are layout 3's (store_schema.cpp).

#include "store_impl.hpp"
#include "sweep/engine/state_io.hpp"

namespace sweep::orchestrator {

namespace store_detail {

void insert_provenance(SqliteConnection& db, const std::string& run_id) {
  const Provenance& p = this_provenance();
  SqliteStatement q = db.prepare(
      "INSERT OR REPLACE INTO run_provenance (run_id, sweep_version, git_revision, git_dirty, "
      "compiler, flags, kernel, host, cpu) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
  q.bind(1, run_id)
      .bind(2, p.sweep_version)
      .bind(3, p.git_revision)
      .bind(5, p.compiler)
      .bind(6, p.flags)
      .bind(7, p.kernel)
      .bind(8, p.host)
      .bind(9, p.cpu);
  if (p.git_dirty >= 0) q.bind(4, p.git_dirty);  // else NULL: unknown
  q.run();
}

}  // namespace store_detail

void Store::save_frame(const std::string& run_id, std::int64_t frame,
                       const engine::ParticleState& state) {
  std::lock_guard lock(impl_->mutex);
  SqliteStatement q = impl_->db->prepare(
      "INSERT OR REPLACE INTO frames (run_id, frame, sim_time_s, format_version, state) "
      "VALUES (?1, ?2, ?3, ?4, ?5)");
  q.bind(1, run_id)
      .bind(2, frame)
      .bind(3, state.time)
      .bind(4, static_cast<std::int64_t>(engine::kCheckpointVersion))
      .bind(5, engine::encode_checkpoint(state));
  q.run();
}

std::vector<StoredFrame> Store::frames(const std::string& run_id) {
  std::lock_guard lock(impl_->mutex);
  SqliteStatement q =
      impl_->db->prepare("SELECT frame, state FROM frames WHERE run_id = ?1 ORDER BY frame");
  q.bind(1, run_id);
  std::vector<StoredFrame> frames;
  while (q.step()) frames.push_back({q.column_int(0), engine::decode_checkpoint(q.column_blob(1))});
  return frames;
}

std::int64_t Store::last_frame(const std::string& run_id) {
  std::lock_guard lock(impl_->mutex);
  SqliteStatement q = impl_->db->prepare("SELECT MAX(frame) FROM frames WHERE run_id = ?1");
  q.bind(1, run_id);
  return q.step() && !q.is_null(0) ? q.column_int(0) : -1;
}

std::string Store::resolve_run_id(const std::string& id_or_prefix) {
  std::lock_guard lock(impl_->mutex);
  if (id_or_prefix.empty() || id_or_prefix.find_first_of("%_") != std::string::npos)
    throw StoreError(impl_->path + ": no run '" + id_or_prefix + "' (give a run id or its start)");
  SqliteStatement q =
      impl_->db->prepare("SELECT run_id FROM runs WHERE run_id LIKE ?1 || '%' LIMIT 3");
  q.bind(1, id_or_prefix);
  std::vector<std::string> found;
  while (q.step()) found.push_back(q.column_text(0));
  if (found.empty())
    throw StoreError(impl_->path + ": no run '" + id_or_prefix +
                     "' (`sweep query \"SELECT run_id, study FROM runs\"` lists them)");
  if (found.size() > 1)
    throw StoreError(impl_->path + ": '" + id_or_prefix + "' is the start of several runs (" +
                     found[0] + ", " + found[1] + (found.size() > 2 ? ", ..." : "") +
                     "); give more of the id");
  return found.front();
}

std::optional<RunConfig> Store::run_config(const std::string& run_id) {
  std::string config_json;
  {
    std::lock_guard lock(impl_->mutex);
    SqliteStatement q = impl_->db->prepare("SELECT config_json FROM runs WHERE run_id = ?1");
    q.bind(1, run_id);
    if (!q.step()) return std::nullopt;
    config_json = q.column_text(0);
  }
  return parse_canonical_config(nlohmann::json::parse(config_json),
                                impl_->path + " (run " + run_id + ")");
}

std::optional<Provenance> Store::provenance(const std::string& run_id) {
  std::lock_guard lock(impl_->mutex);
  SqliteStatement q = impl_->db->prepare(
      "SELECT sweep_version, git_revision, git_dirty, compiler, flags, kernel, host, cpu "
      "FROM run_provenance WHERE run_id = ?1");
  q.bind(1, run_id);
  if (!q.step()) return std::nullopt;
  Provenance p;
  p.sweep_version = q.column_text(0);
  p.git_revision = q.column_text(1);
  p.git_dirty = q.is_null(2) ? -1 : static_cast<int>(q.column_int(2));
  p.compiler = q.column_text(3);
  p.flags = q.column_text(4);
  p.kernel = q.column_text(5);
  p.host = q.column_text(6);
  p.cpu = q.column_text(7);
  return p;
}

}  // namespace sweep::orchestrator
