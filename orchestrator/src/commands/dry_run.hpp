#pragma once
// `sweep run --dry-run`: the study's branches, its cost in agent-steps, the engine's speed
// measured now at each system size, and the wall time that makes at --jobs. Touches nothing.

#include <iosfwd>
#include <string>

namespace sweep::orchestrator {

class RunGraph;
class Study;

/// `jobs`: the --jobs of a local run, or the worker slots of an MPI run (`remote`), which
/// run on other machines' CPUs. `db_path`: read, if it exists, for what is done already and
/// how late finished runs met the steady-state rule.
void print_dry_run(const Study& study, const RunGraph& graph, int jobs, bool remote,
                   std::ostream& out, const std::string& db_path);

}  // namespace sweep::orchestrator
