#include "sweep/results/run_figures.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace sweep::results {
namespace {

const char* const kDoneRunsSql = R"sql(SELECT r.run_id, r.R_over_d, r.Cv, r.beta, r.kn, r.m,
       r.seed, sr.direction, res.Vavg, res.rotation_sense, res.phase, p.mode AS impulse_mode,
       p.u AS impulse_u,
       p.fraction AS impulse_fraction,
       EXISTS (SELECT 1 FROM profiles pr WHERE pr.run_id = r.run_id) AS has_profile
FROM study_runs sr
JOIN runs r ON r.run_id = sr.run_id
JOIN results res ON res.run_id = r.run_id
LEFT JOIN probes p ON p.run_id = r.run_id
WHERE sr.study = ?1 AND r.status = 'done'
ORDER BY res.Vavg DESC, r.run_id)sql";

const char* const kProfileSql = R"sql(SELECT bin, r_over_R, vr, vtheta, speed, density, panic
FROM profiles WHERE run_id = ?1 ORDER BY bin)sql";

const char* const kHistogramSql = R"sql(SELECT component, bin, centre, density
FROM histograms WHERE run_id = ?1 ORDER BY component, bin)sql";

const char* const kMsdSql = R"sql(SELECT point, lag_s, msd_m2
FROM msd WHERE run_id = ?1 AND lag_s > 0 AND msd_m2 > 0 ORDER BY point)sql";

// Per-run queries shown once in the README, with the first run's id filled in.
std::vector<SqlValue> first_run(const std::vector<ChosenRun>& runs) {
  return {runs.front().run_id};
}

std::string run_label(const SqlRows& rows, std::size_t i) {
  std::ostringstream label;
  label << "R/d " << display_number(rows.number_or_nan(i, "R_over_d")) << ", Cv "
        << display_number(rows.number_or_nan(i, "Cv"));
  const std::string direction = rows.text(i, "direction");
  if (!direction.empty()) label << ", " << direction;
  if (!rows.is_null(i, "impulse_mode"))
    label << ", " << rows.text(i, "impulse_mode") << " impulse u "
          << display_number(rows.number_or_nan(i, "impulse_u")) << " f "
          << display_number(rows.number_or_nan(i, "impulse_fraction"));
  label << ", Vavg " << display_number(rows.number_or_nan(i, "Vavg"), 2) << " ("
        << rows.text(i, "run_id").substr(0, 8) << ")";
  return label.str();
}

// Adds "beta ..", "kn .." or "m .." to the labels when the chosen runs differ in them.
void add_varying_parameters(const SqlRows& rows, const std::vector<std::size_t>& picked,
                            std::vector<ChosenRun>& runs) {
  for (const char* name : {"beta", "kn", "m"}) {
    bool varies = false;
    for (std::size_t k : picked)
      varies = varies || rows.number_or_nan(k, name) != rows.number_or_nan(picked.front(), name);
    if (!varies) continue;
    for (std::size_t j = 0; j < picked.size(); ++j)
      runs[j].label +=
          std::string(", ") + name + " " + display_number(rows.number_or_nan(picked[j], name));
  }
}

}  // namespace

std::vector<ChosenRun> choose_runs(const ResultsDatabase& db, const std::string& study,
                                   const std::vector<std::string>& requested,
                                   std::vector<std::string>& skipped) {
  const SqlRows rows = db.query(kDoneRunsSql, {study});
  std::vector<std::size_t> picked;
  if (!requested.empty()) {
    for (const std::string& id : requested) {
      std::vector<std::size_t> matches;
      for (std::size_t i = 0; i < rows.size(); ++i)
        if (!id.empty() && rows.text(i, "run_id").rfind(id, 0) == 0) matches.push_back(i);
      if (matches.size() == 1) {
        if (std::find(picked.begin(), picked.end(), matches[0]) == picked.end())
          picked.push_back(matches[0]);
      } else {
        skipped.push_back(id + (matches.empty() ? " (not a done run of " + study + ")"
                                                : " (prefix of several runs)"));
      }
    }
  } else {
    std::vector<std::size_t> with_profile;  // rows are sorted by Vavg, most ordered first
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (rows.number(i, "has_profile").value_or(0) != 0) with_profile.push_back(i);
    if (!with_profile.empty()) {
      for (std::size_t k : {std::size_t{0}, with_profile.size() / 2, with_profile.size() - 1})
        if (std::find(picked.begin(), picked.end(), with_profile[k]) == picked.end())
          picked.push_back(with_profile[k]);
    }
  }
  std::vector<ChosenRun> runs;
  for (std::size_t i : picked)
    runs.push_back({rows.text(i, "run_id"), run_label(rows, i), rows.number_or_nan(i, "Vavg"),
                    static_cast<int>(rows.number(i, "rotation_sense").value_or(0))});
  add_varying_parameters(rows, picked, runs);
  return runs;
}

std::optional<Figure> radial_profile_figure(const ResultsDatabase& db, const std::string& study,
                                            const std::vector<ChosenRun>& runs) {
  if (runs.empty()) return std::nullopt;
  Figure figure;
  figure.name = "radial_profiles";
  figure.title = study + ": radial profiles";
  figure.caption =
      "Time-averaged radial profiles over the measurement window vs r/R: radial velocity "
      "v_r, tangential velocity v_theta and speed |v|, all scaled by U = sqrt(beta R), and "
      "the panic factor P = m beta / (m beta + Cv d |v_c|) (thesis fig. 5.1, 5.2, 5.7, 5.11, "
      "5.12e-f). One curve per chosen run.";
  figure.sql = kProfileSql;
  figure.sql_parameters = first_run(runs);
  for (const ChosenRun& run : runs) {
    const SqlRows rows = db.query(kProfileSql, {run.run_id});
    DataSeries s{run.label, {"r_over_R", "vr", "vtheta", "speed", "density", "panic"}, {}};
    for (std::size_t i = 0; i < rows.size(); ++i) {
      // A bin no agent visited holds zeros, not measurements: leave it out of the curves.
      const double density = rows.number_or_nan(i, "density");
      const double nan = density > 0 ? 1.0 : std::nan("");
      s.rows.push_back({rows.number_or_nan(i, "r_over_R"), nan * rows.number_or_nan(i, "vr"),
                        nan * rows.number_or_nan(i, "vtheta"), nan * rows.number_or_nan(i, "speed"),
                        density, nan * rows.number_or_nan(i, "panic")});
    }
    if (s.rows.empty()) figure.notes.push_back("Run " + run.label + " has no profile rows.");
    figure.add_series(std::move(s));
  }
  std::ostringstream gp;
  gp << "set multiplot layout 2,2 title " << gnuplot_text(figure.title) << "\n"
     << "unset title\n"
     << "set xrange [0:1]\n"
     << "set xlabel 'r/R'\n"
     << "set key top left font ',9'\n";
  const struct {
    int column;
    const char* label;
  } panels[] = {{2, "v_r / (βR)^{1/2}"},
                {3, "v_θ / (βR)^{1/2}"},
                {4, "|v| / (βR)^{1/2}"},
                {6, "panic factor P"}};
  for (const auto& panel : panels) {
    if (panel.column != 2) gp << "unset key\n";
    gp << "set ylabel " << gnuplot_quote(panel.label) << "\n";
    if (panel.column == 6) gp << "set yrange [0:1.05]\n";
    gp << "plot ";
    // The legend once, in the first panel: four copies would hide the curves.
    for (std::size_t i = 0; i < runs.size(); ++i)
      gp << (i ? ", \\\n     " : "") << "data index " << i << " using 1:" << panel.column
         << " with linespoints lc " << i + 1 << " pt 7 ps 0.6 "
         << (panel.column == 2 ? "title " + gnuplot_text(figure.series[i].title) : "notitle");
    gp << "\n";
  }
  gp << "unset multiplot\n";
  figure.gnuplot = gp.str();
  return figure;
}

std::optional<Figure> velocity_histogram_figure(const ResultsDatabase& db, const std::string& study,
                                                const std::vector<ChosenRun>& runs) {
  if (runs.empty()) return std::nullopt;
  Figure figure;
  figure.name = "velocity_histograms";
  figure.title = study + ": velocity histograms";
  figure.caption =
      "Probability densities of the radial velocity v_r and of the tangential velocity "
      "v_theta times the run's rotation sense s (results.rotation_sense: +1 counter-clockwise, "
      "-1 clockwise), so that ordered crowds turning either way overlay (a clockwise run's "
      "histogram is mirrored, and its key says so), over the measurement window, in units of "
      "U = sqrt(beta R) (thesis fig. 5.6); each axis spans the bins that hold samples. The "
      "fraction of samples outside the histogram's range is in results.hist_vr_outside and "
      "hist_vtheta_outside.";
  figure.sql = kHistogramSql;
  figure.sql_parameters = first_run(runs);
  // Blocks: run 0 v_r, run 0 s v_theta, run 1 v_r, ...; per component the extent of the bins
  // with samples, a bin beyond on either side.
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (const ChosenRun& run : runs) {
    const SqlRows rows = db.query(kHistogramSql, {run.run_id});
    for (int component = 0; component < 2; ++component) {
      const double sign = component == 1 && run.rotation_sense < 0 ? -1.0 : 1.0;
      DataSeries s{run.label, {component ? "sense_x_centre" : "centre", "density"}, {}};
      for (std::size_t i = 0; i < rows.size(); ++i)
        if (rows.text(i, "component") == (component ? "vtheta" : "vr"))
          s.rows.push_back(
              {sign * rows.number_or_nan(i, "centre"), rows.number_or_nan(i, "density")});
      std::sort(s.rows.begin(), s.rows.end());
      const double bin = s.rows.size() > 1 ? s.rows[1][0] - s.rows[0][0] : 0.0;
      for (const std::vector<double>& row : s.rows)
        if (row[1] > 0) {
          lo[component] = std::min(lo[component], row[0] - bin);
          hi[component] = std::max(hi[component], row[0] + bin);
        }
      figure.add_series(std::move(s));
    }
  }
  std::ostringstream gp;
  gp << "set multiplot layout 2,1 title " << gnuplot_text(figure.title) << "\n"
     << "unset title\n"
     << "set ylabel 'probability density'\n"
     << "set key top right font ',9'\n";
  for (int component = 0; component < 2; ++component) {
    if (component == 1) gp << "unset key\n";
    gp << "set xlabel "
       << gnuplot_quote(component ? "s v_θ / (βR)^{1/2}  (s: the run's rotation sense, v_θ "
                                    "flipped for clockwise runs)"
                                  : "v_r / (βR)^{1/2}")
       << "\n";
    if (lo[component] < hi[component])
      gp << "set xrange [" << gnuplot_number(lo[component]) << ":" << gnuplot_number(hi[component])
         << "]\n";
    gp << "plot ";
    for (std::size_t i = 0; i < runs.size(); ++i) {
      // The key (the top panel's, shared by both) says which runs' v_theta is mirrored.
      // The label literal, then the markup (before the closing quote).
      std::string title = gnuplot_text(runs[i].label);
      if (component == 0 && runs[i].rotation_sense < 0)
        title.insert(title.size() - 1, ", v_θ flipped (clockwise)");
      gp << (i ? ", \\\n     " : "") << "data index " << 2 * i + component
         << " using 1:2 with histeps lw 1.5 lc " << i + 1 << " title " << title;
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
  figure.gnuplot = gp.str();
  return figure;
}

std::optional<Figure> msd_figure(const ResultsDatabase& db, const std::string& study,
                                 const std::vector<ChosenRun>& runs) {
  if (runs.empty()) return std::nullopt;
  Figure figure;
  figure.name = "msd";
  figure.title = study + ": mean square displacement";
  figure.caption =
      "Mean square displacement of the agents vs lag over the measurement window, log-log, "
      "axes fitted to the curves, with a guide of slope 2 (ballistic: an ordered crowd moves "
      "along its rotation at short lags) through the first run's shortest lag and one of "
      "slope 1 (diffusive) through its longest lag (thesis fig. 5.9). Lag 0 is left out (no "
      "logarithm).";
  figure.sql = kMsdSql;
  figure.sql_parameters = first_run(runs);
  std::vector<double> first_point, last_point, lags, msds;
  for (const ChosenRun& run : runs) {
    const SqlRows rows = db.query(kMsdSql, {run.run_id});
    DataSeries s{run.label, {"lag_s", "msd_m2"}, {}};
    for (std::size_t i = 0; i < rows.size(); ++i) {
      s.rows.push_back({rows.number_or_nan(i, "lag_s"), rows.number_or_nan(i, "msd_m2")});
      lags.push_back(s.rows.back()[0]);
      msds.push_back(s.rows.back()[1]);
    }
    if (first_point.empty() && !s.rows.empty()) {
      first_point = s.rows.front();
      last_point = s.rows.back();
    }
    figure.add_series(std::move(s));
  }
  if (first_point.empty()) {
    figure.notes.push_back("None of the chosen runs has MSD rows.");
    return std::nullopt;
  }
  std::ostringstream gp;
  gp << "set logscale xy\n"
     << "set xlabel 'lag [s]'\n"
     << "set ylabel 'MSD [m^2]'\n"
     << fitted_log_axis("x", lags) << fitted_log_axis("y", msds)  // the guides do not widen them
     << "set key top left\n"
     << "x0 = " << gnuplot_number(first_point[0]) << "; y0 = " << gnuplot_number(first_point[1])
     << "\n"
     << "x1 = " << gnuplot_number(last_point[0]) << "; y1 = " << gnuplot_number(last_point[1])
     << "\n"
     << "plot ";
  for (std::size_t i = 0; i < runs.size(); ++i)
    gp << (i ? ", \\\n     " : "") << "data index " << i << " using 1:2 with linespoints lc "
       << i + 1 << " pt 7 ps 0.6 title " << gnuplot_text(runs[i].label);
  gp << ", \\\n     y0 * (x / x0)**2 with lines lc rgb 'gray30' dt 2 title 'slope 2 (ballistic)'"
     << ", \\\n     y1 * (x / x1) with lines lc rgb 'black' dt 4 title 'slope 1 (diffusive)'\n";
  figure.gnuplot = gp.str();
  return figure;
}

}  // namespace sweep::results
