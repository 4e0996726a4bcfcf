#include "sweep/results/ensemble_figures.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace sweep::results {

const char* const kEnsembleSql = R"sql(SELECT R_over_d, direction, rule, seeds, seeds_with_point,
       Cv_crit, Cv_crit_se, Cv_crit_min, Cv_crit_max, Cv_crit_err_mean
FROM critical_point_ensembles
WHERE study = ?1
ORDER BY rule, CASE direction WHEN 'forward' THEN 0 ELSE 1 END, R_over_d)sql";

const char* const kLoopWidthSql = R"sql(SELECT R_over_d, rule, seeds, width, width_se,
       width_min, width_max
FROM loop_widths
WHERE study = ?1
ORDER BY rule, R_over_d)sql";

const char* const kOrderingTimeSql = R"sql(SELECT R_over_d, direction, Cv, runs, changed,
       time_s, time_s_se, time_s_min, time_s_max, watched_s, short_windows
FROM ordering_times
WHERE study = ?1 AND changed > 0
ORDER BY CASE direction WHEN 'forward' THEN 0 ELSE 1 END, R_over_d, Cv)sql";

std::vector<EnsemblePoint> read_critical_point_ensembles(const ResultsDatabase& db,
                                                         const std::string& study) {
  const SqlRows rows = db.query(kEnsembleSql, {study});
  std::vector<EnsemblePoint> points;
  for (std::size_t i = 0; i < rows.size(); ++i)
    points.push_back({rows.number_or_nan(i, "R_over_d"), rows.text(i, "direction"),
                      rows.text(i, "rule"),
                      static_cast<std::size_t>(rows.number(i, "seeds").value_or(0)),
                      static_cast<std::size_t>(rows.number(i, "seeds_with_point").value_or(0)),
                      rows.number_or_nan(i, "Cv_crit"), rows.number_or_nan(i, "Cv_crit_se"),
                      rows.number_or_nan(i, "Cv_crit_min"), rows.number_or_nan(i, "Cv_crit_max"),
                      rows.number_or_nan(i, "Cv_crit_err_mean")});
  return points;
}

EnsembleFit fit_ensemble(const std::vector<EnsemblePoint>& points, const std::string& direction,
                         const std::string& rule) {
  EnsembleFit out{direction, rule, std::nullopt, ""};
  std::vector<double> x, y, err;
  bool floored = false;
  for (const EnsemblePoint& p : points)
    if (p.direction == direction && p.rule == rule && std::isfinite(p.mean)) {
      x.push_back(p.R_over_d);
      y.push_back(p.mean);
      const double n = static_cast<double>(p.seeds_with_point);
      const double floor = n >= 2 && p.resolution > 0 ? p.resolution / std::sqrt(n) : NAN;
      floored = floored || (p.se == 0 && std::isfinite(floor));
      err.push_back(p.se > 0 ? p.se : floor);
    }
  const std::string what = "Cv_crit," + direction + " (" + rule + " rule)";
  if (x.size() < kMinSizesForFit) {
    out.note = "No power law of " + what + ": it needs points at " +
               std::to_string(kMinSizesForFit) + " or more sizes (" + std::to_string(x.size()) +
               " here; a line through two always fits, so it would test nothing).";
    return out;
  }
  out.fit = fit_power_law_weighted(x, y, err);
  std::string how =
      out.fit && floored
          ? " A size whose seeds all fell in one bracket (SE 0) is weighted by its resolution / "
            "sqrt(seeds)."
          : "";
  if (!out.fit) {
    out.fit = fit_power_law(x, y);
    how =
        " Unweighted: a size has fewer than 2 seeds with a point, so no standard error to "
        "weight by.";
  }
  if (!out.fit) {
    out.note = "No power law of " + what + ": its sizes do not give a slope.";
    return out;
  }
  out.note = "Power law " + what + " = " + display_number(out.fit->prefactor) + " (R/d)^" +
             display_number(out.fit->exponent, 3) + ": " + describe_fit(*out.fit) + "." + how;
  return out;
}

std::optional<Figure> ensemble_critical_point_figure(const std::vector<EnsemblePoint>& points,
                                                     const std::string& study,
                                                     const std::string& rule) {
  Figure figure;
  figure.name = "ensemble_critical_points_" + rule;
  figure.title = study + ": critical points over seeds (" + rule + " rule)";
  figure.caption =
      "Cv_crit by the " + rule +
      " rule, mean over seeds vs R/d on log-log axes, forward and backward branch; error "
      "bars: the standard error of the mean over seeds (not the bisection bracket); thin "
      "bars: the seeds' min..max. Lines: power laws fitted in log-log, weighted by those "
      "errors. The `critical_point_ensembles` view.";
  figure.sql = kEnsembleSql;
  figure.sql_parameters = {study};
  std::vector<double> sizes, Cv;
  for (const char* direction : {"forward", "backward"}) {
    DataSeries s{
        direction,
        {"R_over_d", "Cv_crit_mean", "Cv_crit_se", "min", "max", "seeds_with_point", "seeds"},
        {}};
    for (const EnsemblePoint& p : points)
      if (p.direction == direction && p.rule == rule && std::isfinite(p.mean)) {
        s.rows.push_back({p.R_over_d, p.mean, std::isfinite(p.se) ? p.se : 0.0, p.min, p.max,
                          static_cast<double>(p.seeds_with_point), static_cast<double>(p.seeds)});
        sizes.push_back(p.R_over_d);
        Cv.insert(Cv.end(), {p.min, p.max, p.mean - p.se, p.mean + p.se});
      }
    figure.add_series(std::move(s));
  }
  if (sizes.empty()) return std::nullopt;
  const double lo = *std::min_element(sizes.begin(), sizes.end());
  const double hi = *std::max_element(sizes.begin(), sizes.end());
  std::ostringstream gp;
  gp << "set logscale xy\nset xlabel 'R/d'\nset ylabel 'C_{v,crit} [Pa s]'\n"
     << "set xrange [" << gnuplot_number(lo / 1.25) << ":" << gnuplot_number(hi * 1.25) << "]\n"
     << tics_at("x", sizes) << fitted_log_axis("y", Cv) << "set key top right\n";
  // Only blocks with points: gnuplot fails on an empty `index`.
  std::string plot;
  for (int index = 0; index < 2; ++index) {
    const std::string direction = index == 0 ? "forward" : "backward";
    const std::string c = std::to_string(index + 1);
    const EnsembleFit fit = fit_ensemble(points, direction, rule);
    figure.notes.push_back(fit.note);
    if (figure.series[static_cast<std::size_t>(index)].rows.empty()) continue;
    const std::string block = "data index " + std::to_string(index);
    plot += std::string(plot.empty() ? "plot " : ", \\\n     ") + block +
            " using 1:2:4:5 with yerrorbars lw 0.5 lc " + c + " pt 0 notitle, \\\n     " + block +
            " using 1:2:3 with yerrorbars lw 1.5 lc " + c + " pt " + (index ? "11" : "9") +
            " ps 1.5 title " + gnuplot_quote("C_{v,crit} " + direction + " (mean ± SE)");
    if (!fit.fit) continue;
    const std::string name = "fit_" + direction;
    gp << name << "(x) = " << gnuplot_number(fit.fit->prefactor) << " * x**("
       << gnuplot_number(fit.fit->exponent) << ")\n";
    std::string label = "(R/d)^{" + display_number(fit.fit->exponent, 3) + " ± " +
                        display_number(fit.fit->exponent_error, 2) + "}";
    if (fit.fit->weighted && fit.fit->dof > 0)
      label += ", χ^2/dof = " + display_number(fit.fit->chi_squared, 3) + "/" +
               std::to_string(fit.fit->dof) + ", p = " + display_number(fit.fit->p_value, 2);
    plot += ", \\\n     " + name + "(x) with lines dt 2 lc " + c + " title " +
            gnuplot_quote("fit: " + label);
  }
  gp << plot << "\n";
  figure.gnuplot = gp.str();
  return figure;
}

std::optional<Figure> loop_width_figure(const ResultsDatabase& db, const std::string& study) {
  const SqlRows rows = db.query(kLoopWidthSql, {study});
  if (rows.empty()) return std::nullopt;
  Figure figure;
  figure.name = "loop_widths";
  figure.title = study + ": hysteresis loop width over seeds";
  figure.caption =
      "Loop width Cv_crit,forward - Cv_crit,backward of each seed, mean over the seeds with "
      "both points vs R/d, per rule; error bars: standard error over seeds. Below 0: the "
      "backward point lies above the forward one (a gradual backward branch by the jump rule). "
      "The `loop_widths` view.";
  figure.sql = kLoopWidthSql;
  figure.sql_parameters = {study};
  std::vector<double> sizes;
  for (const char* rule : {"jump", "half_height"}) {
    DataSeries s{std::string(rule) + " rule", {"R_over_d", "width", "width_se", "seeds"}, {}};
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (rows.text(i, "rule") == rule) {
        s.rows.push_back({rows.number_or_nan(i, "R_over_d"), rows.number_or_nan(i, "width"),
                          rows.number(i, "width_se").value_or(0.0),
                          rows.number_or_nan(i, "seeds")});
        sizes.push_back(rows.number_or_nan(i, "R_over_d"));
      }
    figure.add_series(std::move(s));
  }
  std::ostringstream gp;
  gp << "set xlabel 'R/d'\nset ylabel 'loop width [Pa s]'\n"
     << tics_at("x", sizes) << "set offsets graph 0.05, graph 0.05, 0, 0\nset key top right\n"
     << "plot ";
  const char* styles[] = {" lc 1 pt 7 title 'jump rule'",
                          " lc 2 pt 5 dt 2 title 'half-height rule'"};
  for (std::size_t index = 0; index < 2; ++index)
    if (!figure.series[index].rows.empty())
      gp << "data index " << index << " using 1:2:3 with yerrorlines" << styles[index]
         << ", \\\n     ";
  gp << "0 with lines lc rgb 'gray40' dt 3 notitle\n";
  figure.gnuplot = gp.str();
  return figure;
}

std::optional<Figure> ordering_time_figure(const ResultsDatabase& db, const std::string& study) {
  const SqlRows rows = db.query(kOrderingTimeSql, {study});
  if (rows.empty()) return std::nullopt;
  Figure figure;
  figure.name = "ordering_times";
  figure.title = study + ": time to order (and to disorder)";
  figure.caption =
      "Mean first-passage time over seeds vs Cv: forward runs (solid) that started "
      "disordered (from a disordered parent or a fresh start) and ordered, from the start of "
      "the run until the centred 10 s mean of V crosses halfway to the run's Vavg (time to "
      "order); backward runs (dashed) that started ordered and disordered, the same toward "
      "disorder. Labels k/n: of the n runs that started in the other state, k changed; the "
      "others are censored at their length (`watched_s`), so where k < n the mean is over the "
      "quicker ones. Runs that started in the branch's own state (forward above the jump) "
      "have no passage and are left out. Error bars: standard error over seeds. One colour "
      "per R/d. The `ordering_times` view.";
  figure.sql = kOrderingTimeSql;
  figure.sql_parameters = {study};
  std::map<std::pair<std::string, double>, std::size_t> block;
  std::map<double, int> colours;
  for (std::size_t i = 0; i < rows.size(); ++i)
    colours.emplace(rows.number_or_nan(i, "R_over_d"), 0);
  int k = 1;
  for (auto& [size, colour] : colours) colour = k++;
  std::vector<double> Cv;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string direction = rows.text(i, "direction");
    const double R_over_d = rows.number_or_nan(i, "R_over_d");
    const auto key = std::make_pair(direction, R_over_d);
    if (!block.count(key))
      block[key] =
          figure.add_series({"R/d = " + display_number(R_over_d) + ", " + direction,
                             {"Cv_Pa_s", "time_s", "time_s_se", "changed", "runs", "watched_s"},
                             {}});
    figure.series[block[key]].rows.push_back(
        {rows.number_or_nan(i, "Cv"), rows.number_or_nan(i, "time_s"),
         rows.number(i, "time_s_se").value_or(0.0), rows.number_or_nan(i, "changed"),
         rows.number_or_nan(i, "runs"), rows.number_or_nan(i, "watched_s")});
    Cv.push_back(rows.number_or_nan(i, "Cv"));
  }
  std::ostringstream gp;
  gp << "set xlabel 'C_v [Pa s]'\nset ylabel 'time to change state [s]'\n"
     << "set offsets graph 0.05, graph 0.05, 0, 0\nset key top right\nset yrange [0:*]\nplot ";
  bool first = true;
  for (const auto& [key, index] : block) {
    const bool forward = key.first != "backward";
    gp << (first ? "" : ", \\\n     ") << "data index " << index
       << " using 1:2:3 with yerrorlines lc " << colours.at(key.second)
       << (forward ? " dt 1 pt 7" : " dt 2 pt 6") << " title "
       << gnuplot_text(figure.series[index].title) << ", \\\n     data index " << index
       << " using 1:2:(sprintf('%d/%d', int($4), int($5))) with labels offset 0, 0.8"
       << " font ',7' tc lt " << colours.at(key.second) << " notitle";
    first = false;
  }
  gp << "\n";
  figure.gnuplot = gp.str();
  return figure;
}

}  // namespace sweep::results
