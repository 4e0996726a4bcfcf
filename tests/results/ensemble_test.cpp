// Critical points over seeds on a synthetic 3-seed study with known numbers: the ensemble
// views' mean and standard error against an independent computation from the per-seed
// rows, the half-height crossing and its error, loop widths, times to order, the
// short-window flag, no fit through fewer than 3 sizes, and the figures.

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "../orchestrator/scratch_dir.hpp"
#include "sweep/results/ensemble_figures.hpp"
#include "sweep/results/figure.hpp"
#include "sweep/results/results_database.hpp"
#include "sweep_process.hpp"
#include "synthetic_ensemble_db.hpp"

namespace sweep::results {
namespace {

using testing::synthetic_backward_shift;
using testing::synthetic_forward_Cv;
using testing::synthetic_order_time;

class Ensemble : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new orchestrator::testing::ScratchDir;
    path_ = dir_->file("ensemble.db");
    testing::write_synthetic_ensemble_db(path_, "ens");
  }
  static void TearDownTestSuite() { delete dir_; }
  ResultsDatabase db() const { return ResultsDatabase(path_); }
  static inline orchestrator::testing::ScratchDir* dir_ = nullptr;
  static inline std::string path_;
};

// The forward branch's half-height point: its jump's bracket is [jump - 0.125, jump +
// 0.125], crossed at x = (0.175 - 0.05) / 0.3 of it.
double forward_half_height(double R_over_d, std::uint64_t seed) {
  return synthetic_forward_Cv(R_over_d, seed) - 0.125 + 0.25 * (0.125 / 0.3);
}

struct Stats {
  double mean = 0, se = NAN, min = INFINITY, max = -INFINITY;
  std::size_t n = 0;
};
Stats stats_of(const std::vector<double>& x) {
  Stats s;
  s.n = x.size();
  for (double v : x) {
    s.mean += v / static_cast<double>(x.size());
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  }
  if (x.size() > 1) {
    double ss = 0;
    for (double v : x) ss += (v - s.mean) * (v - s.mean);
    s.se = std::sqrt(ss / static_cast<double>(x.size() - 1) / static_cast<double>(x.size()));
  }
  return s;
}

TEST_F(Ensemble, JumpRowsOfCriticalPointsAreTodaysWithTheirRule) {
  const SqlRows rows = db().query(
      "SELECT R_over_d, seed, Cv_crit_forward, Cv_crit_backward, rule FROM critical_points "
      "WHERE study = 'ens' ORDER BY R_over_d, seed");
  ASSERT_EQ(rows.size(), 6u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double R = *rows.number(i, "R_over_d");
    const auto seed = static_cast<std::uint64_t>(*rows.number(i, "seed"));
    EXPECT_EQ(rows.text(i, "rule"), "jump");
    EXPECT_DOUBLE_EQ(*rows.number(i, "Cv_crit_forward"), synthetic_forward_Cv(R, seed));
    // R/d 8's gradual decline: the first of its equal steps, below the plateau.
    EXPECT_DOUBLE_EQ(
        *rows.number(i, "Cv_crit_backward"),
        R == 4 ? synthetic_forward_Cv(R, seed) - 0.5 : 1.375 + synthetic_backward_shift(seed));
  }
}

TEST_F(Ensemble, SeedStatisticsEqualAnIndependentComputationFromThePerSeedRows) {
  const ResultsDatabase d = db();
  const SqlRows per_seed = d.query(
      "SELECT R_over_d, direction, rule, Cv_crit FROM transition_points WHERE study = 'ens'");
  std::map<std::tuple<double, std::string, std::string>, std::vector<double>> groups;
  for (std::size_t i = 0; i < per_seed.size(); ++i)
    groups[{*per_seed.number(i, "R_over_d"), per_seed.text(i, "direction"),
            per_seed.text(i, "rule")}]
        .push_back(*per_seed.number(i, "Cv_crit"));
  const SqlRows view = d.query(
      "SELECT R_over_d, direction, rule, seeds, seeds_with_point, Cv_crit, Cv_crit_se, "
      "Cv_crit_min, Cv_crit_max FROM critical_point_ensembles WHERE study = 'ens'");
  ASSERT_EQ(view.size(), 8u);  // 2 sizes x 2 directions x 2 rules
  for (std::size_t i = 0; i < view.size(); ++i) {
    const auto key = std::make_tuple(*view.number(i, "R_over_d"), view.text(i, "direction"),
                                     view.text(i, "rule"));
    const Stats s = stats_of(groups.at(key));
    EXPECT_EQ(*view.number(i, "seeds"), 3);
    EXPECT_EQ(*view.number(i, "seeds_with_point"), static_cast<double>(s.n));
    EXPECT_NEAR(*view.number(i, "Cv_crit"), s.mean, 1e-12);
    EXPECT_NEAR(*view.number(i, "Cv_crit_se"), s.se, 1e-12);
    EXPECT_NEAR(*view.number(i, "Cv_crit_min"), s.min, 1e-12);
    EXPECT_NEAR(*view.number(i, "Cv_crit_max"), s.max, 1e-12);
  }
  // The known answer: forward jumps at 2.125 +- 0.25 over seeds: SE 0.25 / sqrt(3).
  const SqlRows f = d.query(
      "SELECT Cv_crit, Cv_crit_se FROM critical_point_ensembles WHERE study = 'ens' AND "
      "R_over_d = 4 AND direction = 'forward' AND rule = 'jump'");
  EXPECT_NEAR(*f.number(0, "Cv_crit"), 2.125, 1e-12);
  EXPECT_NEAR(*f.number(0, "Cv_crit_se"), 0.25 / std::sqrt(3.0), 1e-12);
}

TEST_F(Ensemble, HalfHeightCrossingOfAGradualBranchIsInterpolatedWithItsError) {
  const SqlRows rows = db().query(
      "SELECT seed, Cv_crit, Cv_crit_err, Cv_below, Cv_above, plateau, level FROM "
      "transition_points WHERE study = 'ens' AND R_over_d = 8 AND direction = 'backward' AND "
      "rule = 'half_height' ORDER BY seed");
  ASSERT_EQ(rows.size(), 3u);
  // 0.25 -> 0.15 over 0.25 Pa s crosses 0.175 at x = 0.75; the error 2.5 x 0.01 sqrt(0.0625
  // + 0.5625 + 0.25).
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double shift = synthetic_backward_shift(static_cast<std::uint64_t>(i + 1));
    EXPECT_NEAR(*rows.number(i, "Cv_crit"), 1.0625 + shift, 1e-12);
    EXPECT_NEAR(*rows.number(i, "Cv_crit_err"), 2.5 * 0.01 * std::sqrt(0.875), 1e-12);
    EXPECT_NEAR(*rows.number(i, "Cv_below"), 1.0 + shift, 1e-12);
    EXPECT_NEAR(*rows.number(i, "Cv_above"), 1.25 + shift, 1e-12);
    EXPECT_NEAR(*rows.number(i, "plateau"), 0.35, 1e-12);
    EXPECT_NEAR(*rows.number(i, "level"), 0.175, 1e-12);
  }
  // A sharp jump 0.05 -> 0.35: half the plateau (0.175) is crossed inside the jump's
  // bracket, at x = 0.125 / 0.3 of it.
  const SqlRows sharp = db().query(
      "SELECT Cv_crit FROM transition_points WHERE study = 'ens' AND R_over_d = 4 AND "
      "direction = 'forward' AND rule = 'half_height' ORDER BY seed");
  ASSERT_EQ(sharp.size(), 3u);
  EXPECT_NEAR(*sharp.number(0, "Cv_crit"), forward_half_height(4, 1), 1e-12);
}

TEST_F(Ensemble, LoopWidthsOverSeeds) {
  const SqlRows rows = db().query(
      "SELECT R_over_d, rule, seeds, width, width_se, Cv_crit_mean FROM loop_widths WHERE study "
      "= 'ens' ORDER BY R_over_d, rule");
  ASSERT_EQ(rows.size(), 4u);
  // R/d 4, jump rule: forward - backward = 0.5 for every seed.
  EXPECT_EQ(rows.text(1, "rule"), "jump");
  EXPECT_NEAR(*rows.number(1, "width"), 0.5, 1e-12);
  EXPECT_NEAR(*rows.number(1, "width_se"), 0.0, 1e-12);
  EXPECT_EQ(*rows.number(1, "seeds"), 3);
  // R/d 8, half-height: the forward crossing minus 1.0625 + shift, alike for every seed.
  EXPECT_EQ(rows.text(2, "rule"), "half_height");
  EXPECT_NEAR(*rows.number(2, "width"), forward_half_height(8, 2) - 1.0625, 1e-12);
  EXPECT_NEAR(*rows.number(2, "width_se"), 0.0, 1e-12);
}

TEST_F(Ensemble, TimesToOrderCountPassagesFromTheOtherState) {
  const ResultsDatabase d = db();
  // Each seed's first ordered forward run (R/d 4: Cv 2, 2.25, 2.5) orders at 20 + 5 seed.
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const double first = std::ceil(synthetic_forward_Cv(4, seed) / 0.25) * 0.25;
    const SqlRows run = d.query(
        "SELECT transition, transition_time_s FROM hysteresis WHERE study = 'ens' AND R_over_d "
        "= 4 AND direction = 'forward' AND seed = " +
        std::to_string(seed) + " AND Cv = " + std::to_string(first));
    ASSERT_EQ(run.size(), 1u);
    EXPECT_EQ(run.text(0, "transition"), "orders");
    EXPECT_NEAR(*run.number(0, "transition_time_s"), synthetic_order_time(seed), 0.5);
  }
  const auto view = [&](double Cv) {
    return d.query(
        "SELECT runs, changed, changed_other_way, time_s, time_s_se, watched_s, short_windows "
        "FROM ordering_times WHERE study = 'ens' AND R_over_d = 4 AND direction = 'forward' AND "
        "Cv = " +
        std::to_string(Cv));
  };
  // Cv 2.25: seed 2 orders from a disordered parent, seed 3 starts disordered and stays so
  // (censored at 100 s), seed 1 starts from a rotating parent and is not counted.
  const SqlRows mid = view(2.25);
  ASSERT_EQ(mid.size(), 1u);
  EXPECT_EQ(*mid.number(0, "runs"), 2);
  EXPECT_EQ(*mid.number(0, "changed"), 1);
  EXPECT_EQ(*mid.number(0, "changed_other_way"), 0);
  EXPECT_NEAR(*mid.number(0, "time_s"), synthetic_order_time(2), 0.5);
  EXPECT_FALSE(mid.number(0, "time_s_se"));  // one passage: no spread
  EXPECT_NEAR(*mid.number(0, "watched_s"), 100, 1e-12);
  // Cv 2.75: every seed from a rotating parent; their rise from 0.2 to 0.35 is a change of V
  // (the per-run transition says "orders") but no passage from disorder.
  const SqlRows relaxed = d.query(
      "SELECT COUNT(*) AS n FROM hysteresis WHERE study = 'ens' AND R_over_d = 4 AND direction = "
      "'forward' AND Cv = 2.75 AND transition = 'orders'");
  EXPECT_EQ(*relaxed.number(0, "n"), 3);
  const SqlRows high = view(2.75);
  EXPECT_EQ(*high.number(0, "runs"), 0);
  EXPECT_EQ(*high.number(0, "changed"), 0);
  EXPECT_FALSE(high.number(0, "time_s"));
  // Below every seed's jump all start disordered and none changes; their windows are short.
  const SqlRows low = view(1);
  EXPECT_EQ(*low.number(0, "runs"), 3);
  EXPECT_EQ(*low.number(0, "changed"), 0);
  EXPECT_FALSE(low.number(0, "time_s"));
  EXPECT_EQ(*low.number(0, "short_windows"), 3);
}

TEST_F(Ensemble, ShortWindowFlagFollowsTheAutocorrelationTime) {
  const SqlRows rows = db().query(
      "SELECT Vavg, tau_V_s, window_over_tau, short_window, G_err FROM hysteresis WHERE study = "
      "'ens' AND R_over_d = 4 AND direction = 'forward' AND seed = 1 AND Cv IN (1, 3) ORDER BY "
      "Cv");
  ASSERT_EQ(rows.size(), 2u);
  // AR(1) phi 0.95 at 0.5 s: tau ~ 19.5 samples ~ 10 s; 50 s is ~5 tau.
  EXPECT_GT(*rows.number(0, "tau_V_s"), 3.0);
  EXPECT_EQ(*rows.number(0, "short_window"), 1);
  EXPECT_NEAR(*rows.number(0, "window_over_tau"), 50 / *rows.number(0, "tau_V_s"), 1e-9);
  // Independent noise: tau ~ 0.25 s, 200 of them.
  EXPECT_LT(*rows.number(1, "tau_V_s"), 0.5);
  EXPECT_EQ(*rows.number(1, "short_window"), 0);
  EXPECT_GT(*rows.number(1, "G_err"), 0);
}

TEST_F(Ensemble, TwoSizesAreNotFittedAndFiguresShowSeedErrors) {
  const std::vector<EnsemblePoint> points = read_critical_point_ensembles(db(), "ens");
  const EnsembleFit fit = fit_ensemble(points, "forward", "jump");
  EXPECT_FALSE(fit.fit) << "a line through two sizes is no test of a power law";
  EXPECT_NE(fit.note.find("it needs points at 3 or more sizes (2 here"), std::string::npos)
      << fit.note;
  const auto figure = ensemble_critical_point_figure(points, "ens", "jump");
  ASSERT_TRUE(figure);
  ASSERT_EQ(figure->series.size(), 2u);
  ASSERT_EQ(figure->series[0].rows.size(), 2u);
  EXPECT_NEAR(figure->series[0].rows[0][2], 0.25 / std::sqrt(3.0), 1e-12);  // the SE column
  EXPECT_NE(figure->gnuplot.find("with yerrorbars"), std::string::npos);
  EXPECT_EQ(figure->gnuplot.find("fit_"), std::string::npos) << "points only:\n" << figure->gnuplot;
  EXPECT_NE(figure->gnuplot.find("set yrange ["), std::string::npos) << "fitted to the points";
  EXPECT_TRUE(ordering_time_figure(db(), "ens"));
  EXPECT_TRUE(loop_width_figure(db(), "ens"));
}

TEST_F(Ensemble, FiguresRenderWithGnuplot) {
  const std::string gnuplot = find_gnuplot();
  if (gnuplot.empty()) GTEST_SKIP() << "gnuplot not installed";
  const std::vector<EnsemblePoint> points = read_critical_point_ensembles(db(), "ens");
  std::vector<Figure> figures;
  for (const char* rule : {"jump", "half_height"})
    if (auto f = ensemble_critical_point_figure(points, "ens", rule)) figures.push_back(*f);
  for (auto f : {ordering_time_figure(db(), "ens"), loop_width_figure(db(), "ens")})
    if (f) figures.push_back(*f);
  ASSERT_EQ(figures.size(), 4u);
  testing::ScratchDir dir;
  const FigureWriter writer(dir.file("f"), ImageFormat::svg, gnuplot);
  for (const Figure& figure : figures) {
    const RenderOutcome outcome = writer.write(figure);
    EXPECT_TRUE(outcome.rendered) << figure.name << ": " << outcome.message;
  }
  // The time-to-order figure labels each point with k/n: at R/d 4, Cv 2.25, 1 of 2 ordered.
  const std::string svg = testing::slurp(dir.file("f/ordering_times.svg"));
  EXPECT_NE(svg.find(">1/2<"), std::string::npos);
}

TEST(EnsembleFit, ThreeSizesAreFittedWeighted) {
  // Cv = 10 / (R/d) at R/d 5, 10, 20, SE 5% of the point, 3 seeds each.
  std::vector<EnsemblePoint> points;
  for (double size : {5.0, 10.0, 20.0})
    points.push_back(
        {size, "forward", "jump", 3, 3, 10 / size, 0.5 / size, 9 / size, 11 / size, 0.1});
  const EnsembleFit fit = fit_ensemble(points, "forward", "jump");
  ASSERT_TRUE(fit.fit) << fit.note;
  EXPECT_TRUE(fit.fit->weighted);
  EXPECT_EQ(fit.fit->points, 3u);
  EXPECT_NEAR(fit.fit->exponent, -1, 1e-9);
  const auto figure = ensemble_critical_point_figure(points, "s", "jump");
  ASSERT_TRUE(figure);
  EXPECT_NE(figure->gnuplot.find("fit_forward(x) with lines"), std::string::npos)
      << figure->gnuplot;
}

}  // namespace
}  // namespace sweep::results
