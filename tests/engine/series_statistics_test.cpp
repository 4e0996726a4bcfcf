// Autocorrelation times, correlated errors and the time a run changes state, on synthetic
// series with known answers (docs/model.md "Observables").

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "sweep/engine/observables.hpp"

namespace {

using namespace sweep::engine;

// x_{i+1} = phi x_i + e_i, e_i ~ N(0, 1): rho(t) = phi^t, tau_int = (1 + phi) / (2 (1 - phi)),
// var(x) = 1 / (1 - phi^2).
std::vector<double> ar1(double phi, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> x(n);
  double v = normal(rng) / std::sqrt(1 - phi * phi);  // start in the stationary state
  for (double& xi : x) {
    xi = v;
    v = phi * v + normal(rng);
  }
  return x;
}

double exact_tau(double phi) {
  return (1 + phi) / (2 * (1 - phi));
}

TEST(Autocorrelation, Ar1TauMatchesTheAnalyticValue) {
  for (double phi : {0.5, 0.9}) {
    const std::vector<double> x = ar1(phi, 400000, 7);
    const Autocorrelation a = integrated_autocorrelation(x);
    EXPECT_TRUE(a.window_found);
    // Statistical error of the windowed estimate: tau sqrt(2 (2M + 1) / n), 2% at phi 0.9.
    EXPECT_NEAR(a.tau, exact_tau(phi), 0.06 * exact_tau(phi)) << "phi " << phi;
    EXPECT_GE(static_cast<double>(a.window), 5 * a.tau);
  }
}

TEST(Autocorrelation, IndependentSamplesHaveTauOneHalf) {
  const Autocorrelation a = integrated_autocorrelation(ar1(0.0, 100000, 3));
  EXPECT_NEAR(a.tau, 0.5, 0.03);
  EXPECT_NEAR(integrated_autocorrelation(std::vector<double>(50, 0.3)).tau, 0.5, 0);
}

TEST(Autocorrelation, ShortSeriesOfASlowProcessHasNoWindow) {
  // 100 samples of a process with tau ~ 100: no M <= 50 reaches 5 tau.
  const Autocorrelation a = integrated_autocorrelation(ar1(0.99, 100, 5));
  EXPECT_FALSE(a.window_found);
  EXPECT_EQ(a.window, 50u);
}

TEST(CorrelatedMean, Ar1ErrorIsSigmaTimesRootOfTwoTauOverN) {
  const double phi = 0.9;
  const std::size_t n = 400000;
  const CorrelatedMean m = correlated_mean(ar1(phi, n, 11));
  const double expected = std::sqrt(2 * exact_tau(phi) / (1 - phi * phi) / static_cast<double>(n));
  EXPECT_NEAR(m.error, expected, 0.06 * expected);
  EXPECT_NEAR(m.mean, 0.0, 4 * expected);
}

TEST(CorrelatedMean, ErrorMatchesTheScatterOfReplicas) {
  // 400 replicas of 2000 samples at phi = 0.8: the estimated error against the replicas'
  // standard deviation of the mean.
  const double phi = 0.8;
  double sum = 0, sum2 = 0, estimated = 0;
  const int replicas = 400;
  for (int r = 0; r < replicas; ++r) {
    const CorrelatedMean m = correlated_mean(ar1(phi, 2000, 100 + r));
    sum += m.mean;
    sum2 += m.mean * m.mean;
    estimated += m.error / replicas;
  }
  const double mean = sum / replicas;
  const double spread = std::sqrt((sum2 / replicas - mean * mean) * replicas / (replicas - 1));
  EXPECT_NEAR(estimated, spread, 0.12 * spread);
}

TEST(BinderWithError, ErrorMatchesTheScatterOfReplicas) {
  // V = |(x, y)| of two independent AR(1) components: G about 1/3.
  const double phi = 0.7;
  double sum = 0, sum2 = 0, estimated = 0;
  const int replicas = 300;
  for (int r = 0; r < replicas; ++r) {
    const std::vector<double> x = ar1(phi, 2000, 1000 + 2 * r), y = ar1(phi, 2000, 1001 + 2 * r);
    std::vector<double> V(x.size());
    for (std::size_t i = 0; i < V.size(); ++i) V[i] = std::hypot(x[i], y[i]);
    const BinderWithError g = binder_with_error(V);
    EXPECT_DOUBLE_EQ(g.G, binder_cumulant(V));
    sum += g.G;
    sum2 += g.G * g.G;
    estimated += g.error / replicas;
  }
  const double mean = sum / replicas;
  const double spread = std::sqrt((sum2 / replicas - mean * mean) * replicas / (replicas - 1));
  EXPECT_NEAR(mean, 1.0 / 3.0, 0.02);
  EXPECT_NEAR(estimated, spread, 0.15 * spread);
}

// V = low before t_step, high after, plus small noise; samples every dt from dt.
void stepped_series(double t_step, double low, double high, double dt, double end,
                    std::vector<double>& t, std::vector<double>& V) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> noise(-0.005, 0.005);
  for (double s = dt; s <= end + 1e-9; s += dt) {
    t.push_back(s);
    V.push_back((s < t_step ? low : high) + noise(rng));
  }
}

TEST(StateChange, OrderingRunCrossesHalfwayAtTheStep) {
  std::vector<double> t, V;
  stepped_series(63.25, 0.03, 0.45, 0.5, 300, t, V);
  const std::optional<StateChange> c = state_change(t, V, 0.45, 0.004, 0.05, 3);
  ASSERT_TRUE(c);
  EXPECT_TRUE(c->orders);
  EXPECT_NEAR(c->start_V, 0.03, 0.003);
  EXPECT_NEAR(c->level, 0.24, 0.003);
  // A centred 10 s mean crosses the midpoint of a step at the step (within a sample).
  EXPECT_NEAR(c->time, 63.25, 0.5);
}

TEST(StateChange, DisorderingRunAndRunsWithoutAChange) {
  std::vector<double> t, V;
  stepped_series(120, 0.5, 0.02, 1.0, 400, t, V);
  const std::optional<StateChange> c = state_change(t, V, 0.02, 0.002, 0.05, 3);
  ASSERT_TRUE(c);
  EXPECT_FALSE(c->orders);
  EXPECT_NEAR(c->time, 120, 1.0);
  std::vector<double> t2, V2;
  stepped_series(1e9, 0.03, 0.03, 1.0, 400, t2, V2);
  EXPECT_FALSE(state_change(t2, V2, 0.03, 0.001, 0.05, 3));  // stays disordered
  EXPECT_FALSE(state_change(t, V, 0.46, 0.002, 0.05, 3));    // ends where it started
  EXPECT_FALSE(state_change(t, V, 0.02, 0.2, 0.05, 3));      // change within 3 errors
}

// The window range against a brute-force centred mean: the extremes of the 10 s means of
// the samples inside (start, end] whose whole smoothing window lies in the series.
TEST(WindowRange, IsTheExtremeOfTheCentredMeansInsideTheWindow) {
  std::vector<double> t, V;
  stepped_series(180, 0.04, 0.5, 1.0, 200, t, V);
  std::vector<Sample> series;
  for (std::size_t i = 0; i < t.size(); ++i) series.push_back({t[i], V[i], 0, 0, 0, 0});
  const std::optional<WindowRange> range = window_range(series, 100, 200);
  ASSERT_TRUE(range);
  double lo = 1e9, hi = -1e9, lo_t = 0, hi_t = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] <= 100 || t[i] > 195 + 1e-9) continue;  // t + 5 s must lie in the series
    double sum = 0;
    int n = 0;
    for (std::size_t j = 0; j < t.size(); ++j)
      if (std::abs(t[j] - t[i]) <= 5 + 1e-9) sum += V[j], ++n;
    if (sum / n < lo) lo = sum / n, lo_t = t[i];
    if (sum / n > hi) hi = sum / n, hi_t = t[i];
  }
  EXPECT_NEAR(range->min_V, lo, 1e-12);
  EXPECT_NEAR(range->max_V, hi, 1e-12);
  EXPECT_EQ(range->min_t, lo_t);
  EXPECT_EQ(range->max_t, hi_t);
  EXPECT_GT(range->max_V, 0.45) << "the late order is seen, though the window's mean is low";
  EXPECT_LT(range->min_V, 0.05);
  // The window opens after its start: across the step the lowest mean is the earliest one
  // inside (t = 176), not the one at the start itself.
  const std::optional<WindowRange> tail = window_range(series, 175, 200);
  ASSERT_TRUE(tail);
  EXPECT_EQ(tail->min_t, 176);
  // A window with no smoothed sample in it has no range.
  EXPECT_FALSE(window_range(series, 196, 200));
  EXPECT_FALSE(window_range({}, 0, 10));
}

}  // namespace
