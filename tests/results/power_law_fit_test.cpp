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
