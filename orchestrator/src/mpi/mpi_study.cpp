// `sweep run` under mpirun or srun, built with MPI: rank 0 runs the study, the other ranks
// serve as workers (mpi_dispatcher.hpp).

#include <mpi.h>

#include <cstdio>
#include <exception>
#include <ostream>

#include "mpi_wire.hpp"
#include "mpi_worker.hpp"
#include "sweep/orchestrator/mpi/mpi_dispatcher.hpp"

namespace sweep::orchestrator {
namespace {

std::string fixed(double x, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, x);
  return text;
}

// Rank 0: the study, with its runs sent to ranks 1..size-1.
int run_on_workers(RunStudyOptions options, int size, std::ostream& out, std::ostream& err,
                   bool terminal) {
  if (options.jobs > 0)
    err << "note: --jobs is ignored under MPI: each of the " << size - 1
        << " worker ranks runs one run at a time with --threads-per-run threads\n";
  const int threads = options.threads_per_run > 0 ? options.threads_per_run : 1;
  options.threads_per_run = threads;
  auto stats = std::make_shared<MpiDispatchStats>();
  auto remote = std::make_shared<RemoteWorkers>();
  remote->slots = (size - 1) * threads;
  remote->description = std::to_string(size - 1) + " MPI worker rank" + (size > 2 ? "s" : "") +
                        " x " + std::to_string(threads) + " thread" + (threads > 1 ? "s" : "") +
                        " per run";
  const double interval = options.checkpoint_interval_s;
  remote->connect = [interval, stats](Store& store, std::stop_source stop) {
    return std::unique_ptr<Dispatcher>(
        std::make_unique<MpiDispatcher>(store, interval, std::move(stop), stats.get()));
  };
  options.remote = remote;
  // mpirun hands ranks a pseudo-terminal even when its own output goes to a file: lines,
  // not the live display, under a launcher.
  (void)terminal;
  const int code = run_study(options, out, err, false);
  if (stats->runs > 0) {
    const double overhead_ms =
        1000 * (stats->round_trip_s - stats->worker_busy_s) / static_cast<double>(stats->runs);
    const double efficiency = stats->session_wall_s > 0
                                  ? stats->worker_busy_s / (stats->workers * stats->session_wall_s)
                                  : 0;
    out << "mpi: " << stats->runs << " runs on " << stats->workers << " worker rank"
        << (stats->workers > 1 ? "s" : "") << "; dispatch overhead " << fixed(overhead_ms, 2)
        << " ms per run (round trip at rank 0 minus the worker's time in the run); workers "
           "busy "
        << fixed(100 * efficiency, 1) << "% of " << fixed(stats->session_wall_s, 2) << " s wall; "
        << stats->checkpoints << " checkpoints streamed\n";
  }
  return code;
}

}  // namespace

int run_study_under_mpi(RunStudyOptions options, std::ostream& out, std::ostream& err,
                        bool terminal) {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int code = 0;
  try {
    if (rank != 0) {
      code = serve_as_worker();
    } else if (size == 1) {
      err << "note: one MPI rank, so no worker ranks: the runs go to this process's threads\n";
      code = run_study(options, out, err, terminal);
    } else {
      code = run_on_workers(options, size, out, err, terminal);
      for (int worker = 1; worker < size; ++worker)
        mpi_wire::send(worker, mpi_wire::Tag::exit, nlohmann::json::object());
    }
  } catch (const std::exception& error) {
    err << "error: MPI rank " << rank << ": " << error.what() << "\n";
    err.flush();
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  out.flush();
  MPI_Finalize();
  return code;
}

}  // namespace sweep::orchestrator
