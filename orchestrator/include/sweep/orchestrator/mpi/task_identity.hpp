#pragma once
// A worker rank runs a task only when the config that arrived hashes to the run id rank 0
// sent: a config altered in flight, or a rank running another sweep build (other numbers),
// is refused before anything runs.

#include <string>

#include "sweep/orchestrator/graph/run_graph.hpp"

namespace sweep::orchestrator {

/// Throws std::runtime_error naming both ids when `node`'s config, `parent_run_id` and
/// impulse do not hash to `node.run_id`.
void check_task_identity(const RunNode& node, const std::string& parent_run_id);

}  // namespace sweep::orchestrator
