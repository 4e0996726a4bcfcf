#pragma once
// The JSON run configuration shared by `sweep simulate` and study files:
//   {"model": {physical parameters, flat, docs/model.md "Notation and units" names}, "run": {run
//   control}}
// or, for a passive slurry (thesis ch. 4), with a "scenario" that names its geometry:
//   {"model": {...}, "scenario": {"kind": "drum" | "incline_dam", ...}, "run": {...}}
// Parsed into the engine's typed parameters, with errors that name the file, the JSON path
// of the field and what is allowed (json_input.hpp).

#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "sweep/engine/parameters.hpp"
#include "sweep/engine/run_protocol.hpp"
#include "sweep/engine/slurry.hpp"
#include "sweep/orchestrator/config/json_input.hpp"

namespace sweep::orchestrator {

/// A slurry run's scenario and run control (SlurryRun's inputs besides the model).
struct SlurryConfig {
  engine::SlurryScenario scenario;
  engine::SlurryControl control;
};

/// A run's kind; a slurry's is named in configs ("kind") and in the database
/// (slurry_runs.scenario) as "drum" or "incline_dam".
enum class ScenarioKind { crowd, drum, incline_dam };
/// The kind of that name ("" for a crowd); nullopt for an unknown name.
std::optional<ScenarioKind> scenario_kind_named(const std::string& name);
/// "drum", "incline_dam", or "" for a crowd.
std::string scenario_kind_name(ScenarioKind kind);

/// A crowd in its circular arena (RunConfig::sim.arena) and its run control.
struct CrowdScenario {
  engine::RunControl control;
};

/// What a run simulates: a crowd, or a slurry (a drum or an incline dam).
using RunScenario = std::variant<CrowdScenario, SlurryConfig>;

struct RunConfig {
  /// Crowd runs: everything but the run control. Slurry runs: the model (slurry_model()
  /// defaults) and the time step; their geometry, grains and seed are in the scenario.
  engine::SimulationParams sim;
  RunScenario scenario;

  bool is_slurry() const { return std::holds_alternative<SlurryConfig>(scenario); }
  ScenarioKind kind() const;
  /// The slurry's scenario and control; nullptr for a crowd run.
  const SlurryConfig* slurry() const { return std::get_if<SlurryConfig>(&scenario); }
  /// A crowd run's control (std::bad_variant_access for a slurry run).
  const engine::RunControl& control() const { return std::get<CrowdScenario>(scenario).control; }
  engine::RunControl& control() { return std::get<CrowdScenario>(scenario).control; }

  /// Particles simulated: the arena's agents, or the slurry's grains (slurry_grain_count).
  int particle_count() const;
  /// Steps between refreshes of v_c (the second clock): a crowd's, or a slurry run's.
  int crowd_interval() const {
    return slurry() ? slurry()->control.crowd_interval : sim.crowd_interval;
  }
  /// The arena's or the drum's radius [m]; none on the incline.
  std::optional<double> radius() const;
  /// Seed of the initial state (the arena's or the scenario's).
  std::uint64_t seed() const;
};

/// Keys accepted in "model" and "run" (for the docs and for suggestions).
const std::vector<std::string>& model_keys();
const std::vector<std::string>& run_keys();
/// The same for slurry runs: the force law's keys, SlurryControl's fields, and per
/// scenario kind ("drum", "incline_dam") the fields of DrumParams / InclineDamParams.
const std::vector<std::string>& slurry_model_keys();
const std::vector<std::string>& slurry_run_keys();
const std::vector<std::string>& scenario_kinds();
const std::vector<std::string>& scenario_keys(const std::string& kind);

/// Grains of a slurry run: the drum's grain_count(), or the released layer's estimate
/// packing 0.82 x h x length / (pi d^2 / 4) for the incline (its state is not built here).
int slurry_grain_count(const engine::ModelParams& model, const SlurryConfig& slurry);

/// Parses a run config object found at `json_path` inside `file`. Missing keys take the
/// defaults of the engine's structs; engine validation errors become ConfigErrors.
RunConfig parse_run_config(const nlohmann::json& config, const std::string& file,
                           const std::string& json_path = "");
/// Parses a canonical config as stored or sent (runs.config_json, an MPI task): the same
/// rules, except that a drum's may hold fill and packing beside the resolved grain count N,
/// as canonical_json writes it; user input giving N with fill or packing is refused.
RunConfig parse_canonical_config(const nlohmann::json& config, const std::string& file,
                                 const std::string& json_path = "");
/// Reads and parses a run config file.
RunConfig load_run_config(const std::string& file);

/// Fully resolved parameters (defaults applied, R and N derived), keys sorted: the identity
/// of a run's physics, to be hashed. A slurry config adds "scenario" (resolved: grain
/// count, wall spacing) and its own "run"; it parses back to the same config.
nlohmann::json canonical_json(const RunConfig& config);

}  // namespace sweep::orchestrator
