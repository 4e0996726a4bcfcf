#pragma once
// What `sweep plot` does, behind its command line: every figure a study's kind supports,
// drawn from the database into OUT/<study>/, with a README.md listing the figures, the
// critical points found (and how) and the SQL behind each figure.
//
// Exit codes, as the rest of sweep: 0 every figure rendered; 1 data and scripts written but
// some figures not rendered (gnuplot missing or failing); 2 bad input (unknown study, no
// usable database, bad options, a --runs id that is no done run of the studies drawn),
// nothing written.

#include <iosfwd>
#include <string>
#include <vector>

#include "sweep/orchestrator/store/database_path.hpp"
#include "sweep/results/figure.hpp"

namespace sweep::results {

struct PlotOptions {
  std::string study;  ///< a study's name; empty with `all`
  bool all = false;   ///< every study in the database
  std::string db_path = orchestrator::kDefaultDatabasePath;
  std::string out_dir = "results/figures";
  ImageFormat format = ImageFormat::svg;
  std::vector<std::string> runs;  ///< runs for the per-run figures (ids or unique prefixes)
  bool html = false;              ///< also OUT/<study>/report.html (html_report.hpp); needs svg
  /// gnuplot's path; empty: search PATH. (Tests point it elsewhere.)
  std::string gnuplot;
};

/// What was drawn for one study.
struct StudyPlotReport {
  std::string folder;
  std::vector<std::string> figures;       ///< image files written
  std::vector<std::string> not_rendered;  ///< "NAME: why"
  long done_runs = 0;
};

int plot_studies(const PlotOptions& options, std::ostream& out, std::ostream& err);

/// The folder name of a study under OUT (anything but [A-Za-z0-9._-] becomes '_').
std::string study_folder_name(const std::string& study);

}  // namespace sweep::results
