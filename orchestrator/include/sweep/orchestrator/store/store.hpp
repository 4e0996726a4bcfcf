#pragma once
// The results database (SQLite, WAL): studies, runs with their parameters and status, every
// run's results, time series, profiles, histograms, MSD, final states, in-flight
// checkpoints and bisection probes, slurry runs and their profiles; views for hysteresis
// loops, critical points, phase maps, impulse thresholds, drum regimes and dam Froude numbers. The
// schema and its migrations are in store_schema.cpp, the views in store_views.cpp, the tables'
// columns in orchestrator/README.md.
//
// One connection, one writer: every method takes the store's mutex, and each finished run
// is written in one transaction (all of it, or none of it after a crash).

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sweep/engine/particle_state.hpp"
#include "sweep/engine/run_protocol.hpp"
#include "sweep/engine/slurry.hpp"
#include "sweep/orchestrator/graph/run_graph.hpp"
#include "sweep/orchestrator/graph/run_result.hpp"
#include "sweep/orchestrator/store/provenance.hpp"
#include "sweep/orchestrator/store/store_error.hpp"
#include "sweep/orchestrator/store/store_schema.hpp"
#include "sweep/orchestrator/studies/study.hpp"

namespace sweep::orchestrator {

enum class RunStatus { pending, running, done, failed, blocked };
std::string status_name(RunStatus status);
RunStatus status_from_name(const std::string& name);

/// One frame of a run's trajectory (its config's frame_interval).
struct StoredFrame {
  std::int64_t frame = 0;  ///< k: the first sample at or after k x frame_interval
  engine::ParticleState state;
};

/// A query's answer, every value as text (nullopt for NULL, "<blob N bytes>" for blobs).
struct QueryTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::optional<std::string>>> rows;
};

struct InFlightCheckpoint {
  std::vector<std::uint8_t> blob;  ///< the engine's bytes (the store's seal checked and removed)
  double wall_s = 0;               ///< wall time the run had used when it was written
  std::string damage;              ///< why the stored bytes cannot be used (blob empty), or ""
};

/// Per study: runs by status and the sums an ETA needs.
struct StudyProgress {
  std::string name, kind, updated;
  std::map<std::string, long> runs_by_status;  ///< status name -> runs
  long total = 0;
  double remaining_particle_steps = 0;  ///< estimated, over runs not done
  double done_particle_steps = 0;       ///< measured, over done runs
  double done_wall_s = 0;               ///< summed wall time of done runs
  double done_thread_s = 0;             ///< wall time x threads of done runs
};

/// How a run finished, besides its results: what the store records with them.
struct FinishedRun {
  const RunNode& node;
  double wall_s = 0;  ///< wall time over all sessions of the run
  int threads = 1;
  OutputOptions output;          ///< the series and profiles to keep
  bool keep_final_state = true;  ///< false: the study keeps no state of this run
  std::optional<ProbeOutcome> probe = std::nullopt;  ///< set for a bisection probe
};

class Store {
 public:
  enum class Access { read_write, read_only };

  /// read_write creates the file (and its folder) and the schema if missing, and refuses a
  /// damaged file (PRAGMA quick_check, with a pointer to `sqlite3 .recover`); read_only never
  /// creates or writes anything, and its connection reads only whatever SQL it is given
  /// (SqliteConnection::allow_reads_only); on a folder it cannot write (read-only storage)
  /// with no WAL file to replay it opens the file as immutable. Throws StoreError for a
  /// missing, unwritable or corrupt file.
  Store(const std::string& path, Access access);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  const std::string& path() const;

  /// The end of a writing session: the file goes back to rollback-journal mode (one
  /// self-contained file, which readers on read-only storage can open); skipped while a
  /// reader holds it. The next read_write open turns WAL on again.
  void finish_writing();

  // ---- the writer's side (`sweep run`) ----
  /// Records the study and all of the graph's runs (new ones as pending) in one transaction;
  /// the study's membership is replaced by this graph's runs.
  void register_study(const StudyDefinition& study, const RunGraph& graph);
  /// Adds runs created later (bisection probes) to the study.
  void add_runs(const StudyDefinition& study, const RunGraph& graph,
                const std::vector<std::size_t>& indices);

  std::optional<RunStatus> status(const std::string& run_id);
  void set_status(const std::string& run_id, RunStatus status, const std::string& reason = "");
  void mark_running(const std::string& run_id, int threads);
  void save_checkpoint(const std::string& run_id, const std::vector<std::uint8_t>& blob,
                       double sim_time_s, double wall_s);
  std::optional<InFlightCheckpoint> checkpoint(const std::string& run_id);

  /// The whole of a finished run, crowd or slurry, in one transaction: status, results
  /// (crowd: results; slurry: slurry_results), the series and profiles the output options
  /// ask for, the final state when kept, the probe outcome (bisection probes); drops the
  /// checkpoint.
  void record(const FinishedRun& run, const AnyRunResult& result);
  /// Marks a run failed and drops its checkpoint (a retry starts afresh).
  void record_failed(const std::string& run_id, const std::string& reason, double wall_s);

  /// Throws DamagedBlobError when the stored state's checksum or format does not hold.
  std::optional<engine::ParticleState> final_state(const std::string& run_id);
  std::optional<RunSummary> summary(const std::string& run_id);
  /// The config of a done run that has a final state (a base for another study).
  std::optional<RunConfig> done_run_config(const std::string& run_id);
  std::vector<ProbeRecord> probes(const std::string& study);

  // ---- trajectories and provenance (store_frames.cpp) ----
  /// Keeps frame `frame` of a run in flight (replacing one of that number: a resumed run
  /// takes the frames after its checkpoint again, bit for bit the same).
  void save_frame(const std::string& run_id, std::int64_t frame,
                  const engine::ParticleState& state);
  /// The frames of a run, in order.
  std::vector<StoredFrame> frames(const std::string& run_id);
  /// The number of the last frame kept of a run, -1 if none.
  std::int64_t last_frame(const std::string& run_id);
  /// The run whose id is `id_or_prefix` or starts with it; throws StoreError naming the
  /// database for none or several.
  std::string resolve_run_id(const std::string& id_or_prefix);
  /// The config a run was registered with (any status).
  std::optional<RunConfig> run_config(const std::string& run_id);
  /// The build a finished run came from (provenance.hpp), nullopt for a run of before.
  std::optional<Provenance> provenance(const std::string& run_id);

  // ---- the reader's side ----
  /// One SQL statement; its rows as text.
  QueryTable query(const std::string& sql);
  /// One SQL statement, its rows handed over one at a time as they come (nothing of the
  /// answer held here): `on_columns` once, then `on_row` per row.
  void query(const std::string& sql,
             const std::function<void(const std::vector<std::string>&)>& on_columns,
             const std::function<void(const std::vector<std::optional<std::string>>&)>& on_row);
  /// Statements running `seconds` from now are interrupted (a StoreError); 0: no limit.
  void set_query_timeout(double seconds);
  /// All studies, or the one named (empty if unknown).
  std::vector<StudyProgress> progress(const std::string& study = "");
  /// How late the finished steady-state crowd runs met the rule: their agent-steps over
  /// the first-chance agent-steps estimated when they were recorded, summed over the runs
  /// of `study` (all studies' runs if empty). For the dry run's estimate.
  struct SteadyStateLateness {
    long runs = 0;
    double factor = 1;  ///< SUM(steps N) / SUM(est_particle_steps); 1 when runs == 0
  };
  SteadyStateLateness steady_state_lateness(const std::string& study = "");
  /// "ok" or SQLite's list of problems.
  std::string integrity_check();
  /// The same from PRAGMA quick_check (the pages' structure; seconds on a large file).
  std::string quick_check();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sweep::orchestrator
