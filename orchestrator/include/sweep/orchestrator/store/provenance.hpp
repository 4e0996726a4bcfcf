#pragma once
// Where a run's numbers came from: the build (git revision, compiler and flags), the crowd
// kernel's variant this process runs, the host and its CPU. Stored per finished run
// (`run_provenance`), printed by `sweep --version`. Only the kernel variant can change
// results, and it enters a run's id (kernel_variant.hpp); the rest is for the record.

#include <string>

namespace sweep::orchestrator {

struct Provenance {
  std::string sweep_version;  ///< the project's version and the engine's (engine_version())
  std::string git_revision;   ///< commit the build was made from, "unknown" without git
  int git_dirty = -1;         ///< 1: tracked files differed from it; 0: clean; -1: unknown
  std::string compiler;       ///< "GNU 12.2.0"
  std::string flags;          ///< build type and compile options
  std::string kernel;         ///< engine::kernel_variant()
  std::string host;           ///< gethostname()
  std::string cpu;            ///< /proc/cpuinfo's model name, "unknown" where there is none
};

/// This process's provenance (computed once).
const Provenance& this_provenance();

/// Lines for `sweep --version`: "sweep 0.1.0 (...)", then one "key: value" per field.
std::string provenance_text(const Provenance& provenance);

}  // namespace sweep::orchestrator
