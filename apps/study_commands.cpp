// `sweep run`, `sweep status`, `sweep query`: parse the options, call the orchestrator
// (orchestrator/src/commands/ does the work).

#include <unistd.h>

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "sweep/orchestrator/commands/query_command.hpp"
#include "sweep/orchestrator/commands/run_command.hpp"
#include "sweep/orchestrator/commands/status_command.hpp"
#include "sweep/orchestrator/mpi/mpi_dispatcher.hpp"

namespace sweep::apps {
namespace {

const char* kDefaultDb = orchestrator::kDefaultDatabasePath;

// main() turns a RuntimeError into the exit code; 0 needs no throw.
void exit_with(int code) {
  if (code != 0) throw CLI::RuntimeError(code);
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto options = std::make_shared<orchestrator::RunStudyOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Run a study (studies/*.json) into the database; resumes where it stopped");
  cmd->add_option("study", options->study_file, "Study file (JSON)")->required();
  cmd->add_option("--db", options->db_path, "Results database")->capture_default_str();
  cmd->add_option("--jobs,-j", options->jobs, "Worker threads (default: all cores)")
      ->check(whole_in(1, kMaxThreads));
  cmd->add_option("--threads-per-run", options->threads_per_run,
                  "Threads of each run (under mpirun/srun: of each worker rank; default 1); "
                  "without it, free threads are shared out among the runs")
      ->check(whole_in(1, kMaxThreads));
  cmd->add_flag("--dry-run", options->dry_run,
                "Print the run graph and the estimated cost; run nothing, write nothing");
  cmd->add_flag("--dot", options->dot,
                "With --dry-run: print the run graph for Graphviz (sweep run S --dry-run --dot | "
                "dot -Tsvg > graph.svg)")
      ->needs("--dry-run");
  cmd->add_option("--set", options->overrides,
                  "Change the study file as read: key=value, e.g. --set model.Cv=12 --set "
                  "run.frame_interval=5 (JSON values; checked like the file's)")
      ->allow_extra_args(false);
  cmd->add_flag("--retry-failed", options->retry_failed,
                "Run failed runs (and the runs they blocked) again");
  cmd->add_option("--checkpoint-interval", options->checkpoint_interval_s,
                  "Wall seconds between checkpoints of a run in flight")
      ->check(positive_seconds())
      ->capture_default_str();
  cmd->callback([options] {
    const bool terminal = isatty(STDOUT_FILENO);
    exit_with(orchestrator::launched_by_mpi()
                  ? orchestrator::run_study_under_mpi(*options, std::cout, std::cerr, terminal)
                  : orchestrator::run_study(*options, std::cout, std::cerr, terminal));
  });
}

void add_status_command(CLI::App& app) {
  auto db = std::make_shared<std::string>(kDefaultDb);
  auto study = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("status", "Runs by status, progress and ETA per study");
  cmd->add_option("study", *study, "Only this study (its name)");
  cmd->add_option("--db", *db, "Results database")->capture_default_str();
  cmd->add_flag("--json", *json,
                "One JSON object: per study the runs by status, planned and at-most totals, "
                "work done and left, ETA, last activity, whether a writer is active");
  cmd->callback([db, study, json] {
    exit_with(orchestrator::show_status(*db, *study, std::cout, std::cerr, *json));
  });
}

void add_query_command(CLI::App& app) {
  auto db = std::make_shared<std::string>(kDefaultDb);
  auto sql = std::make_shared<std::string>();
  auto csv = std::make_shared<bool>(false);
  auto timeout = std::make_shared<double>(0);
  CLI::App* cmd = app.add_subcommand(
      "query", "One SQL statement on the database, opened read-only (tables and views: README)");
  cmd->add_option("sql", *sql, "SQL, e.g. \"SELECT * FROM hysteresis\"")->required();
  cmd->add_option("--db", *db, "Results database")->capture_default_str();
  cmd->add_flag("--csv", *csv, "CSV instead of an aligned table");
  cmd->add_option("--timeout", *timeout, "Stop a query running longer than this (default: none)")
      ->check(positive_seconds());
  cmd->callback([db, sql, csv, timeout] {
    exit_with(orchestrator::run_query(*db, *sql, *csv, std::cout, std::cerr, *timeout));
  });
}

}  // namespace sweep::apps
