#include "fast_exp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

TEST(FastExp, MatchesStdExpWithinTwoUlpOverTheKernelRange) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> small(-2.0, 0.0), large(-700.0, 0.0);
  double worst = 0;
  for (int k = 0; k < 200000; ++k) {
    const double x = k % 2 ? small(rng) : large(rng);
    const double exact = std::exp(x);
    const double relative = std::abs(sweep::engine::exp_nonpositive(x) - exact) / exact;
    worst = std::max(worst, relative);
  }
  EXPECT_LT(worst, 2 * 2.2204460492503131e-16);
}

TEST(FastExp, ExactAtZeroAndAccurateAtTheEndOfItsRange) {
  EXPECT_EQ(sweep::engine::exp_nonpositive(0.0), 1.0);
  EXPECT_NEAR(sweep::engine::exp_nonpositive(-700.0) / std::exp(-700.0), 1.0, 1e-15);
}

TEST(FastExp, UnitIntervalPolynomialMatchesStdExpWithinFourUlp) {
  double worst = 0;
  for (int k = 0; k <= 200000; ++k) {
    const double x = -k / 200000.0;
    const double exact = std::exp(x);
    worst = std::max(worst, std::abs(sweep::engine::exp_unit_interval(x) - exact) / exact);
  }
  EXPECT_LT(worst, 4 * 2.2204460492503131e-16);
}

}  // namespace
