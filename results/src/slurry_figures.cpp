#include "sweep/results/slurry_figures.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace sweep::results {

const char* const kDrumRegimeSql = R"sql(SELECT Cv, Fr, rpm, D, fill, seed, regime, wall_follow,
       airborne, coverage, V_s, fluidized_depth, run_id
FROM drum_regimes
WHERE study = ?1
ORDER BY Cv, Fr, seed)sql";

const char* const kDamFroudeSql = R"sql(SELECT Cv, H_over_h, seed, Fr, incoming_height,
       incoming_speed, dead_zone, dead_zone_length, run_id
FROM dam_froude
WHERE study = ?1
ORDER BY Cv, H_over_h, seed)sql";

const char* const kDrumDeltaSql = R"sql(SELECT Cv, Fr, rpm, wall_spacing, friction, seeds, delta,
       delta_spread, delta_err_mean, delta_thesis, wall_follow, wall_follow_spread, regimes
FROM drum_depth_summary
WHERE study = ?1
ORDER BY wall_spacing, friction, Fr, Cv)sql";

namespace {

const char* const kSlurryRunsSql = R"sql(SELECT r.run_id, r.Cv, s.scenario, s.Fr, s.rpm,
       s.H_over_h, res.regime, res.froude,
       EXISTS (SELECT 1 FROM final_states f WHERE f.run_id = r.run_id) AS has_state
FROM study_runs sr
JOIN runs r ON r.run_id = sr.run_id
JOIN slurry_runs s ON s.run_id = r.run_id
JOIN slurry_results res ON res.run_id = r.run_id
WHERE sr.study = ?1 AND r.status = 'done'
ORDER BY r.Cv, s.Fr, s.H_over_h, r.seed, r.run_id)sql";

const char* const kDepthProfileSql = R"sql(SELECT p.bin, p.depth, p.velocity, p.count, res.V_s,
       res.fluidized_depth
FROM depth_profiles p JOIN slurry_results res ON res.run_id = p.run_id
WHERE p.run_id = ?1
ORDER BY p.bin)sql";

const char* const kFreeSurfaceSql = R"sql(SELECT bin, x, height, nfs, L_star, speed,
       local_froude
FROM free_surface_profiles
WHERE run_id = ?1
ORDER BY bin)sql";

// The regimes in the order the drum passes them with speed, so that each keeps its colour.
constexpr const char* kRegimes[] = {"slipping", "rolling", "cataracting", "centrifuging"};
constexpr const char* kRegimeColours[] = {"#7f7f7f", "#1f77b4", "#ff7f0e", "#d62728"};

// The kind of the slurry run in row i (its `scenario` column).
orchestrator::ScenarioKind kind_of(const SqlRows& rows, std::size_t i) {
  const std::string name = rows.text(i, "scenario");
  if (const auto kind = orchestrator::scenario_kind_named(name)) return *kind;
  throw ResultsError("unknown slurry scenario '" + name + "' in the database");
}

std::string slurry_label(const SqlRows& rows, std::size_t i) {
  std::ostringstream label;
  label << "Cv " << display_number(rows.number_or_nan(i, "Cv")) << " Pa s";
  if (kind_of(rows, i) == orchestrator::ScenarioKind::drum)
    label << ", Fr " << display_number(rows.number_or_nan(i, "Fr")) << " ("
          << display_number(rows.number_or_nan(i, "rpm")) << " rpm), " << rows.text(i, "regime");
  else
    label << ", H/h " << display_number(rows.number_or_nan(i, "H_over_h")) << ", Fr "
          << display_number(rows.number_or_nan(i, "froude"));
  label << " (" << rows.text(i, "run_id").substr(0, 8) << ")";
  return label.str();
}

}  // namespace

orchestrator::ScenarioKind study_scenario(const ResultsDatabase& db, const std::string& study) {
  const SqlRows table = db.query(
      "SELECT COUNT(*) AS n FROM sqlite_master WHERE type = 'table' AND name = 'slurry_runs'");
  if (table.number(0, "n").value_or(0) == 0) return orchestrator::ScenarioKind::crowd;
  const SqlRows rows = db.query(
      "SELECT s.scenario FROM study_runs sr JOIN slurry_runs s ON s.run_id = sr.run_id "
      "WHERE sr.study = ?1 LIMIT 1",
      {study});
  return rows.empty() ? orchestrator::ScenarioKind::crowd : kind_of(rows, 0);
}

std::vector<ChosenRun> choose_slurry_runs(const ResultsDatabase& db, const std::string& study,
                                          const std::vector<std::string>& requested,
                                          std::vector<std::string>& skipped) {
  const SqlRows rows = db.query(kSlurryRunsSql, {study});
  std::vector<std::size_t> picked;
  const auto pick = [&picked](std::size_t i) {
    if (std::find(picked.begin(), picked.end(), i) == picked.end()) picked.push_back(i);
  };
  if (!requested.empty()) {
    for (const std::string& id : requested) {
      std::vector<std::size_t> matches;
      for (std::size_t i = 0; i < rows.size(); ++i)
        if (!id.empty() && rows.text(i, "run_id").rfind(id, 0) == 0) matches.push_back(i);
      if (matches.size() == 1)
        pick(matches[0]);
      else
        skipped.push_back(id + (matches.empty() ? " (not a done run of " + study + ")"
                                                : " (prefix of several runs)"));
    }
  } else if (!rows.empty() && kind_of(rows, 0) == orchestrator::ScenarioKind::drum) {
    for (const char* regime : kRegimes)
      for (std::size_t i = 0; i < rows.size(); ++i)
        if (rows.text(i, "regime") == regime) {
          pick(i);
          break;
        }
  } else if (!rows.empty()) {
    for (std::size_t k : {std::size_t{0}, rows.size() / 2, rows.size() - 1}) pick(k);
  }
  std::vector<ChosenRun> runs;
  for (std::size_t i : picked) runs.push_back({rows.text(i, "run_id"), slurry_label(rows, i), 0});
  return runs;
}

std::optional<Figure> drum_regime_map_figure(const ResultsDatabase& db, const std::string& study) {
  const SqlRows rows = db.query(kDrumRegimeSql, {study});
  if (rows.empty()) return std::nullopt;
  Figure figure;
  figure.name = "drum_regimes";
  figure.title = study + ": drum regimes over (Cv, Fr)";
  figure.caption =
      "Regime of each drum run over the coordination (viscosity-like) coefficient Cv and the "
      "Froude number Fr = omega^2 (D/2) / |g|, coloured and labelled by regime (thesis fig. "
      "4.1). The regime is classified from the window's mean wall_follow, airborne fraction "
      "and wall coverage (thresholds in docs/model.md: centrifuging, then cataracting, then "
      "slipping, else rolling).";
  figure.sql = kDrumRegimeSql;
  figure.sql_parameters = {study};
  std::vector<double> Cv, Fr;
  std::vector<std::string> order(std::begin(kRegimes), std::end(kRegimes));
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
    const std::string colour = k < std::size(kRegimeColours) ? kRegimeColours[k] : "#9467bd";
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

std::optional<Figure> depth_profile_figure(const ResultsDatabase& db, const std::string& study,
                                           const std::vector<ChosenRun>& runs) {
  Figure figure;
  figure.name = "velocity_vs_depth";
  figure.title = study + ": mean velocity vs depth below the free surface";
  figure.caption =
      "Mean grain velocity along the free surface (downhill +) vs depth below it, through the "
      "middle of the bed, averaged over the measurement window: left V/V_s vs y/delta (V_s the "
      "velocity of the top bin, delta the depth where the velocity first crosses 0, the "
      "fluidized layer; thesis fig. 4.2c, where delta = 27 mm in Liao et al.'s experiment; "
      "shown down to 3 delta), "
      "right the same in m/s and m over the whole depth. Bins no grain visited are left "
      "out.";
  figure.sql = kDepthProfileSql;
  for (const ChosenRun& run : runs) {
    const SqlRows rows = db.query(kDepthProfileSql, {run.run_id});
    if (rows.empty()) continue;
    if (figure.sql_parameters.empty()) figure.sql_parameters = {run.run_id};
    DataSeries s{run.label, {"V_over_Vs", "y_over_delta", "velocity_m_s", "depth_m"}, {}};
    const double Vs = rows.number_or_nan(0, "V_s");
    const double delta = rows.number_or_nan(0, "fluidized_depth");
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (!(rows.number_or_nan(i, "count") > 0)) continue;
      const double v = rows.number_or_nan(i, "velocity"), y = rows.number_or_nan(i, "depth");
      s.rows.push_back(
          {Vs != 0 ? v / Vs : std::nan(""), delta > 0 ? y / delta : std::nan(""), v, y});
    }
    if (std::isfinite(delta))
      figure.notes.push_back(run.label + ": V_s = " + display_number(Vs) +
                             " m/s, delta = " + display_number(delta) + " m.");
    figure.add_series(std::move(s));
  }
  if (figure.series.empty()) return std::nullopt;
  std::ostringstream gp;
  gp << "set multiplot layout 1,2 title " << gnuplot_text(figure.title) << "\n"
     << "unset title\nset key bottom left font ',8'\nset yrange [0:3] reverse\n"
     << "set xlabel 'V / V_s'\nset ylabel 'y / δ (depth below the surface)'\n"
     << "set yzeroaxis\nset arrow from graph 0, first 1 to graph 1, first 1 nohead dt 2\nplot ";
  for (std::size_t i = 0; i < figure.series.size(); ++i)
    gp << (i ? ", \\\n     " : "") << "data index " << i << " using 1:2 with linespoints lc "
       << i + 1 << " pt 7 ps 0.6 title " << gnuplot_text(figure.series[i].title);
  gp << "\nunset arrow\nunset key\nset yrange [*:*] reverse\n"
     << "set xlabel 'V [m/s]'\nset ylabel 'depth [m]'\n"
     << "plot ";
  for (std::size_t i = 0; i < figure.series.size(); ++i)
    gp << (i ? ", \\\n     " : "") << "data index " << i << " using 3:4 with linespoints lc "
       << i + 1 << " pt 7 ps 0.6 notitle";
  gp << "\nunset multiplot\n";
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

std::optional<Figure> dam_froude_figure(const ResultsDatabase& db, const std::string& study) {
  const SqlRows rows = db.query(kDamFroudeSql, {study});
  if (rows.empty()) return std::nullopt;
  Figure figure;
  figure.name = "dam_froude";
  figure.title = study + ": incoming Froude number vs dam height";
  figure.caption =
      "Froude number Fr = u / sqrt(|g| cos(angle) h_in) of the incoming flow at the gauge "
      "upstream of the dam vs the dam's height over the flow height H/h, one curve per Cv "
      "(thesis fig. 4.4b). Ringed: runs with a dead zone (grains at rest piled upstream of the "
      "dam).";
  figure.sql = kDamFroudeSql;
  figure.sql_parameters = {study};
  std::map<double, DataSeries> by_Cv;
  DataSeries dead{"dead zone", {"H_over_h", "Fr"}, {}};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double Cv = rows.number_or_nan(i, "Cv");
    auto [it, fresh] = by_Cv.try_emplace(Cv);
    if (fresh)
      it->second = DataSeries{"Cv = " + display_number(Cv) + " Pa s",
                              {"H_over_h", "Fr", "incoming_height_m", "incoming_speed_m_s"},
                              {}};
    const double H = rows.number_or_nan(i, "H_over_h"), Fr = rows.number_or_nan(i, "Fr");
    it->second.rows.push_back(
        {H, Fr, rows.number_or_nan(i, "incoming_height"), rows.number_or_nan(i, "incoming_speed")});
    if (rows.number(i, "dead_zone").value_or(0) != 0) dead.rows.push_back({H, Fr});
  }
  std::ostringstream gp;
  gp << "set xlabel 'H / h'\nset ylabel 'Fr (incoming flow)'\nset key top right\n"
     << "set offsets graph 0.05, graph 0.05, graph 0.1, graph 0.1\nplot ";
  std::size_t k = 0;
  for (auto& [Cv, series] : by_Cv) {
    const std::size_t index = figure.add_series(std::move(series));
    gp << (k ? ", \\\n     " : "") << "data index " << index << " using 1:2 with linespoints lc "
       << k + 1 << " pt 7 title " << gnuplot_text(figure.series[index].title);
    ++k;
  }
  if (!dead.rows.empty()) {
    const std::size_t index = figure.add_series(std::move(dead));
    gp << ", \\\n     data index " << index
       << " using 1:2 with points pt 6 ps 2.2 lc rgb 'black' title 'dead zone'";
  }
  gp << "\n";
  figure.gnuplot = gp.str();
  return figure;
}

std::vector<Figure> free_surface_figures(const ResultsDatabase& db, const std::string& study) {
  const SqlRows rows = db.query(kDamFroudeSql, {study});
  std::map<double, std::vector<std::size_t>> by_Cv;
  bool seeds = false;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    by_Cv[rows.number_or_nan(i, "Cv")].push_back(i);
    seeds = seeds || rows.number_or_nan(i, "seed") != rows.number_or_nan(0, "seed");
  }
  std::vector<Figure> figures;
  for (const auto& [Cv, members] : by_Cv) {
    Figure figure;
    figure.name = "nfs_Cv_" + display_number(Cv);
    figure.title = study + ": normalized free surface, Cv = " + display_number(Cv) + " Pa s";
    figure.caption =
        "Normalized free surface NFS = height / h_in (h_in the incoming flow height at the "
        "gauge) vs L* = (x - x_gauge) / (x_dam - x_gauge), so that the gauge is at 0 and the "
        "dam at 1, time-averaged over the measurement window, one curve per H/h (thesis fig. "
        "4.5, 4.6). The data file also holds each bin's mean speed and local Froude number.";
    figure.sql = kFreeSurfaceSql;
    std::ostringstream gp;
    gp << "set xlabel 'L*'\nset ylabel 'NFS'\nset xrange [0:1]\nset yrange [0:*]\n"
       << "set key top left\nplot ";
    for (std::size_t i : members) {
      const std::string run_id = rows.text(i, "run_id");
      const SqlRows profile = db.query(kFreeSurfaceSql, {run_id});
      if (profile.empty()) continue;
      if (figure.sql_parameters.empty()) figure.sql_parameters = {run_id};
      std::string title = "H/h = " + display_number(rows.number_or_nan(i, "H_over_h"));
      if (seeds) title += ", seed " + rows.text(i, "seed");
      DataSeries s{title, {"L_star", "nfs", "x_m", "height_m", "speed_m_s", "local_froude"}, {}};
      for (std::size_t b = 0; b < profile.size(); ++b)
        s.rows.push_back({profile.number_or_nan(b, "L_star"), profile.number_or_nan(b, "nfs"),
                          profile.number_or_nan(b, "x"), profile.number_or_nan(b, "height"),
                          profile.number_or_nan(b, "speed"),
                          profile.number_or_nan(b, "local_froude")});
      const std::size_t index = figure.add_series(std::move(s));
      gp << (index ? ", \\\n     " : "") << "data index " << index
         << " using 1:2 with lines lw 2 lc " << index + 1 << " title " << gnuplot_text(title);
    }
    if (figure.series.empty()) continue;
    gp << "\n";
    figure.gnuplot = gp.str();
    figures.push_back(std::move(figure));
  }
  return figures;
}

}  // namespace sweep::results
