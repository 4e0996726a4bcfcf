// `sweep schema study|run-config|markdown`: print the JSON Schema generated from the
// parameter tables (the committed copies are studies/schema/*.schema.json), or the key
// tables of studies/README.md made from it.

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "sweep/orchestrator/studies/json_schema.hpp"

namespace sweep::apps {

void add_schema_command(CLI::App& app) {
  auto which = std::make_shared<std::string>("study");
  CLI::App* cmd = app.add_subcommand(
      "schema",
      "Print the JSON Schema of study files or of run configs (for editors; committed as "
      "studies/schema/*.schema.json)");
  cmd->add_option("which", *which,
                  "study, run-config, or markdown (the key tables of studies/README.md)")
      ->check(CLI::IsMember({"study", "run-config", "markdown"}))
      ->capture_default_str();
  cmd->callback([which] {
    if (*which == "markdown") {
      std::cout << orchestrator::key_tables_markdown();
      return;
    }
    const nlohmann::json schema =
        *which == "study" ? orchestrator::study_file_schema() : orchestrator::run_config_schema();
    std::cout << schema.dump(2) << "\n";
  });
}

}  // namespace sweep::apps
