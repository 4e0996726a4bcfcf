// Each figure's query on a database made by real quick studies (`sweep run` on
// tests/results/tiny-*.json): the rows a figure draws are the rows the study wrote.

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "quick_study_db.hpp"
#include "sweep/results/hysteresis_figures.hpp"
#include "sweep/results/impulse_figures.hpp"
#include "sweep/results/phase_map_figures.hpp"
#include "sweep/results/run_figures.hpp"

namespace sweep::results {
namespace {

class QuickStudyFigures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    db_ = std::make_unique<ResultsDatabase>(testing::quick_study_db());
  }
  static void TearDownTestSuite() { db_.reset(); }
  static const ResultsDatabase& db() { return *db_; }
  static std::size_t count(const std::string& sql) {
    return static_cast<std::size_t>(db().query(sql).number(0, "n").value_or(-1));
  }

 private:
  static inline std::unique_ptr<ResultsDatabase> db_;
};

TEST_F(QuickStudyFigures, HysteresisLoopsAndBinderCumulant) {
  const std::vector<LoopBranch> branches = read_loop_branches(db(), "tiny-hysteresis");
  // R/d 4 and 5, forward and backward, Cv 0.5, 2, 6 each.
  ASSERT_EQ(branches.size(), 4u);
  EXPECT_EQ(branches[0].R_over_d, 4);
  EXPECT_EQ(branches[0].direction, "forward");
  EXPECT_EQ(branches[1].direction, "backward");
  EXPECT_EQ(branches[3].R_over_d, 5);
  for (const LoopBranch& b : branches) {
    ASSERT_EQ(b.runs.size(), 3u);
    const bool forward = b.direction == "forward";
    EXPECT_EQ(b.runs.front().Cv, forward ? 0.5 : 6.0);
    EXPECT_EQ(b.runs.back().Cv, forward ? 6.0 : 0.5);
    for (const LoopRun& r : b.runs) {
      EXPECT_TRUE(std::isfinite(r.Vavg) && r.Vavg >= 0) << r.run_id;
      EXPECT_TRUE(std::isfinite(r.G)) << r.run_id;
    }
  }
  const auto loops = hysteresis_loop_figure(branches, "tiny-hysteresis");
  ASSERT_TRUE(loops);
  EXPECT_EQ(loops->series.size(), 4u);
  EXPECT_EQ(loops->series[0].title, "R/d = 4, forward");
  EXPECT_EQ(loops->series[0].rows[0][1], branches[0].runs[0].Vavg);
  EXPECT_NE(loops->gnuplot.find("yerrorlines"), std::string::npos);
  const auto binder = binder_cumulant_figure(branches, "tiny-hysteresis");
  ASSERT_TRUE(binder);
  EXPECT_NE(binder->gnuplot.find("2.0/3"), std::string::npos);
  EXPECT_NE(binder->gnuplot.find("1.0/3"), std::string::npos);
  // The view holds every done run of the study.
  EXPECT_EQ(count("SELECT COUNT(*) AS n FROM hysteresis WHERE study = 'tiny-hysteresis'"), 12u);
  EXPECT_TRUE(read_loop_branches(db(), "tiny-grid").empty());

  const CriticalPointAnalysis analysis = analyse_critical_points(db(), "tiny-hysteresis");
  EXPECT_EQ(analysis.sizes.size(), 2u);
  EXPECT_TRUE(critical_point_figure(analysis, "tiny-hysteresis"));
}

TEST_F(QuickStudyFigures, PerRunProfilesHistogramsMsdAndSnapshots) {
  std::vector<std::string> skipped;
  const std::vector<ChosenRun> runs = choose_runs(db(), "tiny-hysteresis", {}, skipped);
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_TRUE(skipped.empty());
  EXPECT_GE(runs[0].Vavg, runs[1].Vavg);
  EXPECT_GE(runs[1].Vavg, runs[2].Vavg);
  EXPECT_NE(runs[0].label.find("R/d "), std::string::npos) << runs[0].label;

  const auto profiles = radial_profile_figure(db(), "tiny-hysteresis", runs);
  ASSERT_TRUE(profiles);
  ASSERT_EQ(profiles->series.size(), 3u);
  EXPECT_EQ(profiles->series[0].rows.size(), 20u);  // RunControl::profile_bins
  for (const auto& row : profiles->series[0].rows) {
    if (std::isnan(row[5])) continue;  // a bin no agent visited
    EXPECT_GT(row[5], 0.0);
    EXPECT_LE(row[5], 1.0);  // panic factor
  }

  const auto histograms = velocity_histogram_figure(db(), "tiny-hysteresis", runs);
  ASSERT_TRUE(histograms);
  ASSERT_EQ(histograms->series.size(), 6u);  // v_r and v_theta per run
  double integral = 0;
  const auto& vr = histograms->series[0].rows;
  for (const auto& row : vr) integral += row[1] * (vr[1][0] - vr[0][0]);
  EXPECT_GT(integral, 0.8);  // a probability density (a little may fall outside)
  EXPECT_LT(integral, 1.0 + 1e-9);

  const auto msd = msd_figure(db(), "tiny-hysteresis", runs);
  ASSERT_TRUE(msd);
  EXPECT_GT(msd->series[0].rows.size(), 3u);
  EXPECT_NE(msd->gnuplot.find("(x / x0)**2"), std::string::npos) << msd->gnuplot;

  const std::size_t agents =
      count("SELECT N AS n FROM runs WHERE run_id = '" + runs[0].run_id + "'");
  const auto by_vtheta = snapshot_figure(db(), runs[0], SnapshotColour::vtheta);
  ASSERT_TRUE(by_vtheta);
  ASSERT_EQ(by_vtheta->series.size(), 3u);
  EXPECT_EQ(by_vtheta->series[0].rows.size(), agents);
  EXPECT_GT(by_vtheta->series[1].rows.size(), 0u);  // the wall
  EXPECT_GT(by_vtheta->series[2].rows.size(), 0u);  // arrows
  const auto by_panic = snapshot_figure(db(), runs[0], SnapshotColour::panic);
  ASSERT_TRUE(by_panic);
  for (const auto& agent : by_panic->series[0].rows) {
    EXPECT_GT(agent[3], 0.0);
    EXPECT_LE(agent[3], 1.0);
  }
  EXPECT_FALSE(snapshot_figure(db(), {"no-such-run", "x", 0}, SnapshotColour::vtheta));
}

TEST_F(QuickStudyFigures, RequestedRunsByPrefix) {
  std::vector<std::string> skipped;
  const std::vector<ChosenRun> all = choose_runs(db(), "tiny-grid", {}, skipped);
  ASSERT_FALSE(all.empty());
  const std::vector<ChosenRun> one =
      choose_runs(db(), "tiny-grid", {all[0].run_id.substr(0, 10), "feedbeef"}, skipped);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].run_id, all[0].run_id);
  ASSERT_EQ(skipped.size(), 1u);
  EXPECT_NE(skipped[0].find("feedbeef (not a done run of tiny-grid)"), std::string::npos);
  EXPECT_NE(all[0].label.find("beta"), std::string::npos) << "beta varies in the grid";
}

TEST_F(QuickStudyFigures, PhaseMapsOverCvAndBeta) {
  const std::vector<Figure> maps = phase_map_figures(db(), "tiny-grid");
  ASSERT_EQ(maps.size(), 2u);  // only beta varies besides Cv
  EXPECT_EQ(maps[0].name, "phase_map_Cv_beta");
  EXPECT_EQ(maps[1].name, "binder_map_Cv_beta");
  std::size_t points = 0, ringed = 0;
  std::set<std::string> phases;
  for (const DataSeries& s : maps[0].series) {
    if (s.title == "not steady") {  // the ring over points whose run met no steady state
      ringed += s.rows.size();
      continue;
    }
    points += s.rows.size();
    phases.insert(s.title);
  }
  EXPECT_EQ(points, 6u);  // 2 beta x 3 Cv
  EXPECT_EQ(ringed, count("SELECT COUNT(*) AS n FROM phase_map WHERE study = 'tiny-grid' AND "
                          "converged = 0"));
  EXPECT_EQ(maps[1].series[0].rows.size(), 6u);
  const std::size_t labels =
      count("SELECT COUNT(DISTINCT phase) AS n FROM phase_map WHERE study = 'tiny-grid'");
  EXPECT_EQ(phases.size(), labels);
  EXPECT_TRUE(phase_map_figures(db(), "tiny-hysteresis").empty());
}

TEST_F(QuickStudyFigures, ImpulseFinalVAndCriticalFraction) {
  // Which searches ran depends on the physics (a backward search needs a rotating base):
  // the expectations come from the database.
  const auto searches = [](const std::string& direction) {
    return "SELECT COUNT(DISTINCT search) AS n FROM probes WHERE study = 'tiny-impulse' AND "
           "Vavg IS NOT NULL AND direction = '" +
           direction + "'";
  };
  const std::size_t forward = count(searches("forward")), backward = count(searches("backward"));
  ASSERT_GT(forward, 0u);
  const std::vector<Figure> figures = impulse_figures(db(), "tiny-impulse");
  std::vector<std::string> expected = {"impulse_final_V_forward"};
  if (backward > 0) expected.push_back("impulse_final_V_backward");
  expected.push_back("impulse_critical_fraction");
  ASSERT_EQ(figures.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(figures[i].name, expected[i]);
  // One curve per search, its points along f.
  EXPECT_EQ(figures[0].series.size(), forward);
  if (backward > 0) {
    EXPECT_EQ(figures[1].series.size(), backward);
  }
  std::size_t probes = 0;
  for (std::size_t k = 0; k + 1 < figures.size(); ++k)
    for (const DataSeries& s : figures[k].series) {
      probes += s.rows.size();
      for (std::size_t i = 1; i < s.rows.size(); ++i) EXPECT_LE(s.rows[i - 1][0], s.rows[i][0]);
    }
  EXPECT_EQ(probes, count("SELECT COUNT(*) AS n FROM probes WHERE study = 'tiny-impulse' AND "
                          "Vavg IS NOT NULL"));
  const Figure& thresholds = figures.back();
  std::size_t points = 0;
  for (const DataSeries& s : thresholds.series) {
    points += s.rows.size();
    for (const auto& row : s.rows) {
      if (std::isnan(row[1])) continue;  // no transition up to the search's limit
      EXPECT_LE(row[2], row[1]);         // f_low <= f_crit <= f_high
      EXPECT_LE(row[1], row[3]);
    }
  }
  EXPECT_EQ(points,
            count("SELECT COUNT(*) AS n FROM impulse_thresholds WHERE study = 'tiny-impulse'"));
  EXPECT_NE(thresholds.notes.at(0).find("| forward | "), std::string::npos);
  EXPECT_NE(thresholds.gnuplot.find("set yrange [0:*]"), std::string::npos)
      << "the fraction axis fitted to the brackets, not the whole 0 .. 1";
}

}  // namespace
}  // namespace sweep::results
