#pragma once
// Each `sweep` subcommand registers itself on the application; main() only dispatches.

#include <CLI/CLI.hpp>
#include <string>

namespace sweep::apps {

/// Exit codes across all subcommands: a run that failed (blow-up), and bad input (files,
/// keys, values).
constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;

/// Most threads a `--jobs`/`--threads` may ask for: far above any machine this runs on, far
/// below what would exhaust the process's threads.
constexpr int kMaxThreads = 1024;

/// A whole-number option within [lo, hi], its range said in words: "must be >= 1 and <= 1024".
inline CLI::Validator whole_in(long lo, long hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        long value = 0;
        std::size_t used = 0;
        try {
          value = std::stol(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != text.size())
          return "must be a whole number >= " + std::to_string(lo) +
                 " and <= " + std::to_string(hi) + ", got '" + text + "'";
        if (value < lo || value > hi)
          return "must be >= " + std::to_string(lo) + " and <= " + std::to_string(hi) + ", got " +
                 text;
        return "";
      },
      "[" + std::to_string(lo) + ".." + std::to_string(hi) + "]");
}

/// A number option > 0 (and finite), said in words.
inline CLI::Validator positive_seconds() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double value = 0;
        std::size_t used = 0;
        try {
          value = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != text.size() || !(value > 0) || !(value < 1e12))
          return "must be a number of seconds > 0 (and < 1e12), got '" + text + "'";
        return "";
      },
      "SECONDS > 0");
}

void add_simulate_command(CLI::App& app);
void add_forces_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_run_command(CLI::App& app);     // study_commands.cpp
void add_status_command(CLI::App& app);  // study_commands.cpp
void add_query_command(CLI::App& app);   // study_commands.cpp
void add_plot_command(CLI::App& app);    // plot_command.cpp
void add_export_command(CLI::App& app);  // export_command.cpp
void add_schema_command(CLI::App& app);  // schema_command.cpp
void add_serve_command(CLI::App& app);   // serve_command.cpp

}  // namespace sweep::apps
