#include <cstdlib>

#include "sweep/orchestrator/mpi/mpi_dispatcher.hpp"

namespace sweep::orchestrator {

bool launched_by_mpi() {
  // Open MPI's mpirun; PMI (MPICH's hydra, srun --mpi=pmi2); PMIx (srun --mpi=pmix, prterun).
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(name)) return true;
  return false;
}

}  // namespace sweep::orchestrator
