#include "sweep/results/impulse_figures.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

namespace sweep::results {

const char* const kImpulseProbeSql = R"sql(SELECT p.direction, p.mode, p.r0_over_R, p.x0_over_R,
       p.y0_over_R, p.u, r.seed, p.fraction, p.Vavg, p.ordered, p.transitioned, p.search
FROM probes p JOIN runs r ON r.run_id = p.run_id
WHERE p.study = ?1 AND r.status = 'done' AND p.Vavg IS NOT NULL
ORDER BY p.direction, p.mode, p.u, r.seed, p.fraction)sql";

const char* const kImpulseThresholdSql = R"sql(SELECT direction, mode, r0_over_R, x0_over_R,
       y0_over_R, u, seed, f_low, f_high, f_crit, probes, search
FROM impulse_thresholds
WHERE study = ?1
ORDER BY direction, mode, u, seed)sql";

namespace {

// "stripe r0/R = 0.7", "offcentre (0.5, 0) R", "dispersed", "centre".
std::string mode_text(const SqlRows& rows, std::size_t i) {
  const std::string mode = rows.text(i, "mode");
  if (mode == "stripe" && rows.number(i, "r0_over_R"))
    return mode + " r0/R = " + display_number(*rows.number(i, "r0_over_R"));
  if (mode == "offcentre" && rows.number(i, "x0_over_R"))
    return mode + " (" + display_number(*rows.number(i, "x0_over_R")) + ", " +
           display_number(rows.number(i, "y0_over_R").value_or(0)) + ") R";
  return mode;
}

bool several_seeds(const SqlRows& rows) {
  std::set<double> seeds;
  for (std::size_t i = 0; i < rows.size(); ++i) seeds.insert(rows.number_or_nan(i, "seed"));
  return seeds.size() > 1;
}

// The study's threshold between ordered and not (probe.ordered_V), 0.2 when not given.
double ordered_threshold(const ResultsDatabase& db, const std::string& study) {
  const SqlRows rows = db.query("SELECT study_json FROM studies WHERE name = ?1", {study});
  if (rows.empty()) return 0.2;
  const nlohmann::json document = nlohmann::json::parse(rows.text(0, "study_json"), nullptr, false);
  if (document.is_discarded()) return 0.2;
  const nlohmann::json* probe = document.contains("probe") ? &document["probe"] : nullptr;
  if (probe && probe->is_object() && probe->contains("ordered_V") &&
      (*probe)["ordered_V"].is_number())
    return (*probe)["ordered_V"].get<double>();
  return 0.2;
}

}  // namespace

std::vector<Figure> impulse_figures(const ResultsDatabase& db, const std::string& study) {
  std::vector<Figure> figures;
  const double threshold = ordered_threshold(db, study);
  const SqlRows probes = db.query(kImpulseProbeSql, {study});
  const bool seeds = several_seeds(probes);
  for (const std::string direction : {"forward", "backward"}) {
    Figure figure;
    figure.name = "impulse_final_V_" + direction;
    figure.title = study + ": " + direction + " impulses, final V vs fraction";
    figure.caption =
        "Vavg at the end of each bisection probe vs the fraction f of agents kicked, one curve "
        "per mode and impulse magnitude u (in units of sqrt(beta R)); " +
        std::string(direction == "forward"
                        ? "forward: kicks along the tangent applied to the disordered state"
                        : "backward: kicks against the rotation applied to the rotating state") +
        ". The dotted line is the study's ordered threshold probe.ordered_V (thesis fig. 5.13).";
    figure.sql = kImpulseProbeSql;
    figure.sql_parameters = {study};
    std::map<std::string, std::size_t> by_search;
    std::map<std::string, int> colour_of_mode;
    std::ostringstream gp;
    std::string plot;
    for (std::size_t i = 0; i < probes.size(); ++i) {
      if (probes.text(i, "direction") != direction) continue;
      const std::string search = probes.text(i, "search");
      if (!by_search.count(search)) {
        std::string title =
            mode_text(probes, i) + ", u = " + display_number(probes.number_or_nan(i, "u"));
        if (seeds) title += ", seed " + probes.text(i, "seed");
        const std::string mode = mode_text(probes, i);
        if (!colour_of_mode.count(mode))
          colour_of_mode[mode] = static_cast<int>(colour_of_mode.size()) + 1;
        const std::size_t index =
            figure.add_series({title, {"fraction", "Vavg", "transitioned"}, {}});
        by_search[search] = index;
        // Colour per mode, point type per u (in order of appearance).
        const int point = 5 + 2 * static_cast<int>(index % 4);
        plot += std::string(plot.empty() ? "plot " : ", \\\n     ") + "data index " +
                std::to_string(index) + " using 1:2 with linespoints lc " +
                std::to_string(colour_of_mode[mode]) + " pt " + std::to_string(point) + " title " +
                gnuplot_text(title);
      }
      figure.series[by_search[search]].rows.push_back({probes.number_or_nan(i, "fraction"),
                                                       probes.number_or_nan(i, "Vavg"),
                                                       probes.number_or_nan(i, "transitioned")});
    }
    if (figure.series.empty()) continue;
    for (DataSeries& s : figure.series)
      std::sort(s.rows.begin(), s.rows.end());  // a curve along f, not in probing order
    gp << "set xlabel 'fraction of agents kicked f'\n"
       << "set ylabel 'V_{avg} after the impulse'\n"
       << "set xrange [0:1]\n"
       << "set yrange [0:*]\n"
       << "set key outside right top font ',9'\n"
       << plot << ", \\\n     " << gnuplot_number(threshold)
       << " with lines lc rgb 'black' dt 3 title "
       << gnuplot_text("ordered_V = " + display_number(threshold)) << "\n";
    figure.gnuplot = gp.str();
    figures.push_back(std::move(figure));
  }

  const SqlRows thresholds = db.query(kImpulseThresholdSql, {study});
  if (thresholds.empty()) return figures;
  Figure figure;
  figure.name = "impulse_critical_fraction";
  figure.title = study + ": critical fraction vs impulse magnitude";
  figure.caption =
      "Critical fraction f_crit (midpoint of the last fraction that did not change the state "
      "and the first that did; error bars span the two) vs the impulse magnitude u, per mode; "
      "solid: forward (disordered -> ordered), dashed: backward (rotation destroyed) (thesis "
      "fig. 5.13).";
  figure.sql = kImpulseThresholdSql;
  figure.sql_parameters = {study};
  const bool threshold_seeds = several_seeds(thresholds);
  std::map<std::string, std::size_t> by_curve;
  std::map<std::string, int> colour_of_mode;
  std::string plot;
  std::ostringstream table;
  table << "| direction | mode | u | seed | f_low | f_high | f_crit | probes |\n"
        << "|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < thresholds.size(); ++i) {
    const std::string direction = thresholds.text(i, "direction");
    const std::string mode = mode_text(thresholds, i);
    std::string title = mode + ", " + direction;
    if (threshold_seeds) title += ", seed " + thresholds.text(i, "seed");
    if (!colour_of_mode.count(mode))
      colour_of_mode[mode] = static_cast<int>(colour_of_mode.size()) + 1;
    if (!by_curve.count(title)) {
      const std::size_t index = figure.add_series({title, {"u", "f_crit", "f_low", "f_high"}, {}});
      by_curve[title] = index;
      const bool forward = direction == "forward";
      plot += std::string(plot.empty() ? "plot " : ", \\\n     ") + "data index " +
              std::to_string(index) + " using 1:2:3:4 with yerrorlines lc " +
              std::to_string(colour_of_mode[mode]) + (forward ? " dt 1 pt 7" : " dt 2 pt 6") +
              " title " + gnuplot_text(title);
    }
    const double f_high = thresholds.number_or_nan(i, "f_high");
    const double f_low =
        thresholds.number(i, "f_low").value_or(std::isfinite(f_high) ? 0.0 : std::nan(""));
    figure.series[by_curve[title]].rows.push_back(
        {thresholds.number_or_nan(i, "u"), 0.5 * (f_low + f_high), f_low, f_high});
    table << "| " << direction << " | " << mode << " | " << thresholds.text(i, "u") << " | "
          << thresholds.text(i, "seed") << " | " << display_number(f_low) << " | "
          << (std::isfinite(f_high) ? display_number(f_high) : std::string("none transitioned"))
          << " | " << display_number(0.5 * (f_low + f_high)) << " | "
          << thresholds.text(i, "probes") << " |\n";
  }
  std::ostringstream gp;
  gp << "set xlabel 'impulse magnitude u [(βR)^{1/2}]'\n"
     << "set ylabel 'critical fraction f_{crit}'\n"
     << "set yrange [0:*]\n"  // fitted to the brackets: critical fractions are often small
     << "set offsets graph 0.05, graph 0.05, graph 0.1, 0\n"
     << "set key outside right top font ',9'\n"
     << plot << "\n";
  figure.gnuplot = gp.str();
  figure.notes.push_back(
      "Critical fractions (impulse_thresholds view; f_low missing: every "
      "probed fraction changed the state, taken as 0):\n\n" +
      table.str());
  figures.push_back(std::move(figure));
  return figures;
}

}  // namespace sweep::results
