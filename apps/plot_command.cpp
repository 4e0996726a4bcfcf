// `sweep plot`: parse the options, call sweep_results.

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "sweep/orchestrator/store/database_path.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "sweep/results/study_plot.hpp"

namespace sweep::apps {

void add_plot_command(CLI::App& app) {
  auto options = std::make_shared<results::PlotOptions>();
  CLI::App* cmd = app.add_subcommand(
      "plot",
      "Draw a study's figures (hysteresis loops, G, critical points, profiles, histograms, MSD, "
      "phase maps, impulse thresholds, snapshots) from the database into OUT/<study>/");
  cmd->add_option("study", options->study, "Study name (as in `sweep status`)");
  cmd->add_flag("--all", options->all, "Every study in the database");
  cmd->add_option("--db", options->db_path, "Results database")->capture_default_str();
  cmd->add_option("--out", options->out_dir, "Folder of the figures")->capture_default_str();
  auto format = std::make_shared<std::string>("svg");
  cmd->add_option("--format", *format,
                  "Image format: svg, png (pngcairo) or pdf (pdfcairo, vector with embedded "
                  "fonts, for a paper)")
      ->check(CLI::IsMember({"svg", "png", "pdf"}))
      ->capture_default_str();
  cmd->add_option("--runs", options->runs,
                  "Runs for the profile, histogram, MSD and snapshot figures (run ids or unique "
                  "prefixes; default: the most ordered, median and least ordered run)");
  cmd->add_flag("--html", options->html,
                "Also OUT/<study>/report.html: the README with every figure inline (SVG), its "
                "tables and SQL, one file that opens in a browser without a server");
  cmd->callback([options, format] {
    options->format = results::image_format(*format).value_or(results::ImageFormat::svg);
    try {
      orchestrator::check_database_path(options->db_path);
    } catch (const orchestrator::StoreError& error) {
      std::cerr << "error: " << error.what() << "\n";
      throw CLI::RuntimeError(kExitBadInput);
    }
    const int code = results::plot_studies(*options, std::cout, std::cerr);
    if (code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace sweep::apps
