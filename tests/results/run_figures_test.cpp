// The per-run figures' content on the synthetic loop (known histograms and rotation senses)
// and the phase maps on a synthetic grid with 3 seeds: v_theta flipped by the rotation
// sense, axes fitted to the data, the MSD's ballistic and diffusive guides, log axes for a
// geometric grid and the fraction of seeds that ordered.

#include "sweep/results/run_figures.hpp"

#include <gtest/gtest.h>

#include <regex>

#include "sweep/results/phase_map_figures.hpp"
#include "sweep_process.hpp"
#include "synthetic_grid_db.hpp"
#include "synthetic_loop_db.hpp"

namespace sweep::results {
namespace {

using testing::ScratchDir;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The ordered forward run at Cv 0.25 of R/d 4 (counter-clockwise) and of R/d 8 (clockwise).
std::vector<ChosenRun> ordered_runs_of_both_senses(const ResultsDatabase& db) {
  const SqlRows rows = db.query(
      "SELECT r.run_id FROM runs r JOIN results res USING (run_id) WHERE r.study = 'loop' AND "
      "r.Cv = 0.25 AND r.direction = 'forward' ORDER BY r.R_over_d");
  std::vector<std::string> ids;
  for (std::size_t i = 0; i < rows.size(); ++i) ids.push_back(rows.text(i, "run_id"));
  std::vector<std::string> skipped;
  std::vector<ChosenRun> runs = choose_runs(db, "loop", ids, skipped);
  EXPECT_TRUE(skipped.empty());
  return runs;
}

class RunFigures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir;
    testing::write_synthetic_loop_db(dir_->file("loop.db"), "loop", "none");
    testing::write_synthetic_grid_db(dir_->file("grid.db"), "grid");
    testing::write_synthetic_grid_db(dir_->file("sloped.db"), "sloped", true);
  }
  static void TearDownTestSuite() { delete dir_; }
  static ScratchDir* dir_;
};
ScratchDir* RunFigures::dir_ = nullptr;

TEST_F(RunFigures, HistogramsFlipVthetaByTheRotationSenseSoBothSensesOverlay) {
  const ResultsDatabase db(dir_->file("loop.db"));
  const std::vector<ChosenRun> runs = ordered_runs_of_both_senses(db);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].rotation_sense, 1);
  EXPECT_EQ(runs[1].rotation_sense, -1);
  const auto figure = velocity_histogram_figure(db, "loop", runs);
  ASSERT_TRUE(figure);
  ASSERT_EQ(figure->series.size(), 4u);  // run 0 v_r, run 0 v_theta, run 1 v_r, run 1 v_theta
  const DataSeries& ccw = figure->series[1];
  const DataSeries& cw = figure->series[3];
  EXPECT_EQ(cw.columns.at(0), "sense_x_centre");
  // Mirrored: the clockwise run's mass at -0.75 lands at +0.75, on the other run's.
  EXPECT_EQ(ccw.rows, cw.rows);
  ASSERT_EQ(cw.rows.size(), 4u);
  EXPECT_DOUBLE_EQ(cw.rows.back()[0], 0.75);
  EXPECT_DOUBLE_EQ(cw.rows.back()[1], 1.5);
  // The key says which run is flipped, and only that one.
  const std::string& gp = figure->gnuplot;
  const std::size_t flipped = gp.find("v_θ flipped (clockwise)");
  ASSERT_NE(flipped, std::string::npos) << gp;
  EXPECT_EQ(gp.find("v_θ flipped (clockwise)", flipped + 1), std::string::npos) << gp;
  EXPECT_NE(gp.rfind("data index 2", flipped), std::string::npos) << "run 1, in the key";
  // v_r has samples in the inner bins only (centres +-0.25, 0.5 wide): the axis spans them
  // and a bin beyond, not the histogram's +-1.
  EXPECT_TRUE(contains(gp, "set xrange [-0.75:0.75]")) << gp;
  // v_theta after the flip: the bins at 0.25 and 0.75.
  EXPECT_TRUE(contains(gp, "set xrange [-0.25:1.25]")) << gp;
}

TEST_F(RunFigures, MsdHasBallisticAndDiffusiveGuidesThroughTheFirstRun) {
  const ResultsDatabase db(dir_->file("loop.db"));
  const auto figure = msd_figure(db, "loop", ordered_runs_of_both_senses(db));
  ASSERT_TRUE(figure);
  const std::string& gp = figure->gnuplot;
  // MSD 0.01 k at lag 0.1 k, k = 1..5: slope 2 from the first point, slope 1 from the last.
  EXPECT_TRUE(contains(gp, "x0 = 0.1; y0 = 0.01\n")) << gp;
  EXPECT_TRUE(contains(gp, "x1 = 0.5; y1 = 0.05\n")) << gp;
  EXPECT_TRUE(contains(gp, "y0 * (x / x0)**2 with lines")) << gp;
  EXPECT_TRUE(contains(gp, "title 'slope 2 (ballistic)'")) << gp;
  EXPECT_TRUE(contains(gp, "y1 * (x / x1) with lines")) << gp;
  EXPECT_TRUE(contains(gp, "title 'slope 1 (diffusive)'")) << gp;
  // Axes fitted to the curves, so the guides do not stretch them.
  EXPECT_TRUE(contains(gp, "set xrange [0.08:0.625]")) << gp;
  EXPECT_TRUE(contains(gp, "set yrange [0.008:0.0625]")) << gp;
}

TEST(GridAxes, AGeometricGridIsDetectedFromItsValues) {
  EXPECT_TRUE(geometric({0.005, 0.01, 0.02}));
  EXPECT_TRUE(geometric({5, 7.94, 12.6, 20, 31.7, 50.4, 80}));
  EXPECT_TRUE(geometric({1, 2, 3, 4}));  // 1, 2, 4 with a refinement point between
  EXPECT_FALSE(geometric({1, 2, 3}));
  EXPECT_FALSE(geometric({0.01, 0.02}));  // two values make no progression
  EXPECT_FALSE(geometric({0, 1, 2, 4}));  // no logarithm of 0
  EXPECT_FALSE(geometric({10, 20, 30, 40, 50}));
}

TEST_F(RunFigures, PhaseMapOfSeveralSeedsShowsTheFractionThatOrderedOnLogAxes) {
  const ResultsDatabase db(dir_->file("grid.db"));
  const std::vector<Figure> figures = phase_map_figures(db, "grid");
  const Figure* phases = nullptr;
  const Figure* binder = nullptr;
  for (const Figure& f : figures) {
    if (f.name == "phase_map_Cv_beta") phases = &f;
    if (f.name == "binder_map_Cv_beta") binder = &f;
  }
  ASSERT_TRUE(phases && binder);
  // One point per (Cv, beta) with how many of its 3 seeds ordered: seed 1 from Cv 2 on, the
  // others at 4.
  ASSERT_EQ(phases->series.size(), 1u);
  const DataSeries& s = phases->series[0];
  ASSERT_EQ(s.columns.at(2), "ordered_fraction");
  ASSERT_EQ(s.rows.size(), 9u);
  for (const std::vector<double>& row : s.rows) {
    const double expected = row[0] == 1 ? 0.0 : row[0] == 2 ? 1.0 / 3 : 1.0;
    EXPECT_DOUBLE_EQ(row[2], expected) << "Cv " << row[0] << ", beta " << row[1];
    EXPECT_EQ(row[4], 3) << "every seed of the point counted";
  }
  EXPECT_TRUE(contains(phases->gnuplot, "sprintf('%d/%d', $4, $5)")) << phases->gnuplot;
  // beta 0.005, 0.01, 0.02 spans less than a decade but is geometric: log axis, tics at the
  // grid; Cv 1, 2, 4 too.
  for (const Figure* f : {phases, binder}) {
    EXPECT_TRUE(contains(f->gnuplot, "set logscale y\nset ytics (0.005, 0.01, 0.02)\n"))
        << f->gnuplot;
    EXPECT_TRUE(contains(f->gnuplot, "set logscale x\nset xtics (1, 2, 4)\n")) << f->gnuplot;
  }
}

// A run that met no steady state by max_time is ringed on the maps (the phase map and the
// Binder map) and counted in their notes: seed 1 at Cv 1, beta 0.02 of the sloped grid.
TEST_F(RunFigures, MapsRingTheRunsThatMetNoSteadyState) {
  const ResultsDatabase db(dir_->file("sloped.db"));
  int ringed_maps = 0;
  for (const Figure& f : phase_map_figures(db, "sloped")) {
    const bool map = f.name == "phase_map_Cv_beta" || f.name == "binder_map_Cv_beta";
    const DataSeries* ring = nullptr;
    for (const DataSeries& s : f.series)
      if (s.title == "not steady") ring = &s;
    if (!map) {
      EXPECT_EQ(ring, nullptr) << f.name;
      continue;
    }
    ASSERT_NE(ring, nullptr) << f.name;
    ASSERT_EQ(ring->rows.size(), 1u);
    EXPECT_EQ(ring->rows[0], (std::vector<double>{1, 0.02, 1, 3})) << "one of the point's 3 runs";
    EXPECT_TRUE(
        contains(f.gnuplot, "pt 6 ps 3.6 lw 1.5 lc rgb 'black' title 'not steady by max\\_time'\n"))
        << f.gnuplot;
    bool noted = false;
    for (const std::string& note : f.notes)
      noted |= contains(note, "1 of 27 runs met no steady state");
    EXPECT_TRUE(noted) << f.name;
    ++ringed_maps;
  }
  EXPECT_EQ(ringed_maps, 2);
  // The grid whose runs all met it has no ring.
  for (const Figure& f : phase_map_figures(ResultsDatabase(dir_->file("grid.db")), "grid"))
    EXPECT_FALSE(contains(f.gnuplot, "not steady")) << f.name;
}

// Each seed's boundary gets a line weighted by its brackets: seed 1 jumps in [1, 2] at beta
// 0.005 and in [2, 4] at 0.01 and 0.02 (Cv_crit 1.5, 3, 3 with half-widths 0.5, 1, 1);
// seeds 2 and 3 in [2, 4] everywhere (flat).
TEST_F(RunFigures, PhaseBoundaryFitsALinePerSeedWeightedByTheBrackets) {
  const ResultsDatabase db(dir_->file("sloped.db"));
  const std::vector<Figure> figures = phase_boundary_figures(db, "sloped");
  ASSERT_EQ(figures.size(), 1u);
  const Figure& f = figures[0];
  EXPECT_EQ(f.name, "phase_boundary_beta");
  ASSERT_EQ(f.series.size(), 3u);
  // The weighted line through seed 1's points, by the normal equations.
  const double x[] = {0.005, 0.01, 0.02}, y[] = {1.5, 3, 3}, w[] = {4, 1, 1};
  double S = 0, Sx = 0, Sy = 0, Sxx = 0, Sxy = 0;
  for (int i = 0; i < 3; ++i) {
    S += w[i], Sx += w[i] * x[i], Sy += w[i] * y[i];
    Sxx += w[i] * x[i] * x[i], Sxy += w[i] * x[i] * y[i];
  }
  const double slope = (S * Sxy - Sx * Sy) / (S * Sxx - Sx * Sx);
  const double intercept = (Sy - slope * Sx) / S;
  ASSERT_GT(slope, 0);
  const std::regex line(R"(line_1\(x\) = ([0-9.e+-]+) \+ ([0-9.e+-]+) \* x)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(f.gnuplot, m, line)) << f.gnuplot;
  EXPECT_NEAR(std::stod(m[1]), intercept, 1e-6 * intercept);
  EXPECT_NEAR(std::stod(m[2]), slope, 1e-6 * slope);
  EXPECT_LT(f.gnuplot.find("line_1(x) ="), f.gnuplot.find("plot ")) << "defined before use";
  EXPECT_TRUE(contains(f.gnuplot, "line_1(x) with lines dt 2 lc 1 title 'line fit, seed 1'"))
      << f.gnuplot;
  EXPECT_TRUE(contains(f.gnuplot, "line_3(x) with lines dt 2 lc 3")) << f.gnuplot;
  bool seed1 = false, flat = false;
  for (const std::string& note : f.notes) {
    seed1 |= contains(note, "seed 1: Cv_crit = a + b beta") && contains(note, "Pa s per m/s^2") &&
             contains(note, "spans 1.5 .. 3 Pa s (1.5)");
    flat |= contains(note, "seed 2: Cv_crit = a + b beta") && contains(note, "slope 0 +- ") &&
            contains(note, "spans 3 .. 3 Pa s");
  }
  EXPECT_TRUE(seed1 && flat) << f.notes.size();
  // beta spans 4x, so a power law as well: on logs seed 1's points (errors 1/3 of each
  // Cv_crit, equal weights in log) rise by ln 2 over 2 ln 2 of log beta: k = 0.5; the flat
  // seeds k = 0.
  bool seed1_power = false, flat_power = false;
  for (const std::string& note : f.notes) {
    seed1_power |= contains(note, "seed 1: as a power law, Cv_crit = A beta^k: k = 0.5 +- ");
    flat_power |= contains(note, "seed 3: as a power law, Cv_crit = A beta^k: k = 0 +- ");
  }
  EXPECT_TRUE(seed1_power && flat_power) << f.notes.size();
  EXPECT_TRUE(contains(f.gnuplot, " * x**0.5\n")) << f.gnuplot;
  EXPECT_TRUE(contains(f.gnuplot, "power_1(x) with lines dt 3 lc 1 title 'power law, seed 1'"))
      << f.gnuplot;
}

}  // namespace
}  // namespace sweep::results
