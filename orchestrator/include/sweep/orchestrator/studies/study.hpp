#pragma once
// What every study kind shares: the parsed common part of a study file, and the interface
// through which the scheduler drives a study (static expansion, then dynamic runs).

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sweep/orchestrator/config/run_config.hpp"
#include "sweep/orchestrator/graph/run_graph.hpp"
#include "sweep/orchestrator/graph/run_result.hpp"

namespace sweep::orchestrator {

/// Which per-run data go to the database. Final states that later runs start from are
/// always kept.
struct OutputOptions {
  bool samples = true;
  bool profiles = true;
  bool histograms = true;
  bool msd = true;
  bool final_states = true;
};

/// The common part of a study file, validated.
struct StudyDefinition {
  std::string name;
  std::string kind;
  std::string description;
  std::string file;                  ///< path it was read from (for messages)
  nlohmann::json document;           ///< the study file as read
  nlohmann::json base;               ///< {"model": ..., "run": ..., "scenario": ...} as written
  RunConfig base_config;             ///< `base` parsed and validated
  std::vector<std::uint64_t> seeds;  ///< replicas; each gives its own copy of the runs
  bool seeds_given = false;          ///< false: the base config's seed, not overridden
  OutputOptions output;
};

/// Keys every study file may hold, whatever its kind.
const std::vector<std::string>& common_study_keys();

/// Parses name, kind, description, model, run, seeds and output. `kind_keys` are the keys
/// the kind adds; any other key is rejected with the closest known one suggested. A
/// "scenario" (a slurry study) is one of them for grid studies only.
StudyDefinition parse_study_definition(const nlohmann::json& document, const std::string& file,
                                       const std::vector<std::string>& kind_keys);

/// One model (or scenario) key of the base config replaced by a swept value.
struct ModelOverride {
  std::string key;  ///< model key, e.g. "Cv" or "R_over_d", or a scenario key ("rpm")
  nlohmann::json value;
  std::string json_path;          ///< where the value came from, for messages
  std::string section = "model";  ///< "model" or "scenario": the object `key` belongs to
};

/// The base config with `overrides` applied, parsed and validated by the same rules as
/// `sweep simulate`; an error names the JSON path of the override that caused it.
RunConfig derive_config(const StudyDefinition& study, const std::vector<ModelOverride>& overrides);

/// Overrides for replica `seed` (none when the study gives no seeds).
std::vector<ModelOverride> seed_override(const StudyDefinition& study, std::uint64_t seed,
                                         std::size_t seed_index);

/// How a bisection probe came out, as stored beside it.
struct ProbeOutcome {
  bool ordered = false;       ///< Vavg at or above the study's ordered threshold
  bool transitioned = false;  ///< the impulse changed the state (the bisection's yes)
};

/// A probe recorded by an earlier session, for dynamic studies to pick up on resume.
struct ProbeRecord {
  std::string run_id;
  std::string search;
  double fraction = 0;
};

/// A finished run of another study, looked up by run_id (nullopt: unknown or not done).
using ExternalRunLookup = std::function<std::optional<RunConfig>(const std::string& run_id)>;

class Study {
 public:
  explicit Study(StudyDefinition definition) : definition_(std::move(definition)) {}
  virtual ~Study() = default;
  Study(const Study&) = delete;
  Study& operator=(const Study&) = delete;

  const StudyDefinition& definition() const { return definition_; }

  /// The runs known before anything ran (all of them except bisection probes). Throws
  /// ConfigError for parameters the engine rejects.
  virtual RunGraph expand(const ExternalRunLookup& external) const = 0;
  /// Run_ids of other studies this one starts from (checked before anything is written).
  virtual std::vector<std::string> external_run_ids() const { return {}; }

  /// Re-adds the dynamic runs an earlier session created.
  virtual void restore(RunGraph&, const std::vector<ProbeRecord>&) {}
  /// A run of the graph is done (this session or an earlier one), in graph order.
  virtual void on_run_done(const RunGraph&, std::size_t, const RunSummary&) {}
  /// A run failed or was blocked.
  virtual void on_run_failed(const RunGraph&, std::size_t) {}
  /// With `idle` workers free and nothing else ready: adds runs to the graph and returns
  /// their indices (empty: nothing more to add now).
  virtual std::vector<std::size_t> propose(RunGraph&, int /*idle*/) { return {}; }
  /// The outcome to store beside a probe's results (nullopt for ordinary runs).
  virtual std::optional<ProbeOutcome> probe_outcome(const RunGraph&, std::size_t,
                                                    const RunSummary&) const {
    return std::nullopt;
  }
  /// Dynamic runs a dry run should expect beyond the graph, with the config of each.
  struct DynamicEstimate {
    std::size_t runs = 0;
    std::vector<RunConfig> configs;  ///< one config per run (its cost)
    std::string explanation;
    std::string noun = "probes";     ///< what they are, for the dry run and the log
    std::string bound = "expected";  ///< "expected" or "at most" (an upper bound)
    std::size_t rounds = 0;          ///< runs in sequence after the longest chain (its time adds)
  };
  virtual DynamicEstimate dynamic_estimate(const RunGraph&) const { return {}; }
  /// Lines for the end of a session (e.g. the critical fractions found).
  virtual std::vector<std::string> report() const { return {}; }

 private:
  StudyDefinition definition_;
};

}  // namespace sweep::orchestrator
