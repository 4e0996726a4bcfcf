// `sweep`: parses the command line and dispatches to a subcommand.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>

#include "argument_suggestions.hpp"
#include "commands.hpp"
#include "sweep/orchestrator/store/database_path.hpp"
#include "sweep/orchestrator/store/provenance.hpp"

namespace {

// SWEEP_DB, when set and not empty, is the default of every --db (CLI11 reads it when the
// command line gives none; the help shows it).
void default_databases_from_environment(CLI::App& app) {
  for (CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) {
    if (CLI::Option* db = command->get_option_no_throw("--db"))
      db->envname("SWEEP_DB")
          ->description(db->get_description() + " (default: $SWEEP_DB when set, else " +
                        sweep::orchestrator::kDefaultDatabasePath + ")");
    default_databases_from_environment(*command);
  }
}

// Until a subcommand installs its own (`sweep run` checkpoints first), SIGINT, SIGTERM and
// SIGHUP end any subcommand with exit 130, from the first instruction on.
extern "C" void exit_on_stop_signal(int) {
  _exit(130);
}

void install_stop_signals() {
  struct sigaction action {};
  action.sa_handler = exit_on_stop_signal;
  sigemptyset(&action.sa_mask);
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) sigaction(signal, &action, nullptr);
}

// What went to stdout must have arrived: a full disk or /dev/full is exit 2 with the reason,
// never exit 0 with the output cut short.
int checked_stdout(int code) {
  errno = 0;
  std::cout.flush();
  const bool failed = !std::cout || std::fflush(stdout) != 0 || std::ferror(stdout);
  if (!failed) return code;
  const int error = errno;
  std::cerr << "sweep: error: cannot write to stdout"
            << (error != 0 ? std::string(": ") + std::strerror(error) : std::string()) << "\n";
  return code == 0 ? sweep::apps::kExitBadInput : code;
}

int run(int argc, char** argv);

}  // namespace

int main(int argc, char** argv) {
  install_stop_signals();
  return checked_stdout(run(argc, argv));
}

namespace {

int run(int argc, char** argv) {
  CLI::App app{"sweep: phase-transition studies of dense active crowds (2-D DEM)"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print the help of every subcommand and exit");
  app.set_version_flag("--version", [] {
    return sweep::orchestrator::provenance_text(sweep::orchestrator::this_provenance());
  });
  sweep::apps::add_simulate_command(app);
  sweep::apps::add_forces_command(app);
  sweep::apps::add_bench_command(app);
  sweep::apps::add_run_command(app);
  sweep::apps::add_status_command(app);
  sweep::apps::add_query_command(app);
  sweep::apps::add_plot_command(app);
  sweep::apps::add_export_command(app);
  sweep::apps::add_schema_command(app);
  sweep::apps::add_serve_command(app);
  default_databases_from_environment(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& error) {
    return error.get_exit_code();  // a subcommand failed and has said why
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() != 0) {
      const std::string unknown = sweep::apps::unknown_argument_message(
          app, std::vector<std::string>(argv + 1, argv + argc));
      if (!unknown.empty()) {
        std::cerr << "error: " << unknown << "\nRun with --help for more information.\n";
        return sweep::apps::kExitBadInput;
      }
    }
    const int code = app.exit(error);
    return code == 0 ? 0 : sweep::apps::kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "sweep: out of memory (is an input asking for more than this machine has?)\n";
    return sweep::apps::kExitBadInput;
  } catch (const std::exception& error) {
    // Each subcommand reports its own errors; this is the net under them, so that nothing
    // ends in std::terminate (an abort and a core dump) instead of a message.
    std::cerr << "sweep: error: " << error.what() << "\n";
    return sweep::apps::kExitBadInput;
  }
  return 0;
}

}  // namespace
