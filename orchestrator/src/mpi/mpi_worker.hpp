#pragma once
// A worker rank of `sweep run` under MPI: executes the runs rank 0 sends, one at a time,
// until rank 0 says exit (mpi_wire.hpp has the messages). Returns the rank's exit code.

namespace sweep::orchestrator {

int serve_as_worker();

}  // namespace sweep::orchestrator
