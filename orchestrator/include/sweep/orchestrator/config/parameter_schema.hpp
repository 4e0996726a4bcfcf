#pragma once
// What the JSON Schema says of each key of the parameter tables (parameter_table.hpp) beyond
// its type: a sentence on what it is, and the engine's absolute bounds as JSON Schema
// numbers (minimum/maximum, exclusive or not), the same the engine's validate() checks.
// Bounds relative to another key (h >= d, dt <= t_contact/10, window >= 4 sample intervals)
// cannot be said in JSON Schema (draft 2020-12 compares no two fields): the schema keeps
// their absolute part (h > 0) and states the relative part as an annotation,
// "x-sweep-relative-bound": {"minimum": "d"}, an expression over the resolved keys that
// tests/schema/relative_bounds.py evaluates (docs/studies.md, "Relative bounds").
// tests/schema/schema_bounds.py checks, for every bound, absolute and relative, that a value
// just outside it is refused by the schema (and the annotation) and by `sweep`, and that a
// value just inside is taken by both.

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace sweep::orchestrator {

struct KeySchema {
  std::string description;  ///< what the key is, in a sentence
  std::optional<double> minimum, maximum;
  bool exclusive_minimum = false, exclusive_maximum = false;
  /// The whole allowed range in words where the table's `allowed` is only the start of the
  /// engine's message (packing: "in (0, "): "in (0, 0.9069] (hexagonal packing)"; else "".
  std::string range;
  /// Bounds relative to other keys: JSON Schema's keyword ("minimum", "exclusiveMaximum",
  /// ...) -> an expression in Python syntax over the keys of the same block (a scenario's
  /// and a run's may name the model's as model.d), t_contact = pi sqrt(m/(2 kn)),
  /// time_step (dt, or t_contact/dt_per_contact), pi, floor.
  std::vector<std::pair<std::string, std::string>> relative;
};

/// The blocks of the tables: "model" (parameter_table, per_d spellings included), "run" and
/// "steady_state" (run_control_table), "slurry_run" (slurry_control_table), "drum",
/// "incline_dam" (the scenario tables).
const KeySchema* key_schema(const std::string& block, const std::string& key);

/// The blocks named above, in that order.
const std::vector<std::string>& key_schema_blocks();

}  // namespace sweep::orchestrator
