// The least-squares power law in log-log recovers known exponents.

#include "sweep/results/power_law_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sweep::results {
namespace {

TEST(PowerLawFit, RecoversAnExactPowerLaw) {
  std::vector<double> x, y;
  for (double size : {20.0, 29.4, 37.3, 41.1, 53.0, 63.0}) {
    x.push_back(size);
    y.push_back(2.5 * std::pow(size, -1.3));
  }
  const auto fit = fit_power_law(x, y);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->exponent, -1.3, 1e-12);
  EXPECT_NEAR(fit->prefactor, 2.5, 1e-10);
  EXPECT_NEAR(fit->exponent_error, 0.0, 1e-10);
  EXPECT_NEAR(fit->r_squared, 1.0, 1e-12);
  EXPECT_EQ(fit->points, 6u);
  EXPECT_NEAR((*fit)(30.0), 2.5 * std::pow(30.0, -1.3), 1e-12);
}

TEST(PowerLawFit, NoisyPointsGiveTheExponentWithinItsError) {
  // Deterministic +-3 % scatter about Cv_crit = 120 (R/d)^-1.
  const double scatter[] = {1.03, 0.97, 1.02, 0.98, 1.01, 0.99, 1.03, 0.97};
  std::vector<double> x, y;
  for (int i = 0; i < 8; ++i) {
    x.push_back(15.0 + 7.0 * i);
    y.push_back(120.0 / x.back() * scatter[i]);
  }
  const auto fit = fit_power_law(x, y);
  ASSERT_TRUE(fit);
  EXPECT_GT(fit->exponent_error, 0.0);
  EXPECT_NEAR(fit->exponent, -1.0, 3 * fit->exponent_error + 0.02);
  EXPECT_GT(fit->r_squared, 0.95);
}

TEST(PowerLawFit, IgnoresPointsWithoutALogarithmAndNeedsTwoSizes) {
  const auto fit = fit_power_law({0.0, -1.0, 10.0, 20.0, NAN}, {1.0, 1.0, 4.0, 2.0, 1.0});
  ASSERT_TRUE(fit);
  EXPECT_EQ(fit->points, 2u);
  EXPECT_NEAR(fit->exponent, -1.0, 1e-12);
  EXPECT_FALSE(fit_power_law({10.0}, {1.0}));
  EXPECT_FALSE(fit_power_law({10.0, 10.0}, {1.0, 2.0}));  // one size: no slope
  EXPECT_FALSE(fit_power_law({}, {}));
}

}  // namespace
}  // namespace sweep::results

namespace sweep::results {
namespace {

// A hand computation: log x = 0, 1, 2, log y = 0, 1.1, 1.9, each log y +- 0.1. Equal
// weights: slope = sum (lx - 1)(ly - 1) / sum (lx - 1)^2 = 1.9 / 2 = 0.95, intercept
// 1 - 0.95 = 0.05, residuals -0.05, 0.1, -0.05, chi^2 = 0.015 / 0.01 = 1.5 for 1 degree of
// freedom, p = erfc(sqrt(0.75)); SE of the slope 0.1 / sqrt(2).
TEST(WeightedPowerLawFit, MatchesAHandComputation) {
  const std::vector<double> x = {1, std::exp(1.0), std::exp(2.0)};
  const std::vector<double> y = {1, std::exp(1.1), std::exp(1.9)};
  const std::vector<double> err = {0.1 * y[0], 0.1 * y[1], 0.1 * y[2]};
  const auto fit = fit_power_law_weighted(x, y, err);
  ASSERT_TRUE(fit);
  EXPECT_TRUE(fit->weighted);
  EXPECT_NEAR(fit->exponent, 0.95, 1e-12);
  EXPECT_NEAR(fit->prefactor, std::exp(0.05), 1e-12);
  EXPECT_NEAR(fit->exponent_error, 0.1 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(fit->chi_squared, 1.5, 1e-10);
  EXPECT_EQ(fit->dof, 1u);
  EXPECT_NEAR(fit->p_value, std::erfc(std::sqrt(0.75)), 1e-9);
  EXPECT_NE(describe_fit(*fit).find("chi^2 = 1.5 for 1 degree of freedom, p = 0.22"),
            std::string::npos)
      << describe_fit(*fit);
}

TEST(WeightedPowerLawFit, WeightsPullTheLineTowardThePreciseSizes) {
  // The middle point is off the line y = x^-1 by a factor 1.5 but has a large error: the
  // slope stays near -1; with equal errors it would not.
  const std::vector<double> x = {10, 20, 40}, y = {0.1, 0.075, 0.025};
  const auto precise_ends = fit_power_law_weighted(x, y, {0.001, 0.05, 0.00025});
  ASSERT_TRUE(precise_ends);
  EXPECT_NEAR(precise_ends->exponent, -1.0, 0.01);
  EXPECT_GT(precise_ends->p_value, 0.05);
  const auto equal = fit_power_law_weighted(x, y, {0.001, 0.00075, 0.00025});
  ASSERT_TRUE(equal);
  EXPECT_LT(equal->p_value, 1e-6);  // a bad fit says so
  EXPECT_NE(describe_fit(*equal).find("does not fit within the errors"), std::string::npos);
}

TEST(WeightedPowerLawFit, TwoSizesHaveNoChiSquaredTest) {
  const auto fit = fit_power_law_weighted({10, 20}, {1, 0.5}, {0.1, 0.05});
  ASSERT_TRUE(fit);
  EXPECT_EQ(fit->dof, 0u);
  EXPECT_TRUE(std::isnan(fit->p_value));
  EXPECT_NE(describe_fit(*fit).find("fewer than 3 sizes"), std::string::npos);
  // A point without an error cannot be weighted.
  EXPECT_FALSE(fit_power_law_weighted({10, 20, 40}, {1, 0.5, 0.25}, {0.1, 0, 0.02}));
}

TEST(ChiSquaredSurvival, KnownValues) {
  EXPECT_NEAR(chi_squared_survival(3.0, 2), std::exp(-1.5), 1e-12);  // k = 2: exp(-x/2)
  EXPECT_NEAR(chi_squared_survival(3.84146, 1), 0.05, 1e-5);
  EXPECT_NEAR(chi_squared_survival(18.307, 10), 0.05, 1e-4);
  EXPECT_NEAR(chi_squared_survival(0.0, 3), 1.0, 0);
}

}  // namespace
}  // namespace sweep::results
