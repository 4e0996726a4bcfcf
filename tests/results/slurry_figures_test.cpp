// Slurry figures on a database made by real tiny slurry studies (`sweep run` on
// tests/results/tiny-drum.json and tiny-dam.json): each figure draws the rows the study
// wrote, and `sweep plot` renders them with their labels.

#include "sweep/results/slurry_figures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "quick_study_db.hpp"
#include "sweep/results/study_plot.hpp"

namespace sweep::results {
namespace {

class SlurryFigures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    db_ = std::make_unique<ResultsDatabase>(testing::quick_study_db());
  }
  static void TearDownTestSuite() { db_.reset(); }
  static const ResultsDatabase& db() { return *db_; }

 private:
  static inline std::unique_ptr<ResultsDatabase> db_;
};

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST_F(SlurryFigures, StudiesKnowTheirScenario) {
  EXPECT_EQ(study_scenario(db(), "tiny-drum"), orchestrator::ScenarioKind::drum);
  EXPECT_EQ(study_scenario(db(), "tiny-dam"), orchestrator::ScenarioKind::incline_dam);
  EXPECT_EQ(study_scenario(db(), "tiny-grid"), orchestrator::ScenarioKind::crowd);
}

TEST_F(SlurryFigures, RegimeMapHoldsEveryDrumRunOnce) {
  const auto map = drum_regime_map_figure(db(), "tiny-drum");
  ASSERT_TRUE(map);
  std::set<std::pair<double, double>> points;
  const std::set<std::string> regimes = {"slipping", "rolling", "cataracting", "centrifuging"};
  for (const DataSeries& s : map->series) {
    EXPECT_TRUE(regimes.count(s.title)) << s.title;
    for (const auto& row : s.rows) points.insert({row[0], row[1]});
  }
  // 2 Cv x 2 Fr, each in exactly one regime's series.
  EXPECT_EQ(points,
            (std::set<std::pair<double, double>>{{0.02, 0.1}, {0.02, 3}, {20, 0.1}, {20, 3}}));
  EXPECT_TRUE(contains(map->gnuplot, "with labels"));
  EXPECT_FALSE(drum_regime_map_figure(db(), "tiny-dam"));
}

// delta over the seeds against Cv: one curve per drum speed (and wall spacing, friction),
// each point a row of drum_depth_summary; no thesis line off Liao's drum.
TEST_F(SlurryFigures, DeltaOverTheSeedsHasOneCurvePerDrum) {
  const auto figure = drum_delta_figure(db(), "tiny-drum");
  ASSERT_TRUE(figure);
  ASSERT_EQ(figure->series.size(), 2u);  // Fr 0.1 and 3, touching walls, frictionless
  std::size_t points = 0;
  for (const DataSeries& s : figure->series) {
    EXPECT_TRUE(contains(s.title, "walls 5 mm, mu 0")) << s.title;
    for (const auto& row : s.rows) {
      EXPECT_EQ(row[3], 1.0);  // one seed each
      EXPECT_EQ(row[2], 0.0);  // so no spread
      ++points;
    }
  }
  EXPECT_EQ(points, 4u);
  EXPECT_TRUE(contains(figure->gnuplot, "yerrorlines"));
  EXPECT_FALSE(contains(figure->gnuplot, "27 with lines"));
  EXPECT_FALSE(drum_delta_figure(db(), "tiny-dam"));
}

TEST_F(SlurryFigures, VelocityDepthProfilesScaleByTheirSurfaceVelocity) {
  std::vector<std::string> skipped;
  const std::vector<ChosenRun> runs = choose_slurry_runs(db(), "tiny-drum", {}, skipped);
  ASSERT_FALSE(runs.empty());
  EXPECT_TRUE(contains(runs[0].label, "Cv ")) << runs[0].label;
  const auto profile = depth_profile_figure(db(), "tiny-drum", runs);
  ASSERT_TRUE(profile);
  ASSERT_EQ(profile->series.size(), runs.size());
  const DataSeries& first = profile->series[0];
  ASSERT_FALSE(first.rows.empty());
  // Columns V/V_s, y/delta, V, depth: the ratio is the raw velocity over the first's.
  const SqlRows stored = db().query(
      "SELECT V_s, fluidized_depth FROM slurry_results WHERE run_id = ?1", {runs[0].run_id});
  const double Vs = stored.number_or_nan(0, "V_s");
  for (const auto& row : first.rows) {
    if (std::isfinite(row[0])) {
      EXPECT_NEAR(row[0] * Vs, row[2], 1e-12);
    }
    EXPECT_GE(row[3], 0);
  }
  const std::vector<ChosenRun> one =
      choose_slurry_runs(db(), "tiny-drum", {runs[0].run_id.substr(0, 8), "zzz"}, skipped);
  EXPECT_EQ(one.size(), 1u);
  EXPECT_EQ(skipped.size(), 1u);
}

TEST_F(SlurryFigures, DamFroudeAndFreeSurfacesPerCv) {
  const auto froude = dam_froude_figure(db(), "tiny-dam");
  ASSERT_TRUE(froude);
  ASSERT_GE(froude->series.size(), 2u);
  EXPECT_EQ(froude->series[0].title, "Cv = 0.05 Pa s");
  EXPECT_EQ(froude->series[1].title, "Cv = 0.2 Pa s");
  ASSERT_EQ(froude->series[0].rows.size(), 2u);  // H/h 0.75, 2.5
  EXPECT_EQ(froude->series[0].rows[0][0], 0.75);
  EXPECT_EQ(froude->series[0].rows[1][0], 2.5);
  for (const auto& row : froude->series[0].rows) EXPECT_GT(row[1], 0) << "a flow reached the gauge";

  const std::vector<Figure> nfs = free_surface_figures(db(), "tiny-dam");
  ASSERT_EQ(nfs.size(), 2u);
  EXPECT_EQ(nfs[0].name, "nfs_Cv_0.05");
  EXPECT_EQ(nfs[1].name, "nfs_Cv_0.2");
  ASSERT_EQ(nfs[0].series.size(), 2u);
  EXPECT_EQ(nfs[0].series[0].title, "H/h = 0.75");
  EXPECT_EQ(nfs[0].series[0].rows.size(), 20u);  // surface_bins
  EXPECT_TRUE(free_surface_figures(db(), "tiny-drum").empty());
}

TEST_F(SlurryFigures, SnapshotsDrawGrainsAndWalls) {
  std::vector<std::string> skipped;
  for (const char* study : {"tiny-drum", "tiny-dam"}) {
    const std::vector<ChosenRun> runs = choose_slurry_runs(db(), study, {}, skipped);
    ASSERT_FALSE(runs.empty()) << study;
    const auto snapshot = snapshot_figure(db(), runs[0], SnapshotColour::speed);
    ASSERT_TRUE(snapshot) << study;
    ASSERT_EQ(snapshot->series.size(), 3u);
    EXPECT_FALSE(snapshot->series[0].rows.empty()) << "grains";
    EXPECT_FALSE(snapshot->series[1].rows.empty()) << "walls in the frame";
    EXPECT_TRUE(contains(snapshot->gnuplot, "|v| [m/s]"));
  }
}

TEST_F(SlurryFigures, SweepPlotWritesTheSlurryFiguresAndReadme) {
  testing::ScratchDir dir;
  for (const char* study : {"tiny-drum", "tiny-dam"}) {
    const testing::Finished f = testing::run_sweep(
        dir, {"plot", study, "--db", testing::quick_study_db(), "--out", dir.file("figures")});
    ASSERT_TRUE(f.code == 0 || (f.code == 1 && find_gnuplot().empty())) << f.out << f.err;
  }
  const std::string drum = dir.file("figures/tiny-drum/");
  const std::string readme = testing::slurp(drum + "README.md");
  EXPECT_TRUE(contains(readme, "FROM drum_regimes"));
  EXPECT_TRUE(contains(readme, "first run of each regime"));
  EXPECT_TRUE(std::filesystem::exists(drum + "drum_regimes.gp"));
  EXPECT_TRUE(std::filesystem::exists(drum + "velocity_vs_depth.dat"));
  const std::string dam = testing::slurp(dir.file("figures/tiny-dam/README.md"));
  EXPECT_TRUE(contains(dam, "FROM dam_froude"));
  EXPECT_TRUE(contains(dam, "nfs_Cv_0.2"));
  if (find_gnuplot().empty()) return;
  // Typeset: C_v with a subscript, omega^2 with a superscript (enhanced text's <tspan>s).
  const std::string svg = testing::slurp(drum + "drum_regimes.svg");
  EXPECT_TRUE(contains(svg, ">C</tspan>")) << "C_v";
  EXPECT_TRUE(contains(svg, ">Fr = ω</tspan>")) << "Fr = ω^2 R / g";
  EXPECT_TRUE(contains(testing::slurp(dir.file("figures/tiny-dam/dam_froude.svg")), "H / h"));
}

}  // namespace
}  // namespace sweep::results
