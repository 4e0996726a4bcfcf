// Slurry figures over seeds, on synthetic studies of 3 seeds with known results
// (synthetic_slurry_db.hpp): the regime map draws each point's majority with k/n and rings
// the points whose seeds disagree; velocity_vs_depth, dam_froude and nfs_Cv_* draw the mean
// over the seeds with its spread.

#include <gtest/gtest.h>

#include <set>

#include "sweep/results/slurry_figures.hpp"
#include "sweep/results/study_plot.hpp"
#include "sweep_process.hpp"
#include "synthetic_slurry_db.hpp"

namespace sweep::results {
namespace {

using testing::ScratchDir;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class SlurrySeeds : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir;
    testing::write_synthetic_slurry_db(path());
    db_ = new ResultsDatabase(path());
  }
  static void TearDownTestSuite() {
    delete db_;
    delete dir_;
  }
  static std::string path() { return dir_->file("seeds.db"); }
  static const ResultsDatabase& db() { return *db_; }
  static ScratchDir* dir_;
  static ResultsDatabase* db_;
};
ScratchDir* SlurrySeeds::dir_ = nullptr;
ResultsDatabase* SlurrySeeds::db_ = nullptr;

const DataSeries* series_titled(const Figure& figure, const std::string& title) {
  for (const DataSeries& s : figure.series)
    if (s.title == title) return &s;
  return nullptr;
}

TEST_F(SlurrySeeds, RegimeMapDrawsTheMajorityWithKOfN) {
  const auto map = drum_regime_map_figure(db(), "seeds-drum");
  ASSERT_TRUE(map);
  // Each point once, under its majority: no centrifuging majority (1 seed of 3 at one point).
  std::set<std::pair<double, double>> points;
  for (const char* regime : {"slipping", "rolling", "cataracting"}) {
    const DataSeries* s = series_titled(*map, regime);
    ASSERT_TRUE(s) << regime;
    for (const auto& row : s->rows) EXPECT_TRUE(points.insert({row[0], row[1]}).second);
  }
  EXPECT_FALSE(series_titled(*map, "centrifuging"));
  EXPECT_EQ(points.size(), 4u);
  // Columns Cv, Fr, means of wall_follow, airborne, coverage, majority, runs.
  const DataSeries& cataracting = *series_titled(*map, "cataracting");
  ASSERT_EQ(cataracting.rows.size(), 2u);
  EXPECT_EQ(cataracting.rows[0][5], 3);  // Cv 0.02, Fr 3: all three
  EXPECT_EQ(cataracting.rows[1][5], 2);  // Cv 20, Fr 3: 2 of 3
  EXPECT_EQ(cataracting.rows[1][6], 3);
  EXPECT_NEAR(cataracting.rows[1][2], 0.7, 1e-12);  // wall_follow 0.8, 0.7, 0.6
  const DataSeries* split = series_titled(*map, "seeds disagree");
  ASSERT_TRUE(split);
  ASSERT_EQ(split->rows.size(), 1u);
  EXPECT_EQ(split->rows[0], (std::vector<double>{20, 3, 2, 3}));
  EXPECT_TRUE(contains(map->gnuplot, "sprintf('cataracting %d/%d', $6, $7)")) << map->gnuplot;
  EXPECT_TRUE(contains(map->gnuplot, "title 'seeds disagree'"));
  // The regime fewer seeds gave is still on the map: a dot, "centrifuging 1/3" below it, and
  // a key entry (no point's majority gave it).
  const DataSeries* fewer = series_titled(*map, "centrifuging (fewer seeds)");
  ASSERT_TRUE(fewer);
  ASSERT_EQ(fewer->rows.size(), 1u);
  EXPECT_EQ(fewer->rows[0], (std::vector<double>{20, 3, 1, 3}));
  EXPECT_TRUE(contains(map->gnuplot, "sprintf('centrifuging %d/%d', $3, $4)")) << map->gnuplot;
  EXPECT_TRUE(contains(map->gnuplot, "title 'centrifuging'")) << map->gnuplot;
  EXPECT_FALSE(series_titled(*map, "cataracting (fewer seeds)")) << "no point's minority";
}

// Default choice: a point per majority regime (slipping, rolling, cataracting); each curve
// the mean of its 3 seeds, bin by bin, with the spread.
TEST_F(SlurrySeeds, VelocityDepthIsTheMeanOverTheSeeds) {
  std::vector<std::string> skipped;
  const std::vector<ChosenRun> runs = choose_slurry_runs(db(), "seeds-drum", {}, skipped);
  ASSERT_EQ(runs.size(), 3u);
  const auto profile = depth_profile_figure(db(), "seeds-drum", runs);
  ASSERT_TRUE(profile);
  ASSERT_EQ(profile->series.size(), 3u);
  const std::string& slipping = profile->series[0].title;
  EXPECT_EQ(slipping.rfind("Cv 20 Pa s, Fr 0.1 (", 0), 0u) << slipping;
  // Wall spacing, friction and restitution are the same in all runs: not named.
  EXPECT_TRUE(contains(slipping, " rpm), slipping, mean ± sd of 3 seeds")) << slipping;
  const DataSeries& s = profile->series[1];  // rolling: Cv 0.02, Fr 0.1
  EXPECT_TRUE(contains(s.title, "rolling, mean ± sd of 3 seeds")) << s.title;
  // V/V_s, y/delta, V, depth, V/V_s sd, V sd, seeds; all 4 bins (bin 3 from 2 seeds).
  ASSERT_EQ(s.rows.size(), 4u);
  EXPECT_NEAR(s.rows[0][2], 0.2, 1e-12);  // 0.1, 0.2, 0.3
  EXPECT_NEAR(s.rows[0][5], 0.1, 1e-12);
  EXPECT_NEAR(s.rows[0][0], 1.0, 1e-12);  // over the mean V_s 0.2
  EXPECT_NEAR(s.rows[0][4], 0.5, 1e-12);
  EXPECT_NEAR(s.rows[0][1], 0.2, 1e-12);  // 5 mm over delta 25 mm
  EXPECT_EQ(s.rows[0][6], 3);
  EXPECT_NEAR(s.rows[3][2], -0.075, 1e-12);  // seeds 1, 2: -0.05, -0.1
  EXPECT_NEAR(s.rows[3][5], std::sqrt(2 * 0.025 * 0.025), 1e-12);
  EXPECT_EQ(s.rows[3][6], 2);
  EXPECT_TRUE(contains(profile->gnuplot, "using 1:2:5 with xerrorlines"));
  EXPECT_TRUE(contains(profile->gnuplot, "using 3:4:6 with xerrorlines"));
  EXPECT_TRUE(contains(profile->sql, "json_remove"));
  bool noted = false;
  for (const std::string& note : profile->notes)
    noted = noted || contains(note, "V_s = 0.2 ± 0.1 m/s, delta = 0.025 ± ");
  EXPECT_TRUE(noted);

  // Two seeds of one point asked for: one curve. The minority's point shows its majority.
  const SqlRows point = db().query(
      "SELECT run_id FROM drum_regimes WHERE study = 'seeds-drum' AND Cv = 20 AND Fr = 3 "
      "ORDER BY seed");
  ASSERT_EQ(point.size(), 3u);
  const std::vector<ChosenRun> asked = choose_slurry_runs(
      db(), "seeds-drum", {point.text(0, "run_id"), point.text(2, "run_id")}, skipped);
  const auto one = depth_profile_figure(db(), "seeds-drum", asked);
  ASSERT_TRUE(one);
  ASSERT_EQ(one->series.size(), 1u);
  EXPECT_TRUE(contains(one->series[0].title, "cataracting 2/3, mean ± sd of 3 seeds"))
      << one->series[0].title;
}

// Grid points that differ in a setting besides Cv and Fr: each curve's title names it.
TEST_F(SlurrySeeds, VelocityDepthNamesTheSettingsTheStudyVaries) {
  std::vector<std::string> skipped;
  const SqlRows rows =
      db().query("SELECT run_id FROM study_runs WHERE study = 'seeds-friction' ORDER BY run_id");
  ASSERT_EQ(rows.size(), 4u);
  std::vector<std::string> ids;
  for (std::size_t i = 0; i < rows.size(); ++i) ids.push_back(rows.text(i, "run_id"));
  const auto profile = depth_profile_figure(
      db(), "seeds-friction", choose_slurry_runs(db(), "seeds-friction", ids, skipped));
  ASSERT_TRUE(profile);
  ASSERT_EQ(profile->series.size(), 2u);  // one curve per friction, over its 2 seeds
  std::set<std::string> titles;
  for (const DataSeries& s : profile->series) {
    EXPECT_FALSE(contains(s.title, "walls")) << s.title;  // the same in every run
    EXPECT_FALSE(contains(s.title, ", e ")) << s.title;
    titles.insert(s.title.substr(0, s.title.find(", rolling")));
  }
  EXPECT_EQ(titles.size(), 2u);
  EXPECT_TRUE(contains(profile->series[0].title + profile->series[1].title, "rpm), μ 0, rolling"));
  EXPECT_TRUE(
      contains(profile->series[0].title + profile->series[1].title, "rpm), μ 0.5, rolling"));
}

TEST_F(SlurrySeeds, DamFroudeIsTheMeanOverTheSeeds) {
  const auto froude = dam_froude_figure(db(), "seeds-dam");
  ASSERT_TRUE(froude);
  ASSERT_EQ(froude->series.size(), 3u);  // two Cv and the dead zones
  EXPECT_EQ(froude->series[0].title, "Cv = 0.05 Pa s, mean ± sd of 3 seeds");
  // H/h, Fr, Fr sd, seeds, h_in, u_in: one row per H/h, not per seed.
  ASSERT_EQ(froude->series[0].rows.size(), 2u);
  EXPECT_EQ(froude->series[0].rows[0][0], 0.75);
  EXPECT_NEAR(froude->series[0].rows[0][1], 1.2, 1e-12);
  EXPECT_NEAR(froude->series[0].rows[0][2], 0.1, 1e-12);
  EXPECT_EQ(froude->series[0].rows[0][3], 3);
  const DataSeries& dead = froude->series[2];
  EXPECT_EQ(dead.title, "dead zone");
  ASSERT_EQ(dead.rows.size(), 2u);  // H/h 2.5 at each Cv, 1 seed of 3
  EXPECT_EQ(dead.rows[0][0], 2.5);
  EXPECT_EQ(dead.rows[0][2], 1);
  EXPECT_EQ(dead.rows[0][3], 3);
  EXPECT_TRUE(contains(froude->gnuplot, "using 1:2:3 with yerrorlines"));
  EXPECT_TRUE(contains(froude->gnuplot, "sprintf('%d/%d', $3, $4)"));
}

TEST_F(SlurrySeeds, FreeSurfaceIsTheMeanOverTheSeeds) {
  const std::vector<Figure> nfs = free_surface_figures(db(), "seeds-dam");
  ASSERT_EQ(nfs.size(), 2u);
  ASSERT_EQ(nfs[0].series.size(), 2u);  // one curve per H/h, not per seed
  EXPECT_EQ(nfs[0].series[0].title, "H/h = 0.75, mean ± sd of 3 seeds");
  const auto& rows = nfs[0].series[0].rows;
  ASSERT_EQ(rows.size(), 5u);
  // L*, NFS, its sd, seeds, x, height, speed, local Froude; bin 2: 1.2, 1.4, 1.6.
  EXPECT_EQ(rows[2][0], 0.5);
  EXPECT_NEAR(rows[2][1], 1.4, 1e-12);
  EXPECT_NEAR(rows[2][2], 0.2, 1e-12);
  EXPECT_EQ(rows[2][3], 3);
  EXPECT_NEAR(rows[2][5], 0.028, 1e-12);
  EXPECT_TRUE(contains(nfs[0].gnuplot, "using 1:($2 - $3):($2 + $3) with filledcurves"));
}

TEST_F(SlurrySeeds, SweepPlotLabelsTheSeeds) {
  ScratchDir out;
  for (const char* study : {"seeds-drum", "seeds-dam"}) {
    const testing::Finished f =
        testing::run_sweep(out, {"plot", study, "--db", path(), "--out", out.file("figures")});
    ASSERT_TRUE(f.code == 0 || (f.code == 1 && find_gnuplot().empty())) << f.out << f.err;
  }
  const std::string drum = out.file("figures/seeds-drum/");
  EXPECT_TRUE(contains(testing::slurp(drum + "velocity_vs_depth.dat"),
                       "# V_over_Vs y_over_delta velocity_m_s depth_m V_over_Vs_sd"));
  if (find_gnuplot().empty()) return;
  EXPECT_TRUE(contains(testing::slurp(drum + "drum_regimes.svg"), "cataracting 2/3"));
  EXPECT_TRUE(contains(testing::slurp(drum + "velocity_vs_depth.svg"), "mean ± sd of 3 seeds"));
  const std::string dam = out.file("figures/seeds-dam/");
  EXPECT_TRUE(contains(testing::slurp(dam + "dam_froude.svg"), "1/3"));
  EXPECT_TRUE(contains(testing::slurp(dam + "nfs_Cv_0.05.svg"), "H/h = 0.75, mean ± sd of 3"));
}

}  // namespace
}  // namespace sweep::results
