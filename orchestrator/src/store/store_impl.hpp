#pragma once
// Shared by the store's files (store.cpp: opening, statuses, checkpoints, reading;
// store_schema.cpp: tables and migrations; store_views.cpp: the views; store_runs.cpp:
// registration; store_crowd_records.cpp and store_slurry_records.cpp: finished runs).

#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "sweep/engine/particle_state.hpp"
#include "sweep/orchestrator/store/sqlite_connection.hpp"
#include "sweep/orchestrator/store/store.hpp"

namespace sweep::orchestrator {

struct Store::Impl {
  std::mutex mutex;
  std::unique_ptr<SqliteConnection> db;
  std::string path;
};

namespace store_detail {

/// SQL for the current time, as the store writes it.
inline constexpr const char* kNow = "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')";

inline std::optional<double> finite(double x) {
  return std::isfinite(x) ? std::optional(x) : std::nullopt;
}

/// The state a run ended in, in the checkpoint encoding (later runs start from it).
void insert_final_state(SqliteConnection& db, const std::string& run_id,
                        const engine::ParticleState& state);
/// The build that finished a run (this process's provenance), in run_provenance.
void insert_provenance(SqliteConnection& db, const std::string& run_id);
/// Drops a finished run's in-flight checkpoint.
void delete_checkpoint(SqliteConnection& db, const std::string& run_id);

/// A finished crowd run's rows (inside the caller's transaction).
void record_crowd(SqliteConnection& db, const FinishedRun& run, const engine::RunResult& result);
/// A finished slurry run's rows; `drum` tells its scenario.
void record_slurry(SqliteConnection& db, const FinishedRun& run, const engine::SlurryResult& result,
                   bool drum);

/// A slurry run's row of slurry_runs (at registration).
void insert_slurry_run(SqliteConnection& db, const RunNode& node);

}  // namespace store_detail
}  // namespace sweep::orchestrator
