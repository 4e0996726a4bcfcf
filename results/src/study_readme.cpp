#include "study_readme.hpp"

#include <cmath>
#include <sstream>

namespace sweep::results {

namespace {

std::string pair_text(const std::optional<CriticalPoint>& point) {
  if (!point) return "none";
  std::ostringstream out;
  out << "**" << display_number(point->Cv) << "** (Cv " << display_number(point->Cv_before)
      << " -> " << display_number(point->Cv_after) << ": Vavg "
      << display_number(point->V_before, 2) << " -> " << display_number(point->V_after, 2);
  if (std::isfinite(point->significance))
    out << ", " << display_number(point->significance, 2) << " sigma";
  out << "; bracket " << display_number(point->width()) << " wide)";
  return out.str();
}

void critical_point_section(std::ostringstream& md, const StudyReadme& readme) {
  const CriticalPointAnalysis& a = *readme.critical_points;
  md << "## Critical points\n\n"
     << critical_point_method() << " The mean is the average of the forward and "
     << "backward points of one size.\n\n"
     << "| R/d | seed | Cv_crit forward | Cv_crit backward | Cv_crit mean |\n"
     << "|---|---|---|---|---|\n";
  for (const SizeCriticalPoints& s : a.sizes)
    md << "| " << display_number(s.R_over_d) << " | " << s.seed << " | " << pair_text(s.forward)
       << " | " << pair_text(s.backward) << " | "
       << (s.mean() ? display_number(*s.mean()) : std::string("-")) << " |\n";
  md << "\n";
  const auto fit_text = [](const char* what, const std::optional<PowerLawFit>& fit) {
    std::ostringstream out;
    out << "- " << what << ": ";
    if (!fit) {
      out << "no fit: it needs points at " << kMinSizesForFit
          << " or more sizes (a line through two always fits, so it would test nothing)\n";
    } else {
      out << "Cv_crit = " << display_number(fit->prefactor) << " (R/d)^"
          << display_number(fit->exponent) << " +- " << display_number(fit->exponent_error, 2)
          << " (standard error) over " << fit->points
          << " critical points (one per size and seed; least squares on log Cv_crit vs log R/d, "
             "r^2 = "
          << display_number(fit->r_squared) << ")\n";
    }
    return out.str();
  };
  md << "Power laws:\n\n"
     << fit_text("forward", a.forward_fit) << fit_text("backward", a.backward_fit)
     << fit_text("mean", a.mean_fit) << "\n";
  md << "From the view:\n\n```sql\n"
     << sql_with_literals(kCriticalPointSql, {readme.study}) << ";\n```\n\n";
}

}  // namespace

std::string StudyReadme::markdown() const {
  std::ostringstream md;
  md << "# Figures of study `" << study << "` (" << kind << ")\n\n";
  if (!description.empty()) md << description << "\n\n";
  md << "Drawn by `sweep plot " << study << " --db " << db_path << "` from the database alone. "
     << "Beside each figure: NAME.dat (its data, one block per curve) and NAME.gp (its gnuplot "
        "script); restyle a figure by editing the script and running `gnuplot NAME.gp` in this "
        "folder.\n\n";
  long total = 0, done = 0;
  for (const auto& [status, n] : runs_by_status) {
    total += n;
    if (status == "done") done = n;
  }
  md << "Runs: " << total;
  for (std::size_t i = 0; i < runs_by_status.size(); ++i)
    md << (i ? ", " : " (") << runs_by_status[i].second << " " << runs_by_status[i].first;
  md << (runs_by_status.empty() ? "" : ")") << ".\n\n";
  if (done == 0)
    md << "**This study has no finished runs yet**: only what exists is drawn.\n\n";
  else if (done < total)
    md << "Not every run has finished: the figures show the " << done << " that have.\n\n";

  if (record) md << provenance_markdown(*record);
  if (critical_points) critical_point_section(md, *this);

  if (!chosen_runs.empty()) {
    md << "## Runs of the per-run figures\n\n";
    if (scenario == orchestrator::ScenarioKind::drum)
      md << "The velocity-depth profiles and snapshots show these runs (chosen with `--runs`, or "
            "by default the first run of each regime by Cv, then Fr):\n\n";
    else if (scenario != orchestrator::ScenarioKind::crowd)
      md << "Snapshots show these runs (chosen with `--runs`, or by default the first, middle "
            "and last done run by Cv, then H/h):\n\n";
    else
      md << "Profiles, histograms, MSD and snapshots show these runs (chosen with `--runs`, or "
            "by default the most ordered, the median and the least ordered done run by "
            "Vavg):\n\n";
    for (const ChosenRun& run : chosen_runs)
      md << "- " << run.label << ": `" << run.run_id << "`\n";
    md << "\n";
  }
  if (!skipped_runs.empty()) {
    md << "Requested runs not drawn:\n\n";
    for (const std::string& s : skipped_runs) md << "- " << s << "\n";
    md << "\n";
  }

  md << "## Figures\n\n";
  if (figures.empty()) md << "None: the database holds no rows for this study's figures yet.\n\n";
  for (const ReadmeFigure& f : figures) {
    const Figure& figure = *f.figure;
    md << "### " << figure.title << "\n\n";
    if (f.not_rendered.empty())
      md << "![" << figure.title << "](" << f.image << ")\n\n";
    else
      md << "*Not rendered (" << f.not_rendered << "); data: `" << figure.name << ".dat`, script: `"
         << figure.name << ".gp`.*\n\n";
    md << figure.caption << "\n\n";
    for (const std::string& note : figure.notes) md << note << "\n\n";
    md << "Files: `" << figure.name << ".dat`, `" << figure.name << ".gp`. SQL";
    if (figure.sql.find("run_id = ?1") != std::string::npos)
      md << " (per run; shown for the first)";
    md << ":\n\n```sql\n" << sql_with_literals(figure.sql, figure.sql_parameters) << ";\n```\n\n";
  }
  if (record) md << runs_markdown(*record);
  return md.str();
}

}  // namespace sweep::results
