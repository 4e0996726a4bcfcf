// velocity_vs_depth: the drum's mean velocity below the free surface (thesis fig. 4.2c), of
// the chosen runs alone, or where a run's grid point has several seeds, their mean bin by bin
// with its spread.

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "drum_regime_order.hpp"
#include "seed_spread.hpp"
#include "sweep/results/slurry_figures.hpp"

namespace sweep::results {

namespace {

const char* const kDepthProfileSql = R"sql(SELECT p.bin, p.depth, p.velocity, p.count, res.V_s,
       res.fluidized_depth
FROM depth_profiles p JOIN slurry_results res ON res.run_id = p.run_id
WHERE p.run_id = ?1
ORDER BY p.bin)sql";

// The profiles of every done seed of run ?2's grid point in study ?1: the runs whose config
// differs from its config in the seed alone.
const char* const kSeedProfilesSql = R"sql(SELECT r.run_id, r.seed, r.Cv, s.Fr, s.rpm,
       s.wall_spacing, COALESCE(json_extract(r.config_json, '$.model.friction'), 0) AS friction,
       COALESCE(json_extract(r.config_json, '$.model.restitution'), 1) AS restitution,
       res.regime, res.V_s, res.fluidized_depth, p.bin, p.depth, p.velocity, p.count
FROM study_runs sr
JOIN runs r ON r.run_id = sr.run_id
JOIN slurry_runs s ON s.run_id = r.run_id
JOIN slurry_results res ON res.run_id = r.run_id
JOIN depth_profiles p ON p.run_id = r.run_id
WHERE sr.study = ?1 AND r.status = 'done'
  AND json_remove(r.config_json, '$.scenario.seed') =
      (SELECT json_remove(c.config_json, '$.scenario.seed') FROM runs c WHERE c.run_id = ?2)
ORDER BY r.seed, r.run_id, p.bin)sql";

// How many values the study's drum runs take of the settings besides Cv and Fr that change
// the bed: a curve's title names those that vary (else two curves could read alike).
const char* const kVariedSettingsSql = R"sql(SELECT COUNT(DISTINCT s.wall_spacing) AS spacings,
       COUNT(DISTINCT COALESCE(json_extract(r.config_json, '$.model.friction'), 0)) AS frictions,
       COUNT(DISTINCT COALESCE(json_extract(r.config_json, '$.model.restitution'), 1))
         AS restitutions
FROM study_runs sr
JOIN runs r ON r.run_id = sr.run_id
JOIN slurry_runs s ON s.run_id = r.run_id
WHERE sr.study = ?1)sql";

struct VariedSettings {
  bool wall_spacing = false, friction = false, restitution = false;
};

VariedSettings varied_settings(const ResultsDatabase& db, const std::string& study) {
  const SqlRows rows = db.query(kVariedSettingsSql, {study});
  if (rows.empty()) return {};
  return {rows.number_or_nan(0, "spacings") > 1, rows.number_or_nan(0, "frictions") > 1,
          rows.number_or_nan(0, "restitutions") > 1};
}

// One seed's profile.
struct SeedProfile {
  std::string run_id, regime;
  double V_s = 0, delta = 0;
  std::vector<double> depth, velocity, count;
};

// The seeds of a grid point, in seed order, and what labels it.
struct GridPoint {
  std::vector<SeedProfile> seeds;
  double Cv = 0, Fr = 0, rpm = 0, wall_spacing = 0, friction = 0, restitution = 1;
  /// Why the seeds cannot be averaged ("" when they can): bins that differ.
  std::string refused;
};

GridPoint grid_point(const ResultsDatabase& db, const std::string& study,
                     const std::string& run_id) {
  const SqlRows rows = db.query(kSeedProfilesSql, {study, run_id});
  GridPoint point;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (point.seeds.empty() || point.seeds.back().run_id != rows.text(i, "run_id")) {
      point.seeds.push_back({rows.text(i, "run_id"),
                             rows.text(i, "regime"),
                             rows.number_or_nan(i, "V_s"),
                             rows.number_or_nan(i, "fluidized_depth"),
                             {},
                             {},
                             {}});
      point.Cv = rows.number_or_nan(i, "Cv");
      point.Fr = rows.number_or_nan(i, "Fr");
      point.rpm = rows.number_or_nan(i, "rpm");
      point.wall_spacing = rows.number_or_nan(i, "wall_spacing");
      point.friction = rows.number_or_nan(i, "friction");
      point.restitution = rows.number_or_nan(i, "restitution");
    }
    SeedProfile& seed = point.seeds.back();
    seed.depth.push_back(rows.number_or_nan(i, "depth"));
    seed.velocity.push_back(rows.number_or_nan(i, "velocity"));
    seed.count.push_back(rows.number_or_nan(i, "count"));
  }
  for (const SeedProfile& seed : point.seeds) {
    bool same = seed.depth.size() == point.seeds[0].depth.size();
    for (std::size_t b = 0; same && b < seed.depth.size(); ++b)
      same = std::abs(seed.depth[b] - point.seeds[0].depth[b]) <=
             1e-9 * std::max(1.0, std::abs(seed.depth[b]));
    if (!same && point.refused.empty())
      point.refused = "the depth bins of run " + seed.run_id.substr(0, 8) + " differ from run " +
                      point.seeds[0].run_id.substr(0, 8) + "'s";
  }
  return point;
}

std::vector<std::string> regimes_of(const GridPoint& point) {
  std::vector<std::string> regimes;
  for (const SeedProfile& seed : point.seeds) regimes.push_back(seed.regime);
  return regimes;
}

// The mean profile of the point's seeds: per bin the mean and spread of the velocities of
// the seeds whose grains visited it, V_s their mean, delta the mean over those whose profile
// crosses 0.
DataSeries mean_profile(const GridPoint& point, const VariedSettings& varied,
                        std::vector<std::string>& notes) {
  const Majority regime = majority_of(regimes_of(point), regime_order());
  const std::string n = std::to_string(point.seeds.size());
  std::ostringstream title;
  title << "Cv " << display_number(point.Cv) << " Pa s, Fr " << display_number(point.Fr) << " ("
        << display_number(point.rpm) << " rpm), ";
  if (varied.wall_spacing)
    title << "walls " << display_number(1000 * point.wall_spacing) << " mm, ";
  if (varied.friction) title << "μ " << display_number(point.friction) << ", ";
  if (varied.restitution) title << "e " << display_number(point.restitution) << ", ";
  title << majority_text(regime) << ", mean ± sd of " << n << " seeds";
  std::vector<double> Vs, deltas;
  for (const SeedProfile& seed : point.seeds) {
    Vs.push_back(seed.V_s);
    deltas.push_back(seed.delta > 0 ? seed.delta : std::nan(""));
  }
  const SeedSpread V_s = seed_spread(Vs), delta = seed_spread(deltas);
  DataSeries s{title.str(),
               {"V_over_Vs", "y_over_delta", "velocity_m_s", "depth_m", "V_over_Vs_sd",
                "velocity_sd_m_s", "seeds"},
               {}};
  for (std::size_t b = 0; b < point.seeds[0].depth.size(); ++b) {
    std::vector<double> v;
    for (const SeedProfile& seed : point.seeds)
      if (seed.count[b] > 0) v.push_back(seed.velocity[b]);
    const SeedSpread V = seed_spread(v);
    if (V.n == 0) continue;
    const double y = point.seeds[0].depth[b];
    const double scale = V_s.mean != 0 ? 1 / V_s.mean : std::nan("");
    s.rows.push_back({V.mean * scale, delta.mean > 0 ? y / delta.mean : std::nan(""), V.mean, y,
                      V.sd * std::abs(scale), V.sd, static_cast<double>(V.n)});
  }
  std::string note = s.title + ": V_s = " + display_number(V_s.mean) + " ± " +
                     display_number(V_s.sd) + " m/s, delta = " + display_number(delta.mean) +
                     " ± " + display_number(delta.sd) + " m";
  if (delta.n < static_cast<int>(point.seeds.size()))
    note += " (of the " + std::to_string(delta.n) + " seeds whose profile crosses 0)";
  notes.push_back(note + ".");
  return s;
}

}  // namespace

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
  std::vector<std::vector<std::string>> drawn;  // the runs of each pooled curve
  std::vector<SqlValue> pooled_parameters;
  const VariedSettings varied = varied_settings(db, study);
  for (const ChosenRun& run : runs) {
    const GridPoint point = grid_point(db, study, run.run_id);
    if (point.seeds.size() > 1 && point.refused.empty()) {
      std::vector<std::string> ids;
      for (const SeedProfile& seed : point.seeds) ids.push_back(seed.run_id);
      if (std::find(drawn.begin(), drawn.end(), ids) != drawn.end()) continue;
      drawn.push_back(ids);
      if (pooled_parameters.empty()) pooled_parameters = {study, run.run_id};
      figure.add_series(mean_profile(point, varied, figure.notes));
      continue;
    }
    if (!point.refused.empty())
      figure.notes.push_back(run.label + ": drawn alone, not over its seeds: " + point.refused +
                             ".");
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
  if (!pooled_parameters.empty()) {
    figure.sql = kSeedProfilesSql;
    figure.sql_parameters = pooled_parameters;
    figure.caption +=
        " Where the chosen run's grid point has several seeds (runs whose config differs in "
        "the seed alone), its curve is their mean bin by bin, over the seeds whose grains "
        "visited the bin, with bars of their sample standard deviation; V/V_s and y/delta "
        "then divide by the seeds' mean V_s and mean delta (of those whose profile crosses 0).";
  }
  // A curve over the seeds has bars of its spread (its columns 5, 6).
  const auto style = [&figure](std::size_t i, const char* columns, const char* spread) {
    return figure.series[i].columns.size() > 4
               ? std::string(" using ") + columns + ":" + spread + " with xerrorlines lc "
               : std::string(" using ") + columns + " with linespoints lc ";
  };
  std::ostringstream gp;
  gp << "set multiplot layout 1,2 title " << gnuplot_text(figure.title) << "\n"
     << "unset title\nset key bottom left font ',8'\nset yrange [0:3] reverse\n"
     << "set xlabel 'V / V_s'\nset ylabel 'y / δ (depth below the surface)'\n"
     << "set yzeroaxis\nset arrow from graph 0, first 1 to graph 1, first 1 nohead dt 2\nplot ";
  for (std::size_t i = 0; i < figure.series.size(); ++i)
    gp << (i ? ", \\\n     " : "") << "data index " << i << style(i, "1:2", "5") << i + 1
       << " pt 7 ps 0.6 title " << gnuplot_text(figure.series[i].title);
  gp << "\nunset arrow\nunset key\nset yrange [*:*] reverse\n"
     << "set xlabel 'V [m/s]'\nset ylabel 'depth [m]'\n"
     << "plot ";
  for (std::size_t i = 0; i < figure.series.size(); ++i)
    gp << (i ? ", \\\n     " : "") << "data index " << i << style(i, "3:4", "6") << i + 1
       << " pt 7 ps 0.6 notitle";
  gp << "\nunset multiplot\n";
  figure.gnuplot = gp.str();
  return figure;
}

}  // namespace sweep::results
