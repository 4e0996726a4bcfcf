#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "drum_regime_order.hpp"
#include "seed_spread.hpp"
#include "sweep/results/slurry_figures.hpp"

namespace sweep::results {

const char* const kDrumRegimeSql = R"sql(SELECT Cv, Fr, rpm, D, fill, seed, regime, wall_follow,
       airborne, coverage, V_s, fluidized_depth, run_id
FROM drum_regimes
WHERE study = ?1
ORDER BY Cv, Fr, seed)sql";

const char* const kDrumDeltaSql = R"sql(SELECT Cv, Fr, rpm, wall_spacing, friction, seeds, delta,
       delta_spread, delta_err_mean, delta_thesis, wall_follow, wall_follow_spread, regimes
FROM drum_depth_summary
WHERE study = ?1
ORDER BY wall_spacing, friction, Fr, Cv)sql";

namespace {

const char* const kRegimeMapCaption =
    "Regime of each drum run over the coordination (viscosity-like) coefficient Cv and the "
    "Froude number Fr = omega^2 (D/2) / |g|, coloured and labelled by regime (thesis fig. "
    "4.1). The regime is classified from the window's mean wall_follow, airborne fraction "
    "and wall coverage (thresholds in docs/model.md: centrifuging, then cataracting, then "
    "slipping, else rolling).";

// The runs at one (Cv, Fr): their seeds, and the values of other swept axes.
struct RegimeCell {
  std::vector<std::string> regimes;
  std::vector<double> wall_follow, airborne, coverage;
};

// Several runs at a point: the regime most of them gave, coloured, with k/n beside it (as
// the crowd's phase maps give the fraction that ordered), and ringed where they disagree.
// nullopt for a study of one seed (the map of single runs below).
std::optional<Figure> pooled_regime_map(const SqlRows& rows, const std::string& study) {
  if (!several_seeds(rows)) return std::nullopt;
  std::map<std::pair<double, double>, RegimeCell> cells;
  std::vector<double> Cv, Fr;
  std::vector<std::string> order = regime_order();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    RegimeCell& cell = cells[{rows.number_or_nan(i, "Cv"), rows.number_or_nan(i, "Fr")}];
    cell.regimes.push_back(rows.text(i, "regime"));
    cell.wall_follow.push_back(rows.number_or_nan(i, "wall_follow"));
    cell.airborne.push_back(rows.number_or_nan(i, "airborne"));
    cell.coverage.push_back(rows.number_or_nan(i, "coverage"));
    Cv.push_back(rows.number_or_nan(i, "Cv"));
    Fr.push_back(rows.number_or_nan(i, "Fr"));
    if (std::find(order.begin(), order.end(), rows.text(i, "regime")) == order.end())
      order.push_back(rows.text(i, "regime"));
  }
  Figure figure;
  figure.name = "drum_regimes";
  figure.title = study + ": drum regimes over (Cv, Fr), over the seeds";
  figure.caption = std::string(kRegimeMapCaption) +
                   " Several runs share a point (its seeds, and the values of other swept "
                   "axes): the colour is the regime most of them gave (a tie goes to the "
                   "slower regime), k/n beside it how many of the n gave it; ringed where they "
                   "disagree, with a dot and k/n below for each regime fewer of them gave.";
  figure.sql = kDrumRegimeSql;
  figure.sql_parameters = {study};
  std::ostringstream gp;
  gp << "set xlabel 'C_v [Pa s]'\nset ylabel 'Fr = ω^2 R / g'\n"
     << log_scale_if_wide("x", Cv) << log_scale_if_wide("y", Fr) << "set autoscale fix\n"
     << "set offsets graph 0.1, graph 0.25, graph 0.1, graph 0.1\n"
     << "set key outside right top\nplot ";
  DataSeries split{"seeds disagree", {"Cv_Pa_s", "Fr", "majority", "runs"}, {}};
  bool first = true;
  for (std::size_t k = 0; k < order.size(); ++k) {
    DataSeries s{
        order[k], {"Cv_Pa_s", "Fr", "wall_follow", "airborne", "coverage", "majority", "runs"}, {}};
    for (const auto& [point, cell] : cells) {
      const Majority m = majority_of(cell.regimes, order);
      if (m.label != order[k]) continue;
      s.rows.push_back({point.first, point.second, seed_spread(cell.wall_follow).mean,
                        seed_spread(cell.airborne).mean, seed_spread(cell.coverage).mean,
                        static_cast<double>(m.count), static_cast<double>(m.runs)});
      if (!m.unanimous())
        split.rows.push_back(
            {point.first, point.second, static_cast<double>(m.count), static_cast<double>(m.runs)});
    }
    if (s.rows.empty()) continue;
    const std::string colour = regime_colour(k);
    const std::size_t index = figure.add_series(std::move(s));
    gp << (first ? "" : ", \\\n     ") << "data index " << index
       << " using 1:2 with points pt 7 ps 2.5 lc rgb '" << colour << "' title "
       << gnuplot_text(order[k]) << ", \\\n     data index " << index << " using 1:2:(sprintf("
       << gnuplot_text(order[k] + " %d/%d")
       << ", $6, $7)) with labels offset 0, 1.4 font ',8' tc rgb '" << colour << "' notitle";
    first = false;
  }
  // The regimes fewer seeds gave: a dot of their colour inside the ring and "name k/n"
  // below, so that a regime no point's majority gave still shows on the map.
  for (std::size_t k = 0; k < order.size(); ++k) {
    DataSeries minority{order[k] + " (fewer seeds)", {"Cv_Pa_s", "Fr", "count", "runs"}, {}};
    bool has_majority = false;
    for (const auto& [point, cell] : cells) {
      const Majority m = majority_of(cell.regimes, order);
      has_majority = has_majority || m.label == order[k];
      const auto count = std::count(cell.regimes.begin(), cell.regimes.end(), order[k]);
      if (m.label != order[k] && count > 0)
        minority.rows.push_back(
            {point.first, point.second, static_cast<double>(count), static_cast<double>(m.runs)});
    }
    if (minority.rows.empty()) continue;
    const std::string colour = regime_colour(k);
    const std::size_t index = figure.add_series(std::move(minority));
    gp << ", \\\n     data index " << index << " using 1:2 with points pt 7 ps 1.1 lc rgb '"
       << colour << "' " << (has_majority ? "notitle" : "title " + gnuplot_text(order[k]))
       << ", \\\n     data index " << index << " using 1:2:(sprintf("
       << gnuplot_text(order[k] + " %d/%d")
       << ", $3, $4)) with labels offset 0, -1.6 font ',8' tc rgb '" << colour << "' notitle";
  }
  if (!split.rows.empty()) {
    const std::size_t index = figure.add_series(std::move(split));
    gp << ", \\\n     data index " << index
       << " using 1:2 with points pt 6 ps 3.4 lc rgb 'black' title 'seeds disagree'";
  }
  gp << "\n";
  figure.gnuplot = gp.str();
  figure.notes.push_back(
      "Several runs share a point of this map (seeds or other axes): wall_follow, airborne and "
      "coverage in the data file are their means.");
  return figure;
}

}  // namespace

std::optional<Figure> drum_regime_map_figure(const ResultsDatabase& db, const std::string& study) {
  const SqlRows rows = db.query(kDrumRegimeSql, {study});
  if (rows.empty()) return std::nullopt;
  if (const auto pooled = pooled_regime_map(rows, study)) return pooled;
  Figure figure;
  figure.name = "drum_regimes";
  figure.title = study + ": drum regimes over (Cv, Fr)";
  figure.caption = kRegimeMapCaption;
  figure.sql = kDrumRegimeSql;
  figure.sql_parameters = {study};
  std::vector<double> Cv, Fr;
  std::vector<std::string> order = regime_order();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    Cv.push_back(rows.number_or_nan(i, "Cv"));
    Fr.push_back(rows.number_or_nan(i, "Fr"));
    if (std::find(order.begin(), order.end(), rows.text(i, "regime")) == order.end())
      order.push_back(rows.text(i, "regime"));
  }
  std::ostringstream gp;
  gp << "set xlabel 'C_v [Pa s]'\nset ylabel 'Fr = ω^2 R / g'\n"
     << log_scale_if_wide("x", Cv) << log_scale_if_wide("y", Fr) << "set autoscale fix\n"
     << "set offsets graph 0.1, graph 0.25, graph 0.1, graph 0.1\n"
     << "set key outside right top\nplot ";
  bool first = true;
  for (std::size_t k = 0; k < order.size(); ++k) {
    DataSeries s{order[k], {"Cv_Pa_s", "Fr", "wall_follow", "airborne", "coverage"}, {}};
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (rows.text(i, "regime") == order[k])
        s.rows.push_back({Cv[i], Fr[i], rows.number_or_nan(i, "wall_follow"),
                          rows.number_or_nan(i, "airborne"), rows.number_or_nan(i, "coverage")});
    if (s.rows.empty()) continue;
    const std::string colour = regime_colour(k);
    const std::size_t index = figure.add_series(std::move(s));
    gp << (first ? "" : ", \\\n     ") << "data index " << index
       << " using 1:2 with points pt 7 ps 2.5 lc rgb '" << colour << "' title "
       << gnuplot_text(order[k]) << ", \\\n     data index " << index << " using 1:2:("
       << gnuplot_text(order[k]) << ") with labels offset 0, 1.4 font ',8' tc rgb '" << colour
       << "' notitle";
    first = false;
  }
  gp << "\n";
  figure.gnuplot = gp.str();
  return figure;
}

std::optional<Figure> drum_delta_figure(const ResultsDatabase& db, const std::string& study) {
  const SqlRows rows = db.query(kDrumDeltaSql, {study});
  if (rows.empty()) return std::nullopt;
  Figure figure;
  figure.name = "drum_delta";
  figure.title = study + ": fluidized depth delta over the seeds";
  figure.caption =
      "The fluidized depth delta (where the mean velocity profile below the free surface "
      "first crosses zero) against Cv: the mean over the seeds with their spread (sample "
      "standard deviation; none for a single seed), one curve per drum speed, wall spacing "
      "and friction (view drum_depth_summary). Dashed: the thesis' 27 mm for Liao's drum "
      "(fig. 4.2), where the study runs it.";
  figure.sql = kDrumDeltaSql;
  figure.sql_parameters = {study};
  std::map<std::string, DataSeries> groups;
  std::vector<double> Cv;
  bool liao = false;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double mu = rows.number(i, "friction").value_or(0);
    const std::string title = "Fr " + display_number(rows.number_or_nan(i, "Fr")) + ", walls " +
                              display_number(rows.number_or_nan(i, "wall_spacing") * 1000) +
                              " mm, mu " + display_number(mu);
    auto [it, fresh] = groups.try_emplace(title);
    if (fresh) it->second = DataSeries{title, {"Cv_Pa_s", "delta_mm", "spread_mm", "seeds"}, {}};
    const double spread = rows.number(i, "delta_spread").value_or(0);
    it->second.rows.push_back({rows.number_or_nan(i, "Cv"), 1000 * rows.number_or_nan(i, "delta"),
                               1000 * spread, rows.number_or_nan(i, "seeds")});
    Cv.push_back(rows.number_or_nan(i, "Cv"));
    liao = liao || rows.number(i, "delta_thesis").has_value();
  }
  std::ostringstream gp;
  gp << "set xlabel 'C_v [Pa s]'\nset ylabel 'δ [mm]'\n"
     << log_scale_if_wide("x", Cv)
     << "set offsets graph 0.1, graph 0.1, graph 0.1, graph 0.1\nset key outside right top\nplot ";
  std::size_t k = 0;
  for (auto& [title, series] : groups) {
    const std::size_t index = figure.add_series(std::move(series));
    gp << (k ? ", \\\n     " : "") << "data index " << index << " using 1:2:3 with yerrorlines lc "
       << k + 1 << " pt 7 title " << gnuplot_text(figure.series[index].title);
    ++k;
  }
  if (liao) gp << ", \\\n     27 with lines dt 2 lc rgb 'black' title 'thesis: 27 mm'";
  gp << "\n";
  figure.gnuplot = gp.str();
  return figure;
}

}  // namespace sweep::results
