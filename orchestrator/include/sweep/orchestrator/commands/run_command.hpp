#pragma once
// What `sweep run` does, behind its command line (apps/ only parses the arguments and calls
// this). One invocation of `sweep run` is called a session in the code: it runs what is
// left of a study and ends; the next one resumes from the database.
//
// Exit codes: 0 everything done; 1 some runs failed or were blocked; 2 bad input or an
// unusable database (nothing written), or the database failed during the run (a store or
// I/O fault, e.g. SQLite's "disk I/O error" while recording a run: the message names the
// database and SQLite's error); 130 stopped by SIGINT/SIGTERM/SIGHUP (runs checkpointed).

#include <functional>
#include <iosfwd>
#include <memory>
#include <stop_token>
#include <string>
#include <vector>

#include "sweep/orchestrator/store/database_path.hpp"

namespace sweep::orchestrator {

// A database or disk fault during the run exits as bad input does: sweep cannot go on, and
// nothing about the runs is wrong (they stay pending with their checkpoints); 1 is kept
// for runs the physics failed.
constexpr int kExitStoreFault = 2;
constexpr int kExitStopped = 130;

class Dispatcher;
class Store;

/// Runs executed elsewhere than on this process's threads: on MPI worker ranks
/// (mpi_study.hpp). `connect` makes the dispatcher once the database is open; a signal a
/// worker receives requests stop on `stop`, as one this process receives does.
struct RemoteWorkers {
  int slots = 1;            ///< threads' worth of runs at once (all workers together)
  std::string description;  ///< for the first line of the progress display
  std::function<std::unique_ptr<Dispatcher>(Store& store, std::stop_source stop)> connect;
};

struct RunStudyOptions {
  std::string study_file;
  std::string db_path = kDefaultDatabasePath;
  int jobs = 0;                        ///< 0: all cores
  bool dry_run = false;                ///< print the graph and the cost; touch nothing
  bool retry_failed = false;           ///< run failed runs (and their blocked dependants) again
  double checkpoint_interval_s = 300;  ///< wall seconds between checkpoints of a run
  std::vector<std::string> overrides;  ///< --set key=value on the study file (config_overrides.hpp)
  bool dot = false;                    ///< with dry_run: the run graph for Graphviz instead
  int threads_per_run = 0;             ///< > 0: each run gets exactly this many threads
  std::shared_ptr<RemoteWorkers> remote;  ///< set: runs go there instead of to a thread pool
};

int run_study(const RunStudyOptions& options, std::ostream& out, std::ostream& err, bool terminal);

}  // namespace sweep::orchestrator
