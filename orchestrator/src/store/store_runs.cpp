// Registration: a study and its runs (parameters in the columns the parameter table
// names), study membership, impulse probes; a slurry run's scenario row too.

#include "store_impl.hpp"
#include "sweep/orchestrator/config/parameter_table.hpp"
#include "sweep/orchestrator/graph/cost_estimate.hpp"

namespace sweep::orchestrator {
namespace {

using store_detail::kNow;

std::string start_kind(const RunNode& node) {
  if (node.impulse) return "impulse";
  return node.parent ? "parent" : "fresh";
}

// Named parameters, one per column; the parameters' columns from the table.
std::string runs_insert_sql() {
  std::string columns = "run_id, study, parent_run_id, status, start, direction, branch";
  std::string values = ":run_id, :study, :parent_run_id, 'pending', :start, :direction, :branch";
  for (const std::string& column : parameter_column_names()) {
    columns += ", " + column;
    values += ", :" + column;
  }
  columns += ", config_json, engine_version, est_particle_steps, created";
  values += ", :config_json, :engine_version, :est_particle_steps, " + std::string(kNow);
  return "INSERT OR IGNORE INTO runs (" + columns + ") VALUES (" + values + ")";
}

void insert_runs(SqliteConnection& db, const StudyDefinition& study, const RunGraph& graph,
                 const std::vector<std::size_t>& indices) {
  SqliteStatement run = db.prepare(runs_insert_sql());
  SqliteStatement member = db.prepare(
      "INSERT OR REPLACE INTO study_runs (study, run_id, branch, direction, position) "
      "VALUES (?1, ?2, ?3, ?4, ?5)");
  SqliteStatement probe = db.prepare(R"sql(
    INSERT OR IGNORE INTO probes (run_id, study, search, direction, mode, r0_over_R, x0_over_R,
      y0_over_R, u, fraction, base_run_id)
    VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11))sql");
  const std::string version = engine_version();
  for (std::size_t index : indices) {
    const RunNode& node = graph.node(index);
    if (node.external) continue;
    const std::string parent = node.parent ? graph.node(*node.parent).run_id : "";
    run.bind(":run_id", node.run_id)
        .bind(":study", study.name)
        .bind_or_null(run.parameter(":parent_run_id"), parent)
        .bind(":start", start_kind(node))
        .bind_or_null(run.parameter(":direction"), node.direction)
        .bind_or_null(run.parameter(":branch"), node.branch)
        .bind(":config_json", canonical_json(node.config).dump())
        .bind(":engine_version", version)
        .bind(":est_particle_steps", run_cost(node.config).expected_particle_steps());
    for (const auto& [column, value] : parameter_columns(node.config)) {
      const int index = run.parameter(":" + column);
      if (const auto* i = std::get_if<std::int64_t>(&value))
        run.bind(index, *i);
      else if (const auto* x = std::get_if<double>(&value))
        run.bind(index, *x);
      else
        run.bind_null(index);
    }
    run.run();
    member.bind(1, study.name)
        .bind(2, node.run_id)
        .bind_or_null(3, node.branch)
        .bind_or_null(4, node.direction)
        .bind(5, node.position);
    member.run();
    if (node.config.is_slurry()) store_detail::insert_slurry_run(db, node);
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

}  // namespace sweep::orchestrator
