#pragma once
// Each `sweep` subcommand registers itself on the application; main() only dispatches.

#include <CLI/CLI.hpp>

namespace sweep::apps {

/// Exit code for bad input (files, keys, values) across all subcommands.
constexpr int kExitBadInput = 2;

void add_simulate_command(CLI::App& app);
void add_forces_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_run_command(CLI::App& app);     // study_commands.cpp
void add_status_command(CLI::App& app);  // study_commands.cpp
void add_query_command(CLI::App& app);   // study_commands.cpp

}  // namespace sweep::apps
