#include "sweep/orchestrator/mpi/task_identity.hpp"

#include <stdexcept>

namespace sweep::orchestrator {

void check_task_identity(const RunNode& node, const std::string& parent_run_id) {
  const std::string id = run_identity(node.config, parent_run_id, node.impulse);
  if (id != node.run_id)
    throw std::runtime_error("the task's config hashes to run id " + id + " on this rank, not " +
                             node.run_id +
                             ": the config changed in flight, or the worker rank runs another "
                             "sweep build (" +
                             engine_version() + ")");
}

}  // namespace sweep::orchestrator
