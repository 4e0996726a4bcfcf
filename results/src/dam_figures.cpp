// The incline dam's figures (thesis fig. 4.4b-4.6): the incoming Froude number against H/h
// per Cv and the normalized free surface against L* per H/h, of single runs, or where a
// point of the grid has several seeds, their mean with its spread.

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "seed_spread.hpp"
#include "sweep/results/slurry_figures.hpp"

namespace sweep::results {

const char* const kDamFroudeSql = R"sql(SELECT Cv, H_over_h, seed, Fr, incoming_height,
       incoming_speed, dead_zone, dead_zone_length, run_id
FROM dam_froude
WHERE study = ?1
ORDER BY Cv, H_over_h, seed)sql";

namespace {

const char* const kFreeSurfaceSql = R"sql(SELECT bin, x, height, nfs, L_star, speed,
       local_froude
FROM free_surface_profiles
WHERE run_id = ?1
ORDER BY bin)sql";

const char* const kDamFroudeCaption =
    "Froude number Fr = u / sqrt(|g| cos(angle) h_in) of the incoming flow at the gauge "
    "upstream of the dam vs the dam's height over the flow height H/h, one curve per Cv "
    "(thesis fig. 4.4b). Ringed: runs with a dead zone (grains at rest piled upstream of the "
    "dam).";

// Several seeds at a point (Cv, H/h): their mean Fr with bars of its spread, one curve per
// Cv, ringed where any seed has a dead zone, with k/n beside the ring. nullopt for a study of
// one seed.
std::optional<Figure> pooled_dam_froude(const SqlRows& rows, const std::string& study) {
  if (!several_seeds(rows)) return std::nullopt;
  struct Point {
    std::vector<double> Fr, height, speed;
    int dead = 0;
  };
  std::map<double, std::map<double, Point>> by_Cv;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    Point& p = by_Cv[rows.number_or_nan(i, "Cv")][rows.number_or_nan(i, "H_over_h")];
    p.Fr.push_back(rows.number_or_nan(i, "Fr"));
    p.height.push_back(rows.number_or_nan(i, "incoming_height"));
    p.speed.push_back(rows.number_or_nan(i, "incoming_speed"));
    p.dead += rows.number(i, "dead_zone").value_or(0) != 0 ? 1 : 0;
  }
  Figure figure;
  figure.name = "dam_froude";
  figure.title = study + ": incoming Froude number vs dam height, over the seeds";
  figure.caption = std::string(kDamFroudeCaption) +
                   " Several seeds share a point: it is their mean, with bars of their sample "
                   "standard deviation; the ring's k/n is how many of the n seeds have a dead "
                   "zone.";
  figure.sql = kDamFroudeSql;
  figure.sql_parameters = {study};
  DataSeries dead{"dead zone", {"H_over_h", "Fr", "dead_zone_seeds", "seeds"}, {}};
  std::ostringstream gp;
  gp << "set xlabel 'H / h'\nset ylabel 'Fr (incoming flow)'\nset key top right\n"
     << "set offsets graph 0.05, graph 0.05, graph 0.1, graph 0.1\nplot ";
  std::size_t k = 0;
  for (const auto& [Cv, line] : by_Cv) {
    DataSeries s{"Cv = " + display_number(Cv) + " Pa s",
                 {"H_over_h", "Fr", "Fr_sd", "seeds", "incoming_height_m", "incoming_speed_m_s"},
                 {}};
    int most = 0;
    for (const auto& [H, p] : line) {
      const SeedSpread Fr = seed_spread(p.Fr);
      s.rows.push_back({H, Fr.mean, Fr.sd, static_cast<double>(Fr.n), seed_spread(p.height).mean,
                        seed_spread(p.speed).mean});
      most = std::max(most, Fr.n);
      if (p.dead > 0)
        dead.rows.push_back(
            {H, Fr.mean, static_cast<double>(p.dead), static_cast<double>(p.Fr.size())});
    }
    s.title += ", mean ± sd of " + std::to_string(most) + " seeds";
    const std::size_t index = figure.add_series(std::move(s));
    gp << (k ? ", \\\n     " : "") << "data index " << index << " using 1:2:3 with yerrorlines lc "
       << k + 1 << " pt 7 title " << gnuplot_text(figure.series[index].title);
    ++k;
  }
  if (!dead.rows.empty()) {
    const std::size_t index = figure.add_series(std::move(dead));
    gp << ", \\\n     data index " << index
       << " using 1:2 with points pt 6 ps 2.2 lc rgb 'black' title 'dead zone', \\\n"
       << "     data index " << index
       << " using 1:2:(sprintf('%d/%d', $3, $4)) with labels offset 0, 1.4 font ',8' notitle";
  }
  gp << "\n";
  figure.gnuplot = gp.str();
  return figure;
}

const char* const kFreeSurfaceCaption =
    "Normalized free surface NFS = height / h_in (h_in the incoming flow height at the "
    "gauge) vs L* = (x - x_gauge) / (x_dam - x_gauge), so that the gauge is at 0 and the "
    "dam at 1, time-averaged over the measurement window, one curve per H/h (thesis fig. "
    "4.5, 4.6). The data file also holds each bin's mean speed and local Froude number.";

// One run's free-surface profile, bin by bin.
struct SurfaceProfile {
  std::string run_id;
  std::vector<std::vector<double>> bins;  // L_star, nfs, x, height, speed, local_froude
};

SurfaceProfile surface_profile(const ResultsDatabase& db, const std::string& run_id) {
  const SqlRows profile = db.query(kFreeSurfaceSql, {run_id});
  SurfaceProfile p{run_id, {}};
  for (std::size_t b = 0; b < profile.size(); ++b)
    p.bins.push_back({profile.number_or_nan(b, "L_star"), profile.number_or_nan(b, "nfs"),
                      profile.number_or_nan(b, "x"), profile.number_or_nan(b, "height"),
                      profile.number_or_nan(b, "speed"), profile.number_or_nan(b, "local_froude")});
  return p;
}

// The free surface of one Cv over the seeds: per H/h the mean NFS bin by bin with a band of
// its spread. nullopt, with the reason in `refused`, when the seeds' bins differ (same count
// and bin centres x), and then each seed is drawn alone.
std::optional<Figure> pooled_free_surface(const ResultsDatabase& db, const std::string& study,
                                          double Cv, const SqlRows& rows,
                                          const std::vector<std::size_t>& members,
                                          std::string& refused) {
  std::map<double, std::vector<SurfaceProfile>> by_H;
  for (std::size_t i : members) {
    SurfaceProfile p = surface_profile(db, rows.text(i, "run_id"));
    if (!p.bins.empty()) by_H[rows.number_or_nan(i, "H_over_h")].push_back(std::move(p));
  }
  for (const auto& [H, seeds] : by_H)
    for (const SurfaceProfile& p : seeds) {
      bool same = p.bins.size() == seeds[0].bins.size();
      for (std::size_t b = 0; same && b < p.bins.size(); ++b)
        same = std::abs(p.bins[b][2] - seeds[0].bins[b][2]) <= 1e-9;
      if (!same) {
        refused = "the bins of run " + p.run_id.substr(0, 8) + " differ from run " +
                  seeds[0].run_id.substr(0, 8) + "'s, so each seed is drawn alone";
        return std::nullopt;
      }
    }
  Figure figure;
  figure.name = "nfs_Cv_" + display_number(Cv);
  figure.title = study + ": normalized free surface, Cv = " + display_number(Cv) + " Pa s";
  figure.caption = std::string(kFreeSurfaceCaption) +
                   " Several seeds share an H/h: the curve is their mean NFS bin by bin (and "
                   "the mean of the other columns), the band their sample standard deviation.";
  figure.sql = kFreeSurfaceSql;
  std::ostringstream gp;
  gp << "set xlabel 'L*'\nset ylabel 'NFS'\nset xrange [0:1]\nset yrange [0:*]\n"
     << "set key top left\nplot ";
  for (const auto& [H, seeds] : by_H) {
    if (figure.sql_parameters.empty()) figure.sql_parameters = {seeds[0].run_id};
    const std::string title =
        "H/h = " + display_number(H) + ", mean ± sd of " + std::to_string(seeds.size()) + " seeds";
    DataSeries s{
        title,
        {"L_star", "nfs", "nfs_sd", "seeds", "x_m", "height_m", "speed_m_s", "local_froude"},
        {}};
    for (std::size_t b = 0; b < seeds[0].bins.size(); ++b) {
      std::vector<std::vector<double>> columns(6);
      for (const SurfaceProfile& p : seeds)
        for (std::size_t c = 0; c < 6; ++c) columns[c].push_back(p.bins[b][c]);
      const SeedSpread nfs = seed_spread(columns[1]);
      s.rows.push_back({seeds[0].bins[b][0], nfs.mean, nfs.sd, static_cast<double>(nfs.n),
                        seeds[0].bins[b][2], seed_spread(columns[3]).mean,
                        seed_spread(columns[4]).mean, seed_spread(columns[5]).mean});
    }
    const std::size_t index = figure.add_series(std::move(s));
    gp << (index ? ", \\\n     " : "") << "data index " << index
       << " using 1:($2 - $3):($2 + $3) with filledcurves fs transparent solid 0.25 noborder lc "
       << index + 1 << " notitle, \\\n     data index " << index << " using 1:2 with lines lw 2 lc "
       << index + 1 << " title " << gnuplot_text(title);
  }
  if (figure.series.empty()) return std::nullopt;
  gp << "\n";
  figure.gnuplot = gp.str();
  return figure;
}

}  // namespace

std::optional<Figure> dam_froude_figure(const ResultsDatabase& db, const std::string& study) {
  const SqlRows rows = db.query(kDamFroudeSql, {study});
  if (rows.empty()) return std::nullopt;
  if (auto pooled = pooled_dam_froude(rows, study)) return pooled;
  Figure figure;
  figure.name = "dam_froude";
  figure.title = study + ": incoming Froude number vs dam height";
  figure.caption = kDamFroudeCaption;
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
  const bool seeds = several_seeds(rows);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    by_Cv[rows.number_or_nan(i, "Cv")].push_back(i);
  }
  std::vector<Figure> figures;
  for (const auto& [Cv, members] : by_Cv) {
    std::string refused;
    if (seeds) {
      if (auto pooled = pooled_free_surface(db, study, Cv, rows, members, refused)) {
        figures.push_back(std::move(*pooled));
        continue;
      }
    }
    Figure figure;
    figure.name = "nfs_Cv_" + display_number(Cv);
    figure.title = study + ": normalized free surface, Cv = " + display_number(Cv) + " Pa s";
    figure.caption = kFreeSurfaceCaption;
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
    if (!refused.empty()) figure.notes.push_back("Not averaged over the seeds: " + refused + ".");
    gp << "\n";
    figure.gnuplot = gp.str();
    figures.push_back(std::move(figure));
  }
  return figures;
}

}  // namespace sweep::results
