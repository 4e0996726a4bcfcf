#include "sweep/engine/observables.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using namespace sweep::engine;

TEST(Binder, ConstantSeriesGivesTwoThirds) {
  EXPECT_NEAR(binder_cumulant(std::vector<double>(1000, 0.7)), 2.0 / 3.0, 1e-14);
}

TEST(Binder, ModulusOfA2DGaussianGivesOneThird) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 0.3);
  std::vector<double> V;
  for (int k = 0; k < 200000; ++k) V.push_back(std::hypot(normal(rng), normal(rng)));
  // <V^4> = 2 <V^2>^2 for a 2-D Gaussian; sampling error ~ 0.003 here.
  EXPECT_NEAR(binder_cumulant(V), 1.0 / 3.0, 0.01);
}

TEST(Sample, RigidRotationHasOrderOneAndNoRadialFlow) {
  ParticleState s;
  const double omega = 0.2, U = 0.5;
  for (int k = 0; k < 360; ++k) {
    const double phi = k * M_PI / 180, r = 1 + (k % 5);
    s.r.push_back({r * std::cos(phi), r * std::sin(phi)});
    s.v.push_back({-omega * r * std::sin(phi), omega * r * std::cos(phi)});  // counter-clockwise
  }
  s.n_agents = s.r.size();
  const Sample sample = measure_sample(s, U);
  const double mean_speed = omega * 3.0;  // mean radius 3
  EXPECT_NEAR(sample.vtheta, mean_speed / U, 1e-12);
  EXPECT_NEAR(sample.vr, 0.0, 1e-12);
  EXPECT_NEAR(sample.V, mean_speed / U, 1e-12);
  EXPECT_NEAR(sample.speed, mean_speed / U, 1e-12);
  EXPECT_LT(sample.polarization, 1e-12);  // a vortex has no net velocity
}

TEST(Sample, BulkTranslationIsPolarizedNotOrdered) {
  ParticleState s;
  for (int k = 0; k < 100; ++k) {
    const double phi = 2 * M_PI * k / 100;
    s.r.push_back({std::cos(phi), std::sin(phi)});
    s.v.push_back({0.3, 0.0});
  }
  s.n_agents = s.r.size();
  const Sample sample = measure_sample(s, 1.0);
  EXPECT_NEAR(sample.polarization, 0.3, 1e-12);
  EXPECT_NEAR(sample.V, 0.0, 1e-12);  // <v_r> and <v_theta> cancel around the circle
}

TEST(BlockMean, ErrorOfIndependentSamplesIsSigmaOverRootN) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(2.0, 1.0);
  std::vector<double> x(100000);
  for (double& v : x) v = normal(rng);
  const MeanWithError m = block_mean(x, 20);
  EXPECT_NEAR(m.mean, 2.0, 0.02);
  EXPECT_NEAR(m.error, 1.0 / std::sqrt(100000.0), 0.4 / std::sqrt(100000.0));
}

TEST(BlockMean, ErrorFromTheScatterOfBlockMeansWithNMinusOne) {
  // 4 blocks of 2: block means 0, 1, 0, 1 (grand mean 1/2); their variance with n - 1 is
  // 1/3, so the standard error of the mean is sqrt(1/3 / 4) = sqrt(1/12).
  const MeanWithError m = block_mean({0, 0, 1, 1, 0, 0, 1, 1}, 4);
  EXPECT_DOUBLE_EQ(m.mean, 0.5);
  EXPECT_NEAR(m.error, std::sqrt(1.0 / 12), 1e-15);
  EXPECT_EQ(m.n, 8u);
}

TEST(Phase, ThresholdsSeparateTheFiveLabels) {
  EXPECT_EQ(classify_phase(0.05, 0.02, 0.8, 1.0), Phase::thermal_like);
  EXPECT_EQ(classify_phase(0.3, 0.1, 4.0, 1.0), Phase::thermal_like);  // fast, disordered
  EXPECT_EQ(classify_phase(0.001, 0.001, 0.01, 1.0), Phase::jammed);
  EXPECT_EQ(classify_phase(0.6, 0.02, 0.8, 1.0), Phase::rotary);
  EXPECT_EQ(classify_phase(0.6, 0.02, 0.8, 0.1), Phase::rotary_core);
  EXPECT_EQ(classify_phase(0.1, 0.5, 0.6, 1.0), Phase::oscillating);
  EXPECT_EQ(phase_name(Phase::rotary_core), "rotary-core");
}

}  // namespace
