#pragma once
// Each `sweep` subcommand registers itself on the application; main() only dispatches.

#include <CLI/CLI.hpp>

namespace sweep::apps {

/// Exit codes across all subcommands: a run that failed (blow-up), and bad input (files,
/// keys, values).
constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;

void add_simulate_command(CLI::App& app);
void add_forces_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_run_command(CLI::App& app);     // study_commands.cpp
void add_status_command(CLI::App& app);  // study_commands.cpp
void add_query_command(CLI::App& app);   // study_commands.cpp
void add_plot_command(CLI::App& app);    // plot_command.cpp
void add_export_command(CLI::App& app);  // export_command.cpp
void add_schema_command(CLI::App& app);  // schema_command.cpp

}  // namespace sweep::apps
