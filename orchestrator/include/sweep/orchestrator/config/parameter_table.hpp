#pragma once
// The run parameters a config's "model" block sets, each declared once: its JSON key (also
// its grid axis and its `runs` column), unit, default (the engine struct's), allowed range,
// other spelling (X_over_d), and how it enters the canonical JSON (the run id's hash input)
// and the database. run_config.cpp parses with it, grid_study.cpp takes its axes from it,
// the store names its columns and SQL parameters (:Cv etc.) after it.
//
// A second table, run_control_table(), declares a crowd run's "run" block the same way
// (engine::RunControl: JSON path, unit, type, allowed, default, canonical entry, and the name
// engine::validate() reports, mapped back to the JSON path); run_config.cpp parses that block,
// names its keys and writes its canonical "run" object from it. A third,
// slurry_control_table(), declares a slurry run's "run" block (engine::SlurryControl) alike,
// and drum_table() / incline_dam_table() the "scenario" keys of each kind ("kind" itself and
// the drum's rpm-or-Fr requirement are parsed beside them).

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

#include "sweep/engine/parameters.hpp"
#include "sweep/engine/run_protocol.hpp"
#include "sweep/engine/slurry.hpp"

namespace sweep::orchestrator {

struct RunConfig;

/// The largest seed: 2^53, so that every seed is exact as a JSON double, in config_json and
/// in `runs.seed`, and two seeds never give one run.
constexpr std::int64_t kMaxSeed = std::int64_t{1} << 53;
/// At most this many profile or histogram bins, and MSD frames, per run.
constexpr std::int64_t kMaxBins = 10000;
constexpr std::int64_t kMaxMsdFrames = 10000;

enum class ParameterType {
  real,     ///< a finite number
  whole,    ///< a whole number within [min_whole, max_whole]
  boolean,  ///< true or false
  vector2,  ///< [x, y]
};

/// A value for a `runs` column: NULL, INTEGER or REAL.
using ColumnValue = std::variant<std::monostate, std::int64_t, double>;

struct Parameter {
  std::string name;  ///< JSON key in "model", grid axis key, `runs` column when stored
  std::string unit;  ///< "" for numbers without one
  ParameterType type = ParameterType::real;
  /// What is allowed, as a user reads it ("> 0", "in [0, 700]", ">= d"); the engine's
  /// validate() enforces the physics of it, the parser the whole-number bounds below.
  std::string allowed;
  std::int64_t min_whole = 0, max_whole = INT64_MAX;  ///< whole numbers only
  bool positive_when_given = false;    ///< given explicitly it must be > 0 (0 means derived)
  std::string per_d;                   ///< the same parameter in units of d ("R_over_d"), or ""
  std::string per_d_column;            ///< `runs` column holding per_d, or ""
  std::string exclusive_with;          ///< another key that sets the same thing ("density")
  bool default_scales_with_d = false;  ///< default = struct default / struct d x given d
  bool stored = false;                 ///< has a `runs` column named `name`
  bool axis = false;                   ///< may be a grid axis
  bool chainable = false;              ///< runs along it may start from each other's state
  bool slurry = false;                 ///< also in a slurry run's "model" block
  bool crowd = true;                   ///< in a crowd run's "model" block (false: slurry only)

  /// The parameter's value in the engine's parameters (as JSON of its type).
  std::function<nlohmann::json(const engine::SimulationParams&)> get;
  std::function<void(engine::SimulationParams&, const nlohmann::json&)> set;
  /// Its entry in a crowd run's canonical JSON, resolved; null to leave it out.
  std::function<nlohmann::json(const engine::SimulationParams&)> canonical;
  /// Its `runs` column value (and per_d's: value / d).
  std::function<ColumnValue(const RunConfig&)> column;
};

/// Every parameter of a crowd run's "model" block, in the order of docs/model.md's table.
const std::vector<Parameter>& parameter_table();
/// The entry named `key` (or whose per_d is `key`), nullptr if none.
const Parameter* find_parameter(const std::string& key);

/// Keys of the table, each followed by its per_d spelling; `keep` picks the entries.
std::vector<std::string> parameter_keys(const std::function<bool(const Parameter&)>& keep);

/// The other key giving the same parameter (h <-> h_over_d, N <-> density, ...), or "".
std::string alternative_parameter_key(const std::string& key);

/// `runs` columns from the table: name and value, in table order (per_d after its entry).
std::vector<std::pair<std::string, ColumnValue>> parameter_columns(const RunConfig& config);
/// The column names alone (for the schema and the INSERT).
std::vector<std::string> parameter_column_names();

/// A key of a crowd run's "run" block (engine::RunControl). The steady-state rule nests:
/// its keys sit in "steady_state", which may instead be true or false (wait or not); that
/// choice is the one special case, handled where the block is parsed and written.
struct RunControlParameter {
  std::string path;   ///< under "run": "sample_interval", "steady_state/window"
  std::string group;  ///< "" for the "run" object itself, else the nested object's key
  std::string key;    ///< the key within its object
  std::string unit;   ///< "" for numbers without one
  ParameterType type = ParameterType::real;  ///< real or whole
  /// What is allowed, worded as engine::validate(RunControl) says it after "must be ".
  std::string allowed;
  std::int64_t min_whole = 0, max_whole = INT32_MAX;  ///< whole numbers only
  std::string engine_name;  ///< the name engine::validate() reports ("steady.window")

  std::function<nlohmann::json(const engine::RunControl&)> get;
  std::function<void(engine::RunControl&, const nlohmann::json&)> set;
  /// Its entry in the canonical "run" object (in `group`'s object when it has one; that
  /// object is `false` when the run does not wait for a steady state).
  std::function<nlohmann::json(const engine::RunControl&)> canonical;
};

/// Every key of a crowd run's "run" block, in the order of docs/studies.md.
const std::vector<RunControlParameter>& run_control_table();
/// Keys of the objects in "run": group "" gives the run object's own (a nested group once,
/// by its name), group "steady_state" the rule's.
std::vector<std::string> run_control_keys(const std::string& group);
/// The entry engine::validate(RunControl) names `engine_name`, nullptr if none.
const RunControlParameter* find_run_control_parameter(const std::string& engine_name);

/// A key of a slurry run's "run" block (engine::SlurryControl); its JSON key is also the
/// name engine::validate(SlurryControl, model) reports.
struct SlurryControlParameter {
  std::string key;
  std::string unit;                          ///< "" for numbers without one
  ParameterType type = ParameterType::real;  ///< real, whole or boolean
  /// What is allowed, worded as engine::validate() says it after "must be ".
  std::string allowed;
  std::int64_t min_whole = 0, max_whole = INT32_MAX;  ///< whole numbers only
  bool positive_when_given = false;  ///< given explicitly it must be > 0 (0 means derived)
  std::string exclusive_with;        ///< another key that sets the same thing, or ""
  /// The one scenario kind whose runs take it ("drum": the windows in turns, "incline_dam":
  /// in seconds), or "" for both; only that kind's runs have it in their canonical JSON.
  std::string scenario;

  std::function<nlohmann::json(const engine::SlurryControl&)> get;
  std::function<void(engine::SlurryControl&, const nlohmann::json&)> set;
  /// Its entry in the canonical "run" object, resolved (dt from dt_per_contact, the bins of
  /// the run's scenario only); null to leave it out.
  std::function<nlohmann::json(const RunConfig&)> canonical;
};

/// Every key of a slurry run's "run" block, in the order of docs/studies.md.
const std::vector<SlurryControlParameter>& slurry_control_table();

/// A key of a slurry run's "scenario" block (engine::DrumParams or InclineDamParams); its
/// JSON key is also the name the engine's validate() reports.
template <typename Scenario>
struct ScenarioParameter {
  std::string key;
  std::string unit;                          ///< "" for numbers without one
  ParameterType type = ParameterType::real;  ///< real or whole
  /// What is allowed, worded as the engine's validate() begins it after "must be ".
  std::string allowed;
  std::int64_t min_whole = 0, max_whole = INT32_MAX;  ///< whole numbers only
  bool positive_when_given = false;                   ///< given explicitly it must be > 0
  std::string exclusive_with;  ///< another key that sets the same thing, or ""

  std::function<nlohmann::json(const Scenario&)> get;
  std::function<void(Scenario&, const nlohmann::json&)> set;
  /// Its entry in the canonical "scenario" object, resolved (N from fill, wall_spacing 0 as
  /// d/2, the drum's speed as given); null to leave it out.
  std::function<nlohmann::json(const Scenario&, const engine::ModelParams&)> canonical;
};

/// The "scenario" keys of a drum, then of an incline_dam, besides "kind".
const std::vector<ScenarioParameter<engine::DrumParams>>& drum_table();
const std::vector<ScenarioParameter<engine::InclineDamParams>>& incline_dam_table();

}  // namespace sweep::orchestrator
