// `sweep`: parses the command line and dispatches to a subcommand.

#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"sweep: phase-transition studies of dense active crowds (2-D DEM)"};
  app.require_subcommand(1);
  sweep::apps::add_simulate_command(app);
  sweep::apps::add_forces_command(app);
  sweep::apps::add_bench_command(app);
  sweep::apps::add_run_command(app);
  sweep::apps::add_status_command(app);
  sweep::apps::add_query_command(app);
  sweep::apps::add_plot_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& error) {
    return error.get_exit_code();  // a subcommand failed and has said why
  } catch (const CLI::ParseError& error) {
    const int code = app.exit(error);
    return code == 0 ? 0 : sweep::apps::kExitBadInput;
  }
  return 0;
}
