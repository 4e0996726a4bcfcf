// Critical points on synthetic loops written into a database: the `critical_points` view
// (the one definition) finds the largest jump of Vavg along a branch if it is significant,
// at the midpoint of its bracket; the figures read the view; and their finite-size scaling
// through analyse_critical_points.

#include "sweep/results/critical_point.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sweep/orchestrator/store/sqlite_connection.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "sweep/results/hysteresis_figures.hpp"
#include "sweep_process.hpp"

namespace sweep::results {
namespace {

struct LoopPoint {
  double Cv = 0;
  double Vavg = 0;
  double Vavg_err = 0;  ///< standard error of Vavg (0: unknown, stored as NULL)
};

// Vavg of a noisy two-state loop: `low` below Cv_jump, `high` above, with a small wiggle.
std::vector<LoopPoint> step_branch(double from, double to, double step, double Cv_jump, double low,
                                   double high) {
  std::vector<LoopPoint> points;
  int k = 0;
  for (double Cv = from; Cv <= to + 1e-9; Cv += step, ++k)
    points.push_back({Cv, (Cv < Cv_jump ? low : high) + 0.01 * std::sin(3.0 * k)});
  return points;
}

// A hysteresis study "loop" of one branch at R/d 4, seed 1, in the sweep's own tables (the
// rows `sweep run` would write), positions in the order given; NaN Vavg stored as NULL.
class SyntheticLoop {
 public:
  SyntheticLoop() : path_(dir_.file("loop.db")) {
    orchestrator::Store store(path_, orchestrator::Store::Access::read_write);
    store.query("SELECT 1");
    orchestrator::SqliteConnection db(path_, SQLITE_OPEN_READWRITE);
    db.execute(
        "INSERT INTO studies (name, kind, study_json, created, updated) VALUES ('loop', "
        "'hysteresis', '{}', 'now', 'now')");
  }

  void add_branch(const std::string& direction, const std::vector<LoopPoint>& points,
                  double R_over_d = 4) {
    orchestrator::SqliteConnection db(path_, SQLITE_OPEN_READWRITE);
    for (std::size_t k = 0; k < points.size(); ++k) {
      const std::string id = direction + std::to_string(R_over_d) + "-" + std::to_string(k);
      orchestrator::SqliteStatement run = db.prepare(
          "INSERT INTO runs (run_id, study, status, start, Cv, R_over_d, seed, config_json, "
          "engine_version, created) VALUES (:id, 'loop', 'done', 'fresh', :Cv, :R_over_d, 1, "
          "'{}', 'e', 'now')");
      run.bind(":id", id).bind(":Cv", points[k].Cv).bind(":R_over_d", R_over_d);
      run.run();
      orchestrator::SqliteStatement member = db.prepare(
          "INSERT INTO study_runs (study, run_id, direction, position) VALUES ('loop', :id, "
          ":direction, :position)");
      member.bind(":id", id).bind(":direction", direction).bind(":position", static_cast<int>(k));
      member.run();
      orchestrator::SqliteStatement result =
          db.prepare("INSERT INTO results (run_id, Vavg, Vavg_err) VALUES (:id, :V, :err)");
      result.bind(":id", id)
          .bind(":V", std::isfinite(points[k].Vavg) ? std::optional(points[k].Vavg) : std::nullopt)
          .bind(":err", points[k].Vavg_err > 0 ? std::optional(points[k].Vavg_err) : std::nullopt);
      result.run();
    }
  }

  std::vector<SizeCriticalPoints> read() const {
    return read_critical_points(ResultsDatabase(path_), "loop");
  }
  std::optional<CriticalPoint> forward() const { return read().at(0).forward; }
  std::optional<CriticalPoint> backward() const { return read().at(0).backward; }
  const std::string& path() const { return path_; }

 private:
  testing::ScratchDir dir_;
  std::string path_;
};

TEST(CriticalPoint, ForwardJumpIsTheMidpointOfTheBracketingPair) {
  // Ordered (V ~ 0.4) up to Cv = 0.42, disordered (V ~ 0.05) from 0.43 on (the engine's
  // sense: order lost as Cv rises).
  SyntheticLoop loop;
  loop.add_branch("forward", step_branch(0.2, 0.6, 0.01, 0.425, 0.4, 0.05));
  const auto point = loop.forward();
  ASSERT_TRUE(point);
  EXPECT_NEAR(point->Cv_before, 0.42, 1e-9);
  EXPECT_NEAR(point->Cv_after, 0.43, 1e-9);
  EXPECT_NEAR(point->Cv, 0.425, 1e-9);
  EXPECT_NEAR(point->width(), 0.01, 1e-9);
  EXPECT_LT(point->jump(), -0.3);  // order is lost
  EXPECT_FALSE(loop.backward());
  // The view's bracket, as `sweep query` shows it.
  const SqlRows rows = ResultsDatabase(loop.path())
                           .query(
                               "SELECT forward_Cv_below, forward_Cv_above, forward_width, "
                               "Cv_crit_mean FROM critical_points");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_NEAR(*rows.number(0, "forward_Cv_below"), 0.42, 1e-9);
  EXPECT_NEAR(*rows.number(0, "forward_Cv_above"), 0.43, 1e-9);
  EXPECT_NEAR(*rows.number(0, "forward_width"), 0.01, 1e-9);
  EXPECT_TRUE(rows.is_null(0, "Cv_crit_mean"));  // no backward point
}

TEST(CriticalPoint, BackwardBranchFollowsItsOwnDirection) {
  // Visited from high to low Cv, order appears between 0.31 and 0.30; stored out of order.
  std::vector<LoopPoint> branch = step_branch(0.2, 0.6, 0.01, 0.305, 0.4, 0.05);
  std::swap(branch.front(), branch.back());
  SyntheticLoop loop;
  loop.add_branch("backward", branch);
  const auto point = loop.backward();
  ASSERT_TRUE(point);
  EXPECT_NEAR(point->Cv_before, 0.31, 1e-9);
  EXPECT_NEAR(point->Cv_after, 0.30, 1e-9);
  EXPECT_NEAR(point->Cv, 0.305, 1e-9);
  EXPECT_GT(point->jump(), 0.3);  // order appears going down in Cv
}

TEST(CriticalPoint, NoTransitionMeansNoPoint) {
  SyntheticLoop flat;
  flat.add_branch("forward", step_branch(0.2, 0.6, 0.05, 10.0, 0.3, 0.3));
  ASSERT_EQ(flat.read().size(), 1u);  // the size is there, without a point
  EXPECT_FALSE(flat.forward());
  SyntheticLoop single;
  single.add_branch("forward", {{0.3, 0.1}});
  EXPECT_FALSE(single.forward());
  // A jump of 0.04 U is none, however precise.
  SyntheticLoop small;
  small.add_branch("forward", {{0.1, 0.30, 0.001}, {0.2, 0.26, 0.001}});
  EXPECT_FALSE(small.forward());
  // Missing Vavg are left out rather than taken as a jump.
  SyntheticLoop gaps;
  gaps.add_branch("forward", {{0.1, 0.4}, {0.2, NAN}, {0.3, 0.4}, {0.4, 0.05}});
  const auto point = gaps.forward();
  ASSERT_TRUE(point);
  EXPECT_NEAR(point->Cv, 0.35, 1e-12);
}

TEST(CriticalPoint, AJumpInsideTheNoiseIsNoTransition) {
  // 0.08 apart with errors of 0.03 each: 1.9 combined standard errors.
  SyntheticLoop noisy;
  noisy.add_branch("forward", {{1.0, 0.24, 0.03}, {1.5, 0.16, 0.03}, {2.0, 0.15, 0.03}});
  EXPECT_FALSE(noisy.forward());
  // The same jump with small errors is one: 5.7 standard errors.
  SyntheticLoop precise;
  precise.add_branch("forward", {{1.0, 0.24, 0.01}, {1.5, 0.16, 0.01}});
  const auto point = precise.forward();
  ASSERT_TRUE(point);
  EXPECT_NEAR(point->significance, 0.08 / std::hypot(0.01, 0.01), 1e-9);
  // Just above and just below 3 standard errors.
  SyntheticLoop above, below;
  above.add_branch("forward", {{1.0, 0.30, 0.0235}, {1.5, 0.20, 0.0235}});  // 3.01
  below.add_branch("forward", {{1.0, 0.30, 0.0237}, {1.5, 0.20, 0.0237}});  // 2.98
  EXPECT_TRUE(above.forward());
  EXPECT_FALSE(below.forward());
}

TEST(CriticalPoint, BothBranchesAndTheMean) {
  SyntheticLoop loop;
  loop.add_branch("forward", step_branch(0.2, 0.6, 0.01, 0.425, 0.4, 0.05));
  std::vector<LoopPoint> down = step_branch(0.2, 0.6, 0.01, 0.305, 0.4, 0.05);
  std::reverse(down.begin(), down.end());
  loop.add_branch("backward", down);
  loop.add_branch("forward", step_branch(0.2, 0.6, 0.01, 0.305, 0.4, 0.05), 8);
  const std::vector<SizeCriticalPoints> sizes = loop.read();
  ASSERT_EQ(sizes.size(), 2u);
  EXPECT_EQ(sizes[0].R_over_d, 4);
  ASSERT_TRUE(sizes[0].mean());
  EXPECT_NEAR(*sizes[0].mean(), 0.365, 1e-9);
  EXPECT_EQ(sizes[1].R_over_d, 8);
  EXPECT_NEAR(sizes[1].forward->Cv, 0.305, 1e-9);
  EXPECT_FALSE(sizes[1].mean());
}

TEST(CriticalPoint, LoopsOfSeveralSizesGiveTheScalingExponent) {
  // Cv_crit,forward = 6 / (R/d), backward = 4 / (R/d), located to 0.001.
  std::vector<SizeCriticalPoints> sizes;
  for (double size : {20.0, 30.0, 40.0, 60.0}) {
    const auto at = [](double Cv) {
      return CriticalPoint{Cv, Cv - 0.0005, Cv + 0.0005, 0.35, 0.04, 20};
    };
    sizes.push_back({size, 1, at(6 / size), at(4 / size)});
  }
  const CriticalPointAnalysis analysis = analyse_critical_points(sizes);
  ASSERT_EQ(analysis.sizes.size(), 4u);
  for (const SizeCriticalPoints& s : analysis.sizes) {
    ASSERT_TRUE(s.forward && s.backward) << s.R_over_d;
    EXPECT_NEAR(s.forward->Cv, 6 / s.R_over_d, 0.0006);
    EXPECT_NEAR(s.backward->Cv, 4 / s.R_over_d, 0.0006);
    EXPECT_NEAR(*s.mean(), 5 / s.R_over_d, 0.0006);
  }
  ASSERT_TRUE(analysis.mean_fit && analysis.forward_fit && analysis.backward_fit);
  EXPECT_NEAR(analysis.mean_fit->exponent, -1.0, 0.01);
  EXPECT_NEAR(analysis.mean_fit->prefactor, 5.0, 0.1);
  EXPECT_NEAR(analysis.forward_fit->exponent, -1.0, 0.01);

  const auto figure = critical_point_figure(analysis, "synthetic");
  ASSERT_TRUE(figure);
  ASSERT_EQ(figure->series.size(), 3u);
  EXPECT_EQ(figure->series[2].rows.size(), 4u);
  EXPECT_NE(figure->gnuplot.find("set logscale xy"), std::string::npos);
  EXPECT_NE(figure->gnuplot.find("exponent (mean): -"), std::string::npos) << figure->gnuplot;

  // Rendered, the exponent and the legend are on the figure.
  const std::string gnuplot = find_gnuplot();
  if (gnuplot.empty()) GTEST_SKIP() << "gnuplot not installed";
  testing::ScratchDir dir;
  const RenderOutcome outcome =
      FigureWriter(dir.file("f"), ImageFormat::svg, gnuplot).write(*figure);
  ASSERT_TRUE(outcome.rendered) << outcome.message;
  const std::string svg = testing::slurp(dir.file("f/critical_points.svg"));
  // Enhanced text: C_{v,crit} is C, then "v,crit" lowered in its own <tspan>.
  for (const char* text :
       {">v,crit</tspan>", "> forward</tspan>", "> backward</tspan>", "> mean</tspan>",
        ">mean</tspan>", ">fit: C</tspan>", "exponent (mean): -", ">R/d<"})
    EXPECT_NE(svg.find(text), std::string::npos) << text;
}

}  // namespace
}  // namespace sweep::results
