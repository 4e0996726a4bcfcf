// Critical points on synthetic loops: the largest jump of Vavg along a branch, midpoint;
// and their finite-size scaling through analyse_critical_points.

#include "sweep/results/critical_point.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sweep/results/hysteresis_figures.hpp"
#include "sweep_process.hpp"

namespace sweep::results {
namespace {

// Vavg of a noisy two-state loop: `low` below Cv_jump, `high` above, with a small wiggle.
std::vector<LoopPoint> step_branch(double from, double to, double step, double Cv_jump, double low,
                                   double high) {
  std::vector<LoopPoint> points;
  int k = 0;
  for (double Cv = from; Cv <= to + 1e-9; Cv += step, ++k)
    points.push_back({Cv, (Cv < Cv_jump ? low : high) + 0.01 * std::sin(3.0 * k)});
  return points;
}

TEST(CriticalPoint, ForwardJumpIsTheMidpointOfTheBracketingPair) {
  // Ordered (V ~ 0.4) up to Cv = 0.42, disordered (V ~ 0.05) from 0.43 on (the engine's
  // sense: order lost as Cv rises).
  const auto point = locate_critical_point(step_branch(0.2, 0.6, 0.01, 0.425, 0.4, 0.05), true);
  ASSERT_TRUE(point);
  EXPECT_NEAR(point->Cv_before, 0.42, 1e-9);
  EXPECT_NEAR(point->Cv_after, 0.43, 1e-9);
  EXPECT_NEAR(point->Cv, 0.425, 1e-9);
  EXPECT_LT(point->jump(), -0.3);  // order is lost
}

TEST(CriticalPoint, BackwardBranchFollowsItsOwnDirection) {
  // Visited from high to low Cv, order appears between 0.31 and 0.30; given out of order.
  std::vector<LoopPoint> branch = step_branch(0.2, 0.6, 0.01, 0.305, 0.4, 0.05);
  std::swap(branch.front(), branch.back());
  const auto point = locate_critical_point(branch, false);
  ASSERT_TRUE(point);
  EXPECT_NEAR(point->Cv_before, 0.31, 1e-9);
  EXPECT_NEAR(point->Cv_after, 0.30, 1e-9);
  EXPECT_NEAR(point->Cv, 0.305, 1e-9);
  EXPECT_GT(point->jump(), 0.3);  // order appears going down in Cv
}

TEST(CriticalPoint, NoTransitionMeansNoPoint) {
  EXPECT_FALSE(locate_critical_point(step_branch(0.2, 0.6, 0.05, 10.0, 0.3, 0.3), true));
  EXPECT_FALSE(locate_critical_point({{0.3, 0.1}}, true));
  EXPECT_FALSE(locate_critical_point({}, true));
  // Non-finite points are ignored rather than taken as a jump.
  const auto point = locate_critical_point({{0.1, 0.4}, {0.2, NAN}, {0.3, 0.4}, {0.4, 0.05}}, true);
  ASSERT_TRUE(point);
  EXPECT_NEAR(point->Cv, 0.35, 1e-12);
}

TEST(CriticalPoint, AJumpInsideTheNoiseIsNoTransition) {
  // 0.08 apart with errors of 0.03 each: 1.9 combined standard errors.
  const std::vector<LoopPoint> noisy = {{1.0, 0.24, 0.03}, {1.5, 0.16, 0.03}, {2.0, 0.15, 0.03}};
  EXPECT_FALSE(locate_critical_point(noisy, true));
  const auto lenient = locate_critical_point(noisy, true, {0.05, 1.5});
  ASSERT_TRUE(lenient);
  EXPECT_NEAR(lenient->significance, 0.08 / std::hypot(0.03, 0.03), 1e-9);
  // The same jump with small errors is one.
  EXPECT_TRUE(locate_critical_point({{1.0, 0.24, 0.01}, {1.5, 0.16, 0.01}}, true));
}

TEST(CriticalPoint, LoopsOfSeveralSizesGiveTheScalingExponent) {
  // Cv_crit,forward = 6 / (R/d), backward = 4 / (R/d): a loop per size on a fine Cv grid.
  std::vector<LoopBranch> branches;
  for (double size : {20.0, 30.0, 40.0, 60.0}) {
    LoopBranch forward{size, 1, "forward", {}}, backward{size, 1, "backward", {}};
    for (int i = 0; i <= 500; ++i) {
      const double Cv = 0.001 * i;
      forward.runs.push_back({Cv, Cv < 6 / size ? 0.35 : 0.04, 0.01, 0.6, true, "", ""});
    }
    for (int i = 500; i >= 0; --i) {
      const double Cv = 0.001 * i;
      backward.runs.push_back({Cv, Cv < 4 / size ? 0.35 : 0.04, 0.01, 0.6, true, "", ""});
    }
    branches.push_back(forward);
    branches.push_back(backward);
  }
  const CriticalPointAnalysis analysis = analyse_critical_points(branches);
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
  for (const char* text : {"Cv_crit forward", "Cv_crit backward", "Cv_crit mean",
                           "fit: Cv_crit,mean = ", "exponent (mean): -", ">R/d<"})
    EXPECT_NE(svg.find(text), std::string::npos) << text;
}

}  // namespace
}  // namespace sweep::results
