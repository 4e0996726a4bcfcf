#include "sweep/results/study_plot.hpp"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <memory>
#include <ostream>

#include "study_readme.hpp"
#include "sweep/results/ensemble_figures.hpp"
#include "sweep/results/html_report.hpp"
#include "sweep/results/hysteresis_figures.hpp"
#include "sweep/results/impulse_figures.hpp"
#include "sweep/results/phase_map_figures.hpp"
#include "sweep/results/run_figures.hpp"
#include "sweep/results/slurry_figures.hpp"

namespace sweep::results {
namespace fs = std::filesystem;

std::string study_folder_name(const std::string& study) {
  std::string name = study;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '_';
  if (name.empty() || name == "." || name == "..") name = "_" + name;
  return name;
}

namespace {

struct StudyRow {
  std::string name, kind, description;
};

std::vector<StudyRow> known_studies(const ResultsDatabase& db) {
  const SqlRows rows = db.query(
      "SELECT name, kind, COALESCE(description, '') AS description FROM studies "
      "ORDER BY name");
  std::vector<StudyRow> studies;
  for (std::size_t i = 0; i < rows.size(); ++i)
    studies.push_back({rows.text(i, "name"), rows.text(i, "kind"), rows.text(i, "description")});
  return studies;
}

std::vector<std::pair<std::string, long>> runs_by_status(const ResultsDatabase& db,
                                                         const std::string& study) {
  const SqlRows rows = db.query(
      "SELECT r.status, COUNT(*) AS n FROM study_runs sr JOIN runs r ON r.run_id = sr.run_id "
      "WHERE sr.study = ?1 GROUP BY r.status ORDER BY r.status",
      {study});
  std::vector<std::pair<std::string, long>> counts;
  for (std::size_t i = 0; i < rows.size(); ++i)
    counts.emplace_back(rows.text(i, "status"), static_cast<long>(rows.number(i, "n").value_or(0)));
  return counts;
}

// The first --runs id that is no done run of the studies drawn (or the start of several),
// said with the study and how to list its runs; "" when every one is.
std::string unknown_requested_run(const ResultsDatabase& db, const std::vector<StudyRow>& studies,
                                  const std::vector<std::string>& requested) {
  std::vector<std::string> done;
  std::string names;
  for (const StudyRow& study : studies) {
    const SqlRows rows = db.query(
        "SELECT r.run_id FROM study_runs sr JOIN runs r ON r.run_id = sr.run_id "
        "WHERE sr.study = ?1 AND r.status = 'done'",
        {study.name});
    for (std::size_t i = 0; i < rows.size(); ++i) done.push_back(rows.text(i, "run_id"));
    names += (names.empty() ? "" : ", ") + study.name;
  }
  for (const std::string& id : requested) {
    std::size_t matches = 0;
    for (const std::string& run : done)
      if (!id.empty() && run.rfind(id, 0) == 0) ++matches;
    if (matches == 1) continue;
    return "'" + id + "': " +
           (matches == 0 ? "not a done run of " + names : "the start of several runs of " + names) +
           " (`sweep query \"SELECT run_id, status FROM runs JOIN study_runs USING (run_id) WHERE "
           "study = '...'\"` lists them)";
  }
  return "";
}

// Every figure the study's kind supports, then the per-run ones, then the README.
StudyPlotReport plot_study(const ResultsDatabase& db, const StudyRow& study,
                           const PlotOptions& options, const FigureWriter& writer,
                           std::ostream& out, std::ostream& err) {
  StudyReadme readme;
  readme.study = study.name;
  readme.kind = study.kind;
  readme.description = study.description;
  // An absolute path names the machine that drew the figures: the README gives the file name.
  const std::filesystem::path db_file(options.db_path);
  readme.db_path = db_file.is_absolute() ? db_file.filename().string() : options.db_path;
  readme.runs_by_status = runs_by_status(db, study.name);
  readme.record = read_study_record(db, study.name);

  StudyPlotReport report;
  report.folder = writer.folder();
  for (const auto& [status, n] : readme.runs_by_status)
    if (status == "done") report.done_runs = n;
  if (report.done_runs == 0) out << study.name << ": no finished runs yet; drawing what exists\n";

  std::vector<std::unique_ptr<Figure>> figures;
  const auto keep = [&figures](std::optional<Figure> f) {
    if (f) figures.push_back(std::make_unique<Figure>(std::move(*f)));
  };
  const orchestrator::ScenarioKind scenario = study_scenario(db, study.name);
  if (scenario != orchestrator::ScenarioKind::crowd) {
    // A slurry grid: its own figures, then snapshots of the chosen runs.
    readme.scenario = scenario;
    readme.chosen_runs = choose_slurry_runs(db, study.name, options.runs, readme.skipped_runs);
    for (const std::string& skipped : readme.skipped_runs)
      err << "warning: " << study.name << ": --runs " << skipped << "\n";
    if (scenario == orchestrator::ScenarioKind::drum) {
      keep(drum_regime_map_figure(db, study.name));
      keep(drum_delta_figure(db, study.name));
      keep(depth_profile_figure(db, study.name, readme.chosen_runs));
    } else {
      keep(dam_froude_figure(db, study.name));
      for (Figure& f : free_surface_figures(db, study.name)) keep(std::move(f));
    }
    for (const ChosenRun& run : readme.chosen_runs) {
      try {
        keep(snapshot_figure(db, run, SnapshotColour::speed));
      } catch (const std::exception& error) {
        readme.skipped_runs.push_back(run.run_id + " (snapshot: " + error.what() + ")");
      }
    }
  } else if (study.kind == "hysteresis") {
    const std::vector<LoopBranch> branches = read_loop_branches(db, study.name);
    keep(hysteresis_loop_figure(branches, study.name));
    keep(binder_cumulant_figure(branches, study.name));
    if (!branches.empty()) {
      readme.critical_points = analyse_critical_points(db, study.name);
      keep(critical_point_figure(*readme.critical_points, study.name));
      const std::vector<EnsemblePoint> ensemble = read_critical_point_ensembles(db, study.name);
      for (const char* rule : {"jump", "half_height"})
        keep(ensemble_critical_point_figure(ensemble, study.name, rule));
      keep(loop_width_figure(db, study.name));
      keep(ordering_time_figure(db, study.name));
    }
  } else if (study.kind == "grid") {
    for (Figure& f : phase_map_figures(db, study.name)) keep(std::move(f));
  } else if (study.kind == "impulse_bisection") {
    for (Figure& f : impulse_figures(db, study.name)) keep(std::move(f));
  }

  if (scenario == orchestrator::ScenarioKind::crowd) {
    readme.chosen_runs = choose_runs(db, study.name, options.runs, readme.skipped_runs);
    for (const std::string& skipped : readme.skipped_runs)
      err << "warning: " << study.name << ": --runs " << skipped << "\n";
    keep(radial_profile_figure(db, study.name, readme.chosen_runs));
    keep(velocity_histogram_figure(db, study.name, readme.chosen_runs));
    keep(msd_figure(db, study.name, readme.chosen_runs));
    for (const ChosenRun& run : readme.chosen_runs) {
      for (SnapshotColour colour : {SnapshotColour::vtheta, SnapshotColour::panic}) {
        // One unreadable state blob or config costs its snapshot, not the other figures.
        try {
          keep(snapshot_figure(db, run, colour));
        } catch (const std::exception& error) {
          readme.skipped_runs.push_back(run.run_id + " (snapshot: " + error.what() + ")");
        }
      }
    }
  }

  for (const std::unique_ptr<Figure>& figure : figures) {
    const RenderOutcome outcome = writer.write(*figure);
    ReadmeFigure entry{figure.get(), writer.image_file(*figure), ""};
    if (outcome.rendered) {
      report.figures.push_back(entry.image);
    } else {
      entry.not_rendered = outcome.message;
      report.not_rendered.push_back(figure->name + ": " + outcome.message);
    }
    readme.figures.push_back(entry);
  }
  fs::create_directories(writer.folder());
  const fs::path readme_file = fs::path(writer.folder()) / "README.md";
  std::ofstream file(readme_file);
  file << readme.markdown();
  file.close();
  if (!file) throw ResultsError(readme_file.string() + ": cannot write");
  if (options.html) {
    const fs::path page = fs::path(writer.folder()) / "report.html";
    std::ofstream html(page);
    html << html_report(readme.markdown(), "sweep: " + study.name, writer.folder());
    html.close();
    if (!html) throw ResultsError(page.string() + ": cannot write");
  }
  return report;
}

}  // namespace

int plot_studies(const PlotOptions& options, std::ostream& out, std::ostream& err) {
  if (options.all == !options.study.empty()) {
    err << "error: name one study or give --all (not both)\n";
    return 2;
  }
  try {
    const ResultsDatabase db(options.db_path);
    // Readers warn about a damaged database and go on (`sweep run` refuses one).
    if (const std::string problems = db.quick_check_problems(); !problems.empty())
      err << "warning: " << options.db_path
          << " is damaged (quick_check: " << problems.substr(0, 300)
          << "); figures drawn from it may be wrong or incomplete; recover it with `sqlite3 "
          << options.db_path << " .recover | sqlite3 recovered.db`\n";
    const std::vector<StudyRow> studies = known_studies(db);
    std::string known;
    for (const StudyRow& s : studies) known += (known.empty() ? "" : ", ") + s.name;
    std::vector<StudyRow> chosen;
    if (options.all) {
      chosen = studies;
      if (chosen.empty()) {
        err << "error: " << options.db_path << " holds no studies yet (sweep run STUDY_FILE)\n";
        return 2;
      }
    } else {
      for (const StudyRow& s : studies)
        if (s.name == options.study) chosen.push_back(s);
      if (chosen.empty()) {
        err << "error: no study named '" << options.study << "' in " << options.db_path
            << (known.empty() ? " (it holds no studies)" : "; known studies: " + known) << "\n";
        return 2;
      }
    }

    if (options.html && options.format != ImageFormat::svg) {
      err << "error: --html inlines the figures as SVG; leave --format at svg\n";
      return 2;
    }
    if (const std::string unknown = unknown_requested_run(db, chosen, options.runs);
        !unknown.empty()) {
      err << "error: --runs " << unknown << "\n";
      return 2;
    }
    const std::string gnuplot = options.gnuplot.empty() ? find_gnuplot() : options.gnuplot;
    if (gnuplot.empty())
      err << "warning: gnuplot not found on PATH; writing the data files and gnuplot scripts "
             "only. Install it with `apt-get install gnuplot-nox` (Debian/Ubuntu), then run "
             "`gnuplot NAME.gp` in each figure's folder, or sweep plot again.\n";

    bool all_rendered = true;
    for (const StudyRow& study : chosen) {
      const std::string folder =
          (fs::path(options.out_dir) / study_folder_name(study.name)).string();
      const FigureWriter writer(folder, options.format, gnuplot);
      const StudyPlotReport report = plot_study(db, study, options, writer, out, err);
      out << study.name << " (" << study.kind << "): " << report.figures.size() << " figures in "
          << report.folder << "/ (README.md" << (options.html ? ", report.html" : "") << ")";
      if (!report.not_rendered.empty())
        out << ", " << report.not_rendered.size() << " written as data + script only";
      out << "\n";
      if (!gnuplot.empty())
        for (const std::string& problem : report.not_rendered)
          err << "error: " << study.name << ": gnuplot failed on " << problem << "\n";
      all_rendered = all_rendered && report.not_rendered.empty();
    }
    return all_rendered ? 0 : 1;
  } catch (const ResultsError& error) {
    err << "error: " << error.what() << "\n";
    return 2;
  } catch (const std::exception& error) {
    // A malformed blob or JSON in the database: say which, do not crash.
    err << "error: " << options.db_path << ": " << error.what() << "\n";
    return 2;
  }
}

}  // namespace sweep::results
