#pragma once
// `sweep status`: runs by status, progress and ETA of the studies in a database (apps/ only
// parses the arguments and calls this). The same numbers as JSON for scripts and for
// `sweep serve` (study_status_json).

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>

namespace sweep::orchestrator {

class Store;

/// Runs by status, progress and ETA of every study in the database, or of one; `json`
/// prints one JSON object (study_status_json) instead of lines. Returns the exit code: 0,
/// or 2 for an unusable database or an unknown study.
int show_status(const std::string& db_path, const std::string& study, std::ostream& out,
                std::ostream& err, bool json = false);

/// The status of every study of `store` (or of the one named): {"database", "writer_active",
/// "studies": [{"name", "kind", "runs": {status: count}, "registered" (runs in the
/// database), "planned" (runs of the expanded study file),
/// "dynamic": {"runs", "bound", "noun"}, "at_most", "work": {"done_agent_steps",
/// "left_agent_steps", "left_expected_agent_steps", "left_at_most_agent_steps"},
/// "throughput_agent_steps_per_s",
/// "eta_s", "eta_at_most_s", "registered_at", "updated"}]}. Without a writer, rows left
/// 'running' count as 'pending'. "planned" is null when the stored study cannot be read
/// again (its files moved). "at_most" adds the dynamic runs still to come (a refinement's
/// upper bound) while runs are pending or running; a study with none left is finished and
/// its "at_most" is what it registered. "left_expected_agent_steps" (and "eta_s") add the
/// dynamic runs still to come where they are an expectation (a bisection's probes), not
/// where they are a bound (a refinement's). Times are UTC ISO 8601; "updated" is the last activity
/// (a run started or finished, a checkpoint written, the study registered).
nlohmann::json study_status_json(Store& store, const std::string& db_path,
                                 const std::string& study = "");

}  // namespace sweep::orchestrator
