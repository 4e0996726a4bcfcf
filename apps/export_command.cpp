// `sweep export RUN_ID [--frames] --format xyz|csv|gsd --out FILE`: parse the options, call
// sweep_results (trajectory_export.cpp does the work).

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "sweep/results/trajectory_export.hpp"

namespace sweep::apps {

void add_export_command(CLI::App& app) {
  auto options = std::make_shared<results::ExportOptions>();
  auto format = std::make_shared<std::string>("xyz");
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Write a run's final state, or the frames its \"frame_interval\" kept, as extended XYZ "
      "(OVITO, ParaView, ASE), CSV or GSD (HOOMD-blue's format)");
  cmd->add_option("run", options->run, "Run id, or its start (`sweep query` lists them)")
      ->required();
  cmd->add_flag("--frames", options->frames,
                "The frames of the run (its config's run.frame_interval) instead of its final "
                "state");
  cmd->add_option("--format", *format,
                  "xyz: extended XYZ, one frame after the other, a box (Lattice), columns "
                  "species, pos, velo, radius, type, masses, momenta, vc, panic; csv: a final "
                  "state as `sweep simulate --initial` reads it, frames as one table; gsd: "
                  "HOOMD's schema, a 2-D box, types agent (grain) and wall, log/particles/vc "
                  "and panic")
      ->check(CLI::IsMember({"xyz", "csv", "gsd"}))
      ->capture_default_str();
  cmd->add_option("--out", options->out,
                  "File to write: a new file, or a FIFO or /dev/stdout (written to); an "
                  "existing file only with --force; never the database or its files")
      ->required();
  cmd->add_flag("--force", options->force, "Replace an existing --out file");
  cmd->add_option("--db", options->db_path, "Results database")->capture_default_str();
  cmd->callback([options, format] {
    options->format = *format == "csv"   ? results::TrajectoryFormat::csv
                      : *format == "gsd" ? results::TrajectoryFormat::gsd
                                         : results::TrajectoryFormat::xyz;
    const int code = results::export_run(*options, std::cout, std::cerr);
    if (code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace sweep::apps
