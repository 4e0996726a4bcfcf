// `sweep serve`: parse the options, call sweep_results (study_server.hpp).

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "sweep/results/study_server.hpp"

namespace sweep::apps {

void add_serve_command(CLI::App& app) {
  auto options = std::make_shared<results::ServeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "serve",
      "Serve the database's studies, runs, provenance and figures to a browser (read-only; "
      "the pages refresh while `sweep run` writes)");
  cmd->add_option("--db", options->db_path, "Results database")->capture_default_str();
  cmd->add_option("--host", options->host,
                  "Address to listen on (default: this machine only; 0.0.0.0 for every network)")
      ->capture_default_str();
  cmd->add_option("--port", options->port, "Port (0: any free one, printed)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  cmd->add_option("--refresh", options->refresh_s, "Seconds between the pages' status refreshes")
      ->check(positive_seconds())
      ->capture_default_str();
  cmd->callback([options] {
    const int code = results::serve_studies(*options, std::cout, std::cerr);
    if (code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace sweep::apps
