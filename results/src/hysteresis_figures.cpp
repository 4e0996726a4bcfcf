#include "sweep/results/hysteresis_figures.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

namespace sweep::results {

const char* const kHysteresisLoopSql = R"sql(SELECT R_over_d, seed, direction, position, Cv,
       Vavg, Vavg_err, G, phase, converged, run_id, G_err, short_window
FROM hysteresis
WHERE study = ?1
ORDER BY R_over_d, seed, CASE direction WHEN 'forward' THEN 0 ELSE 1 END,
         CASE direction WHEN 'backward' THEN -Cv ELSE Cv END)sql";

std::vector<LoopBranch> read_loop_branches(const ResultsDatabase& db, const std::string& study) {
  const SqlRows rows = db.query(kHysteresisLoopSql, {study});
  std::vector<LoopBranch> branches;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double R_over_d = rows.number_or_nan(i, "R_over_d");
    const auto seed = static_cast<std::int64_t>(rows.number(i, "seed").value_or(0));
    const std::string direction = rows.text(i, "direction");
    if (branches.empty() || branches.back().R_over_d != R_over_d || branches.back().seed != seed ||
        branches.back().direction != direction)
      branches.push_back({R_over_d, seed, direction, {}});
    LoopRun run;
    run.Cv = rows.number_or_nan(i, "Cv");
    run.Vavg = rows.number_or_nan(i, "Vavg");
    run.Vavg_err = rows.number(i, "Vavg_err").value_or(0.0);
    run.G = rows.number_or_nan(i, "G");
    run.converged = rows.number(i, "converged").value_or(0) != 0;
    run.phase = rows.text(i, "phase");
    run.run_id = rows.text(i, "run_id");
    run.G_err = rows.number(i, "G_err").value_or(0.0);
    run.short_window = rows.number(i, "short_window").value_or(0) != 0;
    branches.back().runs.push_back(std::move(run));
  }
  return branches;
}

CriticalPointAnalysis analyse_critical_points(std::vector<SizeCriticalPoints> sizes) {
  CriticalPointAnalysis analysis;
  analysis.sizes = std::move(sizes);
  std::vector<double> x_f, y_f, x_b, y_b, x_m, y_m;
  for (const SizeCriticalPoints& s : analysis.sizes) {
    if (s.forward) x_f.push_back(s.R_over_d), y_f.push_back(s.forward->Cv);
    if (s.backward) x_b.push_back(s.R_over_d), y_b.push_back(s.backward->Cv);
    if (s.mean()) x_m.push_back(s.R_over_d), y_m.push_back(*s.mean());
  }
  // Through two sizes a line always fits: no power law claimed there.
  const auto fit = [](const std::vector<double>& x, const std::vector<double>& y) {
    std::optional<PowerLawFit> f = fit_power_law(x, y);
    return f && f->points >= kMinSizesForFit ? f : std::nullopt;
  };
  analysis.forward_fit = fit(x_f, y_f);
  analysis.backward_fit = fit(x_b, y_b);
  analysis.mean_fit = fit(x_m, y_m);
  return analysis;
}

CriticalPointAnalysis analyse_critical_points(const ResultsDatabase& db, const std::string& study) {
  return analyse_critical_points(read_critical_points(db, study));
}

namespace {

// The axis ends just beyond the first and last Cv instead of at the next decade.
constexpr const char* kMarginsAroundCv =
    "set autoscale xfix\nset offsets graph 0.05, graph 0.05, 0, 0\n";

// One colour per R/d (gnuplot's line types 1, 2, ...), shared by the loop and G figures.
std::map<double, int> colour_per_size(const std::vector<LoopBranch>& branches) {
  std::map<double, int> colours;
  for (const LoopBranch& b : branches) colours.emplace(b.R_over_d, 0);
  int k = 1;
  for (auto& [size, colour] : colours) colour = k++;
  return colours;
}

std::string branch_title(const LoopBranch& branch, bool several_seeds) {
  std::string title = "R/d = " + display_number(branch.R_over_d) + ", " + branch.direction;
  if (several_seeds) title += ", seed " + std::to_string(branch.seed);
  return title;
}

bool several_seeds(const std::vector<LoopBranch>& branches) {
  for (const LoopBranch& b : branches)
    if (b.seed != branches.front().seed) return true;
  return false;
}

std::vector<double> all_Cv(const std::vector<LoopBranch>& branches) {
  std::vector<double> Cv;
  for (const LoopBranch& b : branches)
    for (const LoopRun& r : b.runs) Cv.push_back(r.Cv);
  return Cv;
}

// Loops and G share their data: Cv, Vavg, Vavg_err, G, converged per branch.
Figure loop_data_figure(const std::vector<LoopBranch>& branches, const std::string& study) {
  Figure figure;
  figure.sql = kHysteresisLoopSql;
  figure.sql_parameters = {study};
  const bool seeds = several_seeds(branches);
  for (const LoopBranch& branch : branches) {
    DataSeries s{branch_title(branch, seeds),
                 {"Cv_Pa_s", "Vavg", "Vavg_err", "G", "converged", "G_err", "short_window"},
                 {}};
    for (const LoopRun& r : branch.runs)
      s.rows.push_back({r.Cv, r.Vavg, r.Vavg_err, r.G, r.converged ? 1.0 : 0.0, r.G_err,
                        r.short_window ? 1.0 : 0.0});
    figure.add_series(std::move(s));
  }
  return figure;
}

std::string branch_style(const LoopBranch& branch, int colour) {
  // Forward solid with filled circles, backward dashed with open circles.
  const bool forward = branch.direction != "backward";
  return " lc " + std::to_string(colour) + (forward ? " dt 1 pt 7" : " dt 2 pt 6") + " lw 1.5";
}

// "plot" over every branch, one data block each, in the branch's colour and line style.
// With several seeds the key names each size and direction once ("..., 4 seeds"), not each
// seed's branch: they share colour and style, and a key of every branch would hide the loops.
std::string plot_branches(const std::vector<LoopBranch>& branches, const Figure& figure,
                          const std::string& columns) {
  const std::map<double, int> colours = colour_per_size(branches);
  std::map<std::pair<double, std::string>, int> seeds_per_line;
  for (const LoopBranch& b : branches) ++seeds_per_line[{b.R_over_d, b.direction}];
  const bool seeds = several_seeds(branches);
  std::set<std::pair<double, std::string>> titled;
  std::ostringstream gp;
  gp << "plot ";
  for (std::size_t i = 0; i < branches.size(); ++i) {
    const LoopBranch& b = branches[i];
    const std::pair<double, std::string> line{b.R_over_d, b.direction};
    std::string title = "notitle";
    if (!seeds)
      title = "title " + gnuplot_text(figure.series[i].title);
    else if (titled.insert(line).second)
      title = "title " + gnuplot_text(branch_title(b, false) + ", " +
                                      std::to_string(seeds_per_line.at(line)) + " seeds");
    gp << (i ? ", \\\n     " : "") << "data index " << i << " using " << columns
       << branch_style(b, colours.at(b.R_over_d)) << " " << title;
  }
  return gp.str();
}

}  // namespace

std::optional<Figure> hysteresis_loop_figure(const std::vector<LoopBranch>& branches,
                                             const std::string& study) {
  if (branches.empty()) return std::nullopt;
  Figure figure = loop_data_figure(branches, study);
  figure.name = "hysteresis_loops";
  figure.title = study + ": hysteresis loops";
  figure.caption =
      "Order parameter Vavg (time mean of V over the measurement window, error bars: its "
      "block standard error) vs Cv; solid lines and filled circles: forward branch (Cv "
      "ascending, each run from the previous run's final state), dashed lines and open "
      "circles: backward branch (Cv descending). One colour per R/d (thesis fig. 5.3).";
  std::ostringstream gp;
  gp << "set xlabel 'C_v [Pa s]'\n"
     << "set ylabel 'V_{avg}  (order parameter, units of (βR)^{1/2})'\n"
     << log_scale_if_wide("x", all_Cv(branches)) << kMarginsAroundCv
     << "set key top left\n"  // V rises with Cv: the upper left is empty
     << "set yrange [0:*]\n"
     << plot_branches(branches, figure, "1:2:3 with yerrorlines") << "\n";
  figure.gnuplot = gp.str();
  return figure;
}

std::optional<Figure> binder_cumulant_figure(const std::vector<LoopBranch>& branches,
                                             const std::string& study) {
  if (branches.empty()) return std::nullopt;
  Figure figure = loop_data_figure(branches, study);
  figure.name = "binder_cumulant";
  figure.title = study + ": Binder cumulant";
  figure.caption =
      "Binder cumulant G = 1 - <V^4> / (3 <V^2>^2) over each run's measurement window vs Cv, "
      "forward (solid) and backward (dashed) per R/d, error bars from the samples' "
      "autocorrelation (G_err); G = 2/3 for an ordered (rotating) crowd, 1/3 for a disordered "
      "one, a dip between marks a first-order transition (thesis fig. 5.4). Black squares: "
      "runs whose window spans fewer than 20 autocorrelation times of V (short_window), whose "
      "G and errors are not to be trusted.";
  std::ostringstream gp;
  gp << "set xlabel 'C_v [Pa s]'\n"
     << "set ylabel 'Binder cumulant G'\n"
     << log_scale_if_wide("x", all_Cv(branches)) << kMarginsAroundCv << "set key bottom right\n"
     << plot_branches(branches, figure, "1:4:6 with yerrorlines");
  std::size_t short_windows = 0;
  for (const LoopBranch& b : branches)
    for (const LoopRun& r : b.runs) short_windows += r.short_window ? 1 : 0;
  if (short_windows > 0) {
    bool titled = false;
    for (std::size_t i = 0; i < branches.size(); ++i) {
      if (std::none_of(branches[i].runs.begin(), branches[i].runs.end(),
                       [](const LoopRun& r) { return r.short_window; }))
        continue;  // a block without a valid point is a gnuplot warning
      gp << ", \\\n     data index " << i
         << " using 1:($7 > 0 ? $4 : 1/0) with points pt 4 ps 1.6 lc rgb 'black' "
         << (titled ? "notitle" : "title 'window < 20 τ_V'");
      titled = true;
    }
    figure.notes.push_back(std::to_string(short_windows) +
                           " run(s) have a window shorter than 20 autocorrelation times of V "
                           "(results.short_window): their G and errors are rough.");
  }
  gp << ", \\\n     2.0/3 with lines lc rgb 'black' dt 3 title 'G = 2/3 (ordered)'"
     << ", \\\n     1.0/3 with lines lc rgb 'gray40' dt 4 title 'G = 1/3 (disordered)'\n";
  figure.gnuplot = gp.str();
  return figure;
}

namespace {

// Markup: "C_{v,crit}^{forward} = 37.9 (R/d)^{-0.600 ± 0.03}".
std::string fit_formula(const std::string& what, const PowerLawFit& fit) {
  return "C_{v,crit}^{" + what + "} = " + display_number(fit.prefactor) + " (R/d)^{" +
         display_number(fit.exponent, 3) + " ± " + display_number(fit.exponent_error, 2) + "}";
}

std::string fit_note(const std::string& what, const PowerLawFit& fit) {
  return "Power-law fit, Cv_crit," + what + " = " + display_number(fit.prefactor) + " (R/d)^" +
         display_number(fit.exponent, 3) + " +- " + display_number(fit.exponent_error, 2) + " (" +
         std::to_string(fit.points) +
         " critical points, one per size and seed; exponent +- its standard error, r^2 = " +
         display_number(fit.r_squared, 3) + ").";
}

}  // namespace

std::optional<Figure> critical_point_figure(const CriticalPointAnalysis& analysis,
                                            const std::string& study) {
  if (analysis.sizes.empty()) return std::nullopt;
  Figure figure;
  figure.name = "critical_points";
  figure.title = study + ": critical points vs arena size";
  figure.caption =
      "Critical coordination Cv_crit of the forward branch, the backward branch and their "
      "mean vs R/d on log-log axes fitted to the points; error bars: half the bracket (the two "
      "Cv of the jump, refined where the study asks). Lines: least-squares power laws in "
      "log-log, drawn only through 3 sizes or more (thesis fig. 5.5). How each point was "
      "located: see 'Critical points' above.";
  figure.sql = kCriticalPointSql;
  figure.sql_parameters = {study};
  DataSeries forward{"forward", {"R_over_d", "Cv_crit_forward", "half_spacing"}, {}};
  DataSeries backward{"backward", {"R_over_d", "Cv_crit_backward", "half_spacing"}, {}};
  DataSeries mean{"mean", {"R_over_d", "Cv_crit_mean", "half_spread"}, {}};
  std::vector<double> sizes, Cv;
  std::size_t sizes_with_mean = 0;
  for (const SizeCriticalPoints& s : analysis.sizes) {
    sizes.push_back(s.R_over_d);
    if (s.forward) {
      const double half = 0.5 * std::abs(s.forward->Cv_after - s.forward->Cv_before);
      forward.rows.push_back({s.R_over_d, s.forward->Cv, half});
      Cv.insert(Cv.end(), {s.forward->Cv - half, s.forward->Cv + half});
    }
    if (s.backward) {
      const double half = 0.5 * std::abs(s.backward->Cv_after - s.backward->Cv_before);
      backward.rows.push_back({s.R_over_d, s.backward->Cv, half});
      Cv.insert(Cv.end(), {s.backward->Cv - half, s.backward->Cv + half});
    }
    if (s.mean()) {
      mean.rows.push_back({s.R_over_d, *s.mean(), 0.5 * std::abs(s.forward->Cv - s.backward->Cv)});
      ++sizes_with_mean;
    }
  }
  const bool any_point = !forward.rows.empty() || !backward.rows.empty();
  figure.add_series(std::move(forward));
  figure.add_series(std::move(backward));
  figure.add_series(std::move(mean));

  const double lo = *std::min_element(sizes.begin(), sizes.end());
  const double hi = *std::max_element(sizes.begin(), sizes.end());
  std::ostringstream gp;
  gp << "set logscale xy\n"
     << "set xlabel 'R/d'\n"
     << "set ylabel 'C_{v,crit} [Pa s]'\n"
     << "set xrange [" << gnuplot_number(lo / 1.25) << ":" << gnuplot_number(hi * 1.25) << "]\n"
     << tics_at("x", sizes) << "set key top right\n";
  if (!any_point) {
    gp << "set label 1 'no branch has a significant jump of V_{avg}' at graph 0.5, 0.5 center\n"
       << "set yrange [0.1:10]\n";
  } else {
    gp << fitted_log_axis("y", Cv);  // not the decades around the points
  }
  const auto fit_line = [&](const std::optional<PowerLawFit>& fit, const std::string& name,
                            const std::string& what, int colour, std::string& plot) {
    if (!fit) return;
    gp << name << "(x) = " << gnuplot_number(fit->prefactor) << " * x**("
       << gnuplot_number(fit->exponent) << ")\n";
    plot += ", \\\n     " + name + "(x) with lines lc " + std::to_string(colour) + " dt 2 title " +
            gnuplot_quote("fit: " + fit_formula(what, *fit));
    figure.notes.push_back(fit_note(what, *fit));
  };
  std::string plot =
      "plot data index 0 using 1:2:3 with yerrorbars pt 9 ps 1.5 lc 1 title 'C_{v,crit} "
      "forward', \\\n     data index 1 using 1:2:3 with yerrorbars pt 11 ps 1.5 lc 2 title "
      "'C_{v,crit} backward', \\\n     data index 2 using 1:2 with points pt 7 ps 1.5 lc 3 title "
      "'C_{v,crit} mean'";
  fit_line(analysis.forward_fit, "fit_forward", "forward", 1, plot);
  fit_line(analysis.backward_fit, "fit_backward", "backward", 2, plot);
  fit_line(analysis.mean_fit, "fit_mean", "mean", 3, plot);
  if (analysis.mean_fit) {
    // The exponent on the figure itself, not only in the legend.
    gp << "set label 2 "
       << gnuplot_quote("exponent (mean): " + display_number(analysis.mean_fit->exponent, 3) +
                        " ± " + display_number(analysis.mean_fit->exponent_error, 2))
       << " at graph 0.04, 0.08 font ',14'\n";
  } else if (any_point) {
    if (!analysis.forward_fit && !analysis.backward_fit)
      gp << "set label 2 "
         << gnuplot_quote("no power law: points at " + std::to_string(sizes.size()) +
                          " size(s); a fit needs " + std::to_string(kMinSizesForFit) + " or more")
         << " at graph 0.04, 0.08\n";
    figure.notes.push_back("No power-law fit: critical points on both branches at " +
                           std::to_string(sizes_with_mean) + " size(s); a fit needs " +
                           std::to_string(kMinSizesForFit) +
                           " or more (a line through two sizes always fits, so it tests "
                           "nothing and its exponent has no error): the points only.");
  }
  gp << plot << "\n";
  figure.gnuplot = gp.str();
  return figure;
}

}  // namespace sweep::results
