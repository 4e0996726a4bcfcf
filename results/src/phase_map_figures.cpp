#include "sweep/results/phase_map_figures.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "sweep/engine/observables.hpp"
#include "sweep/results/line_fit.hpp"
#include "sweep/results/power_law_fit.hpp"

namespace sweep::results {

const char* const kPhaseMapSql = R"sql(SELECT Cv, beta, kn, m, R_over_d, seed, Vavg, G, phase,
       converged, run_id
FROM phase_map
WHERE study = ?1
ORDER BY R_over_d, m, kn, beta, Cv, seed)sql";

namespace {

struct Axis {
  const char* column;
  const char* label;
  const char* file_name;
  const char* unit;  ///< of a slope's denominator
};

// Labels are enhanced-text markup.
constexpr Axis kAxes[] = {{"beta", "β [m/s^2]", "beta", "m/s^2"},
                          {"kn", "k_n [N/m]", "kn", "N/m"},
                          {"m", "m [kg]", "m", "kg"},
                          {"R_over_d", "R/d", "R_over_d", "unit of R/d"}};

// The engine's labels in a fixed order, so that a phase keeps its colour across figures.
std::vector<std::string> known_phases() {
  std::vector<std::string> names;
  for (engine::Phase p : {engine::Phase::thermal_like, engine::Phase::jammed, engine::Phase::rotary,
                          engine::Phase::rotary_core, engine::Phase::oscillating})
    names.push_back(engine::phase_name(p));
  return names;
}

constexpr const char* kPhaseColours[] = {"#1f77b4", "#7f7f7f", "#d62728", "#ff7f0e", "#2ca02c"};

// A grid made with "scale": "log" (detected from its values) or one spanning a decade gets
// a logarithmic axis, with tics at the grid's values when there are few.
std::string grid_scale(const std::string& axis, const std::vector<double>& values) {
  if (!geometric(values)) return log_scale_if_wide(axis, values);
  std::vector<double> distinct = values;
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  return "set logscale " + axis + "\n" + (distinct.size() <= 12 ? tics_at(axis, distinct) : "");
}

bool ordered_phase(const std::string& phase) {
  return phase == engine::phase_name(engine::Phase::rotary) ||
         phase == engine::phase_name(engine::Phase::rotary_core);
}

struct Cell {
  std::vector<double> G;
  std::map<std::string, int> phases;
  int not_steady = 0;  ///< runs that met no steady state by max_time
  /// Runs of this point (seeds, other axes) and how many of them ordered (rotary, rotary core).
  int runs() const {
    int n = 0;
    for (const auto& [name, count] : phases) n += count;
    return n;
  }
  int ordered() const {
    int n = 0;
    for (const auto& [name, count] : phases) n += ordered_phase(name) ? count : 0;
    return n;
  }
  double mean_G() const {
    double sum = 0;
    int n = 0;
    for (double g : G)
      if (std::isfinite(g)) sum += g, ++n;
    return n ? sum / n : std::nan("");
  }
  std::string phase() const {
    std::string best;
    int most = 0;
    for (const auto& [name, count] : phases)
      if (count > most) best = name, most = count;
    return best;
  }
};

// Rings the points with runs that met no steady state by max_time (their values are from
// their last window) on a map's last plot line, and says so in its notes.
void ring_not_steady(Figure& figure, const std::map<std::pair<double, double>, Cell>& cells) {
  DataSeries s{"not steady", {"Cv_Pa_s", "y", "not_steady", "runs"}, {}};
  int count = 0, runs = 0;
  for (const auto& [key, cell] : cells) {
    runs += cell.runs();
    if (cell.not_steady == 0) continue;
    count += cell.not_steady;
    s.rows.push_back({key.first, key.second, static_cast<double>(cell.not_steady),
                      static_cast<double>(cell.runs())});
  }
  if (count == 0) return;
  const std::size_t index = figure.add_series(std::move(s));
  std::string& gp = figure.gnuplot;
  if (!gp.empty() && gp.back() == '\n') gp.pop_back();
  gp += ", \\\n     data index " + std::to_string(index) +
        " using 1:2 with points pt 6 ps 3.6 lw 1.5 lc rgb 'black' title " +
        gnuplot_text("not steady by max_time") + "\n";
  figure.notes.push_back(std::to_string(count) + " of " + std::to_string(runs) +
                         " runs met no steady state before max_time (ringed): their values "
                         "are from their last window, not from a steady state.");
}

// max - min of the finite values (1 when they do not differ).
double x_spread(const std::vector<double>& values) {
  double lo = INFINITY, hi = -INFINITY;
  for (double v : values)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  return hi > lo ? hi - lo : 1.0;
}

// An axis spanning at least this factor gets a power-law fit beside the line.
constexpr double kPowerLawSpan = 4;

// A seed's boundary fitted by a line and, over a wide positive axis, by a power law.
struct BoundaryFits {
  std::optional<LineFit> line;
  std::optional<PowerLawFit> power;
};

// A seed's boundary points (columns x, Cv_crit, Cv_below, Cv_above) fitted by a line
// weighted by their brackets' half-widths, with a note of the fit and of the spread across
// the axis, and over an axis spanning kPowerLawSpan or more a note of the weighted power law;
// neither fit (and a note) with fewer than 3 points.
BoundaryFits boundary_fits(const DataSeries& series, const Axis& axis, std::int64_t seed,
                           std::vector<std::string>& notes) {
  std::vector<double> x, y, err;
  double lo = INFINITY, hi = -INFINITY, half_widths = 0;
  for (const auto& row : series.rows) {
    if (!(std::isfinite(row[1]) && std::isfinite(row[2]) && std::isfinite(row[3]))) continue;
    x.push_back(row[0]);
    y.push_back(row[1]);
    err.push_back(0.5 * (row[3] - row[2]));
    lo = std::min(lo, row[1]), hi = std::max(hi, row[1]);
    half_widths += err.back();
  }
  const std::string who = "seed " + std::to_string(seed);
  if (x.size() < 3) {
    notes.push_back(who + ": " + std::to_string(x.size()) +
                    " boundary points, fewer than 3: no line fitted.");
    return {};
  }
  BoundaryFits fits{fit_line_weighted(x, y, err), std::nullopt};
  const std::optional<LineFit>& fit = fits.line;
  if (!fit) return {};
  notes.push_back(
      who + ": Cv_crit = a + b " + axis.column + ", weighted by the brackets' " +
      "half-widths (a resolution, not a seed error): " + describe_line(*fit, "Pa s", axis.unit) +
      ". Across the axis Cv_crit spans " + display_number(lo) + " .. " + display_number(hi) +
      " Pa s (" + display_number(hi - lo) + ") against a mean half-width of " +
      display_number(half_widths / static_cast<double>(x.size())) + ".");
  // Over a wide positive axis a line is not the only plain reading: a power law as well.
  const auto [x_lo, x_hi] = std::minmax_element(x.begin(), x.end());
  if (*x_lo > 0 && *x_hi >= kPowerLawSpan * *x_lo) fits.power = fit_power_law_weighted(x, y, err);
  if (const std::optional<PowerLawFit>& power = fits.power)
    notes.push_back(
        who + ": as a power law, Cv_crit = A " + axis.column + "^k: k = " +
        display_number(power->exponent, 3) + " +- " + display_number(power->exponent_error, 2) +
        " (A = " + display_number(power->prefactor, 3) + ")" +
        describe_chi_squared(power->chi_squared, power->dof, power->p_value, "the power law") +
        ".");
  return fits;
}

}  // namespace

const char* const kPhaseBoundarySql = R"sql(SELECT R_over_d, m, kn, beta, seed, Cv_crit,
       Cv_below, Cv_above, width
FROM phase_boundary
WHERE study = ?1
ORDER BY seed, R_over_d, m, kn, beta)sql";

std::vector<Figure> phase_boundary_figures(const ResultsDatabase& db, const std::string& study) {
  const SqlRows rows = db.query(kPhaseBoundarySql, {study});
  if (rows.empty()) return {};
  std::vector<Figure> figures;
  for (const Axis& axis : kAxes) {
    std::set<double> values;
    for (std::size_t i = 0; i < rows.size(); ++i) values.insert(rows.number_or_nan(i, axis.column));
    if (values.size() < 2) continue;
    Figure figure;
    figure.name = std::string("phase_boundary_") + axis.file_name;
    figure.title = study + ": Cv_crit against " + axis.file_name;
    figure.caption = std::string("Where the state changes along Cv (the `phase_boundary` view: ") +
                     "the largest jump of Vavg between neighbouring Cv, if significant) " +
                     "against " + axis.label + "; bars: the bracket (Cv below and above the " +
                     "jump, refined where the study asks); thesis fig. 5.14-5.28.";
    figure.sql = kPhaseBoundarySql;
    figure.sql_parameters = {study};
    std::map<std::int64_t, DataSeries> by_seed;
    std::vector<double> x_values, y_values;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto seed = static_cast<std::int64_t>(rows.number(i, "seed").value_or(0));
      auto [it, added] =
          by_seed.try_emplace(seed, DataSeries{"seed " + std::to_string(seed),
                                               {axis.column, "Cv_crit", "Cv_below", "Cv_above"},
                                               {}});
      const double x = rows.number_or_nan(i, axis.column);
      it->second.rows.push_back({x, rows.number_or_nan(i, "Cv_crit"),
                                 rows.number_or_nan(i, "Cv_below"),
                                 rows.number_or_nan(i, "Cv_above")});
      x_values.push_back(x);
      y_values.push_back(rows.number_or_nan(i, "Cv_crit"));
    }
    const std::string x_scale = grid_scale("x", x_values);
    std::ostringstream gp;
    gp << "set xlabel " << gnuplot_quote(axis.label) << "\nset ylabel 'C_{v,crit} [Pa s]'\n"
       << x_scale << log_scale_if_wide("y", y_values)
       << "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n"
       << "set key top left\n";
    // Seeds side by side around their grid value (2% apart), not drawn on one spot.
    const bool log_x = !x_scale.empty();
    std::size_t k = 0;
    std::ostringstream plot;
    std::string lines;  // each seed's fitted line dashed, its power law dotted, in its colour
    for (auto& [seed, series] : by_seed) {
      const BoundaryFits fits = boundary_fits(series, axis, seed, figure.notes);
      const std::string colour = std::to_string(k + 1);
      const auto curve = [&](const std::string& name, const std::string& formula, int dash,
                             const std::string& what) {
        gp << name << "_" << colour << "(x) = " << formula << "\n";
        lines += ", \\\n     " + name + "_" + colour + "(x) with lines dt " + std::to_string(dash) +
                 " lc " + colour + " title " +
                 gnuplot_quote(what + ", seed " + std::to_string(seed));
      };
      if (const std::optional<LineFit>& fit = fits.line)
        curve("line", gnuplot_number(fit->intercept) + " + " + gnuplot_number(fit->slope) + " * x",
              2, "line fit");
      if (const std::optional<PowerLawFit>& power = fits.power)
        curve("power",
              gnuplot_number(power->prefactor) + " * x**" + gnuplot_number(power->exponent), 3,
              "power law");
      const std::size_t index = figure.add_series(std::move(series));
      const double shift = 0.02 * (static_cast<double>(k) - 0.5 * (by_seed.size() - 1.0));
      const std::string x = by_seed.size() < 2 ? "1"
                            : log_x            ? "($1 * " + gnuplot_number(1 + shift) + ")"
                                               : "($1 + " + gnuplot_number(shift) + " * " +
                                          gnuplot_number(x_spread(x_values)) + ")";
      plot << (k ? ", \\\n     " : "plot ") << "data index " << index << " using " << x
           << ":2:3:4 with yerrorlines pt 7 ps 1.2 lc " << k + 1 << " title "
           << gnuplot_quote("seed " + std::to_string(seed));
      ++k;
    }
    gp << plot.str() << lines << "\n";
    figure.gnuplot = gp.str();
    figure.notes.push_back(std::to_string(rows.size()) +
                           " boundary points; a point of the grid whose Cv chain has no "
                           "significant jump has none.");
    figures.push_back(std::move(figure));
  }
  return figures;
}

std::vector<Figure> phase_map_figures(const ResultsDatabase& db, const std::string& study) {
  const SqlRows rows = db.query(kPhaseMapSql, {study});
  if (rows.empty()) return {};
  std::vector<const Axis*> axes;
  for (const Axis& axis : kAxes) {
    std::set<double> values;
    for (std::size_t i = 0; i < rows.size(); ++i) values.insert(rows.number_or_nan(i, axis.column));
    if (values.size() > 1) axes.push_back(&axis);
  }
  if (axes.empty()) axes.push_back(&kAxes[0]);  // only Cv varies: a one-row map over beta
  bool pooled_across_seeds = false;

  std::vector<Figure> figures;
  for (const Axis* axis : axes) {
    std::map<std::pair<double, double>, Cell> cells;
    std::vector<double> Cv_values, y_values;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const double Cv = rows.number_or_nan(i, "Cv"), y = rows.number_or_nan(i, axis->column);
      Cell& cell = cells[{Cv, y}];
      cell.G.push_back(rows.number_or_nan(i, "G"));
      cell.phases[rows.text(i, "phase")] += 1;
      cell.not_steady += rows.number(i, "converged").value_or(1) == 0 ? 1 : 0;
      Cv_values.push_back(Cv);
      y_values.push_back(y);
    }
    bool pooled = false;
    for (const auto& [key, cell] : cells) pooled |= cell.G.size() > 1;
    pooled_across_seeds |= pooled;
    const std::string axes_text = std::string("(Cv, ") + axis->file_name + ")";
    const std::string scales = grid_scale("x", Cv_values) + grid_scale("y", y_values);
    const std::string labels =
        std::string("set xlabel 'C_v [Pa s]'\nset ylabel ") + gnuplot_quote(axis->label) +
        "\nset autoscale fix\nset offsets graph 0.08, " + "graph 0.08, graph 0.08, graph 0.08\n";

    Figure phases;
    phases.name = std::string("phase_map_Cv_") + axis->file_name;
    phases.sql = kPhaseMapSql;
    phases.sql_parameters = {study};
    std::ostringstream gp;
    if (pooled) {
      // Several runs (seeds) per point: how many of them ordered, not one label for all.
      phases.title = study + ": fraction of runs that ordered over " + axes_text;
      phases.caption =
          "Fraction of the runs at each point of " + axes_text +
          " (its seeds, and the values of other swept axes) that ordered (phase rotary or "
          "rotary-core), as colour and as k/n beside the point; thesis fig. 5.26-5.28.";
      DataSeries s{"ordered fraction",
                   {"Cv_Pa_s", axis->column, "ordered_fraction", "ordered", "runs", "G"},
                   {}};
      for (const auto& [key, cell] : cells)
        s.rows.push_back({key.first, key.second, static_cast<double>(cell.ordered()) / cell.runs(),
                          static_cast<double>(cell.ordered()), static_cast<double>(cell.runs()),
                          cell.mean_G()});
      phases.add_series(std::move(s));
      gp << labels << scales << "set palette defined (0 '#1f77b4', 0.5 '#f7f7f7', 1 '#d62728')\n"
         << "set cbrange [0:1]\n"
         << "set cblabel 'fraction of runs ordered (rotary)'\n"
         << "set key outside right top\n"
         << "plot data index 0 using 1:2:3 with points pt 5 ps 3 lc palette title 'ordered "
            "fraction', \\\n"
         << "     data index 0 using 1:2:(sprintf('%d/%d', $4, $5)) with labels offset 0, 1.6 "
            "font ',8' notitle\n";
      phases.gnuplot = gp.str();
      ring_not_steady(phases, cells);
      figures.push_back(std::move(phases));
    } else {
      phases.title = study + ": phases over " + axes_text;
      phases.caption = "Phase label of each run over " + axes_text +
                       " (the engine's labels; their thresholds are in docs/model.md); thesis "
                       "fig. 5.26-5.28.";
      std::vector<std::string> order = known_phases();
      for (const auto& [key, cell] : cells)
        if (std::find(order.begin(), order.end(), cell.phase()) == order.end())
          order.push_back(cell.phase());
      gp << labels << scales << "set key outside right top\nplot ";
      bool first = true;
      for (std::size_t p = 0; p < order.size(); ++p) {
        DataSeries s{order[p], {"Cv_Pa_s", axis->column, "G"}, {}};
        for (const auto& [key, cell] : cells)
          if (cell.phase() == order[p]) s.rows.push_back({key.first, key.second, cell.mean_G()});
        if (s.rows.empty()) continue;
        const std::string colour = p < std::size(kPhaseColours) ? kPhaseColours[p] : "#9467bd";
        const std::size_t index = phases.add_series(std::move(s));
        gp << (first ? "" : ", \\\n     ") << "data index " << index
           << " using 1:2 with points pt 5 ps 3 lc rgb '" << colour << "' title "
           << gnuplot_text(order[p]);
        first = false;
      }
      gp << "\n";
      phases.gnuplot = gp.str();
      ring_not_steady(phases, cells);
      figures.push_back(std::move(phases));
    }

    Figure binder;
    binder.name = std::string("binder_map_Cv_") + axis->file_name;
    binder.title = study + ": Binder cumulant over " + axes_text;
    binder.caption = "Binder cumulant G of each run over " + axes_text +
                     " (2/3: ordered, 1/3: disordered); the value is printed beside each point.";
    binder.sql = kPhaseMapSql;
    binder.sql_parameters = {study};
    DataSeries s{"G", {"Cv_Pa_s", axis->column, "G"}, {}};
    for (const auto& [key, cell] : cells) s.rows.push_back({key.first, key.second, cell.mean_G()});
    binder.add_series(std::move(s));
    std::ostringstream bp;
    bp << labels << scales
       << "set palette defined (0.333 '#2166ac', 0.5 '#f7f7f7', 0.667 '#b2182b')\n"
       << "set cbrange [0.25:0.75]\n"
       << "set cblabel 'G'\n"
       << "set key outside right top\n"
       << "plot data index 0 using 1:2:3 with points pt 5 ps 3 lc palette title 'G', \\\n"
       << "     data index 0 using 1:2:(sprintf('%.2f', $3)) with labels offset 0, 1.6 font ',8' "
          "notitle\n";
    binder.gnuplot = bp.str();
    ring_not_steady(binder, cells);
    figures.push_back(std::move(binder));
  }
  for (Figure& f : phase_boundary_figures(db, study)) figures.push_back(std::move(f));
  if (pooled_across_seeds)
    for (Figure& f : figures)
      f.notes.push_back(
          "Several runs share a point of this map (seeds or other axes): G is their mean, and "
          "the phase map shows the fraction of them that ordered.");
  return figures;
}

}  // namespace sweep::results
