// `sweep run` under an MPI launcher, in a build without MPI: say how to get one.

#include <ostream>

#include "sweep/orchestrator/mpi/mpi_dispatcher.hpp"

namespace sweep::orchestrator {

int run_study_under_mpi(RunStudyOptions, std::ostream&, std::ostream& err, bool) {
  err << "error: sweep run was started by an MPI launcher (mpirun or srun), but this sweep was "
         "built without MPI, so its ranks cannot share the study. Install Open MPI "
         "(apt-get install libopenmpi-dev openmpi-bin), then configure and build again "
         "(cmake --preset release && cmake --build build); or run `sweep run` without mpirun "
         "to use this machine's threads.\n";
  return 2;
}

}  // namespace sweep::orchestrator
