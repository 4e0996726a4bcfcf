// The weighted straight line against hand computations.

#include "sweep/results/line_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sweep::results {
namespace {

TEST(LineFit, RecoversAnExactLine) {
  const auto fit = fit_line_weighted({1, 2, 3, 5}, {1, 3, 5, 9}, {0.1, 0.2, 0.1, 0.3});
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->slope, 2, 1e-12);
  EXPECT_NEAR(fit->intercept, -1, 1e-12);
  EXPECT_NEAR(fit->chi_squared, 0, 1e-20);
  EXPECT_EQ(fit->points, 4u);
  EXPECT_EQ(fit->dof, 2u);
  EXPECT_NEAR(fit->p_value, 1, 1e-12);
}

// y = 1, 2, 2 at x = 0, 1, 2, errors 1: S = 3, Sx = 3, Sy = 5, mean x 1, Sxx = 2, Sxy = 1,
// so b = 1/2, a = 5/3 - 1/2 = 7/6, SE(b) = 1/sqrt(2), SE(a) = sqrt(1/3 + 1/2); residuals
// -1/6, 1/3, -1/6: chi^2 = 1/6 for 1 degree of freedom, p = erfc(sqrt(1/12)).
TEST(LineFit, HandComputedWeightedFit) {
  const auto fit = fit_line_weighted({0, 1, 2}, {1, 2, 2}, {1, 1, 1});
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->slope, 0.5, 1e-14);
  EXPECT_NEAR(fit->intercept, 7.0 / 6, 1e-14);
  EXPECT_NEAR(fit->slope_error, 1 / std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(fit->intercept_error, std::sqrt(1.0 / 3 + 1.0 / 2), 1e-14);
  EXPECT_NEAR(fit->chi_squared, 1.0 / 6, 1e-14);
  EXPECT_EQ(fit->dof, 1u);
  EXPECT_NEAR(fit->p_value, std::erfc(std::sqrt(1.0 / 12)), 1e-10);
  EXPECT_NE(describe_line(*fit, "Pa s", "kg").find("slope 0.5 +- 0.71 Pa s per kg"),
            std::string::npos)
      << describe_line(*fit, "Pa s", "kg");
}

TEST(LineFit, WeightsFollowTheErrors) {
  // The middle point ten times more certain pulls the line through itself.
  const auto fit = fit_line_weighted({0, 1, 2}, {0, 2, 0}, {1, 0.1, 1});
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->slope, 0, 1e-14);
  EXPECT_NEAR(fit->intercept, 200.0 / 102, 1e-12);  // Sy / S = 200 / 102
  EXPECT_LT(fit->p_value, 0.05);
  EXPECT_NE(describe_line(*fit, "Pa s", "kg").find("a line does not fit within the errors"),
            std::string::npos);
}

TEST(LineFit, RefusesWhatItCannotFit) {
  EXPECT_FALSE(fit_line_weighted({1, 1, 1}, {1, 2, 3}, {1, 1, 1})) << "one x: no slope";
  EXPECT_FALSE(fit_line_weighted({1, 2}, {1, 2}, {1, 0})) << "a zero error";
  EXPECT_FALSE(fit_line_weighted({1, NAN}, {1, 2}, {1, 1})) << "one usable point";
  const auto two = fit_line_weighted({1, 2}, {1, 3}, {1, 1});
  ASSERT_TRUE(two);
  EXPECT_EQ(two->dof, 0u);
  EXPECT_TRUE(std::isnan(two->p_value));
  EXPECT_NE(describe_line(*two, "Pa s", "kg").find("two points: no chi^2 test"), std::string::npos);
}

}  // namespace
}  // namespace sweep::results
