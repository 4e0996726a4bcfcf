// The crowd force against hand-computed cases and against the O(N^2) reference.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "reference_forces.hpp"
#include "sweep/engine/crowd_force.hpp"

namespace {

using sweep::engine::compute_forces;
using sweep::engine::ModelParams;
using sweep::engine::ParticleState;
using sweep::engine::Vec2;

ParticleState agents(std::vector<Vec2> r, std::vector<Vec2> v) {
  ParticleState s;
  s.n_agents = r.size();
  s.r = std::move(r);
  s.v = std::move(v);
  s.a.assign(s.r.size(), Vec2::Zero());
  return s;
}

ModelParams contact_only() {
  ModelParams m;
  m.beta = 0;
  m.Cv = 0;
  return m;
}

TEST(ForceLaw, TwoOverlappingAgentsRepelAlongTheLineOfCentres) {
  const ModelParams m = contact_only();
  // r = 0.4 m < d = 0.5 m: F = kn (d - r) = 2.8e6 * 0.1 = 2.8e5 N, along +x on agent 1.
  const auto f = compute_forces(m, agents({{0, 0}, {0.4, 0}}, {{0, 0}, {0, 0}}));
  EXPECT_NEAR(f.force[1].x(), 2.8e5, 1e-6);
  EXPECT_NEAR(f.force[1].y(), 0.0, 1e-9);
  EXPECT_NEAR(f.force[0].x(), -2.8e5, 1e-6);
  // Diagonal: |r| = 0.3 sqrt(2) = 0.42426 m -> |F| = 2.8e6 (0.5 - 0.42426) = 2.1206e5 N.
  const auto g = compute_forces(m, agents({{0, 0}, {0.3, 0.3}}, {{0, 0}, {0, 0}}));
  const double magnitude = 2.8e6 * (0.5 - 0.3 * std::sqrt(2.0));
  EXPECT_NEAR(g.force[1].x(), magnitude / std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(g.force[1].y(), magnitude / std::sqrt(2.0), 1e-6);
}

TEST(ForceLaw, NoContactForceAtOrBeyondOneDiameter) {
  const auto f = compute_forces(contact_only(), agents({{0, 0}, {0.5, 0}}, {{0, 0}, {0, 0}}));
  EXPECT_EQ(f.force[0].x(), 0.0);
  EXPECT_EQ(f.force[1].x(), 0.0);
}

TEST(ForceLaw, ThrustAlongVelocityWithSpeedLoss) {
  ModelParams m;
  m.Cv = 0;
  m.beta = 0.01;
  m.alpha = 0.002;
  // |v| = 0.5: F = m (beta - alpha |v|) v/|v| = 60 * (0.01 - 0.001) * (0.6, 0.8).
  const auto f = compute_forces(m, agents({{0, 0}}, {{0.3, 0.4}}));
  EXPECT_NEAR(f.force[0].x(), 60 * 0.009 * 0.6, 1e-12);
  EXPECT_NEAR(f.force[0].y(), 60 * 0.009 * 0.8, 1e-12);
  // At rest there is no direction: no thrust.
  const auto g = compute_forces(m, agents({{0, 0}}, {{0, 0}}));
  EXPECT_EQ(g.force[0].norm(), 0.0);
}

TEST(ForceLaw, CrowdVelocityIsTheGaussianWeightedMeanOfTwoNeighbours) {
  ModelParams m;
  m.beta = 0;
  m.Cv = 0.5;
  // Agent 0 at rest at the origin; neighbours at 1 m and 2 m (h = 2.5 m, eta = 1).
  const auto f = compute_forces(m, agents({{0, 0}, {1, 0}, {0, 2}}, {{0, 0}, {1, 0}, {0, -1}}));
  const double w1 = std::exp(-1.0 / 6.25), w2 = std::exp(-4.0 / 6.25);
  const Vec2 vc = (w1 * Vec2(1, 0) + w2 * Vec2(0, -1)) / (w1 + w2);
  EXPECT_NEAR(f.crowd_velocity[0].x(), vc.x(), 1e-15);
  EXPECT_NEAR(f.crowd_velocity[0].y(), vc.y(), 1e-15);
  EXPECT_EQ(f.neighbours[0], 2);
  // F_D = -Cv d (v - v_c) with v = 0: a pull toward the crowd, Cv d = 0.25 N s/m.
  EXPECT_NEAR(f.force[0].x(), 0.25 * vc.x(), 1e-15);
  EXPECT_NEAR(f.force[0].y(), 0.25 * vc.y(), 1e-15);
}

TEST(ForceLaw, FewerThanTwoNeighboursMeansTheCrowdIsAtRest) {
  ModelParams m;
  m.beta = 0;
  m.Cv = 0.5;
  // Agent 1 is agent 0's only neighbour; agent 2 is beyond h.
  const auto f = compute_forces(m, agents({{0, 0}, {1, 0}, {10, 0}}, {{0.2, 0}, {1, 0}, {1, 0}}));
  EXPECT_EQ(f.neighbours[0], 1);
  EXPECT_EQ(f.crowd_velocity[0].norm(), 0.0);
  EXPECT_NEAR(f.force[0].x(), -0.25 * 0.2, 1e-15);  // drag toward rest
}

TEST(ForceLaw, WallParticlesEnterTheAverageOnlyWhenAsked) {
  ModelParams m;
  m.beta = 0;
  m.Cv = 0.5;
  ParticleState s = agents({{0, 0}, {1, 0}}, {{0, 0}, {1, 0}});
  s.r.push_back({0, 1});  // a fixed wall particle, v = 0
  s.v.push_back({0, 0});
  s.a.push_back({0, 0});
  const auto with = compute_forces(m, s);
  EXPECT_EQ(with.neighbours[0], 2);
  const double w = std::exp(-1.0 / 6.25);
  EXPECT_NEAR(with.crowd_velocity[0].x(), w / (2 * w), 1e-15);  // wall drags v_c down
  m.walls_in_average = false;
  const auto without = compute_forces(m, s);
  EXPECT_EQ(without.neighbours[0], 1);
  EXPECT_EQ(without.crowd_velocity[0].norm(), 0.0);
}

TEST(ForceLaw, ContactForcesConserveMomentum) {
  ParticleState s = sweep::test::random_dense_state(10, 0.5, 3, 0.15);
  s.r.resize(s.n_agents), s.v.resize(s.n_agents), s.a.resize(s.n_agents);  // no walls
  const auto f = compute_forces(contact_only(), s);
  Vec2 total = Vec2::Zero();
  double scale = 0;
  for (const Vec2& force : f.force) total += force, scale += force.norm();
  ASSERT_GT(scale, 1e5);  // there are real contacts
  EXPECT_LT(total.norm(), 1e-12 * scale);
}

class KernelVersusBruteForce : public ::testing::TestWithParam<std::tuple<bool, double, double>> {};

TEST_P(KernelVersusBruteForce, EqualToRoundOffOnRandomDenseStates) {
  const auto [walls_in_average, eta, h_over_d] = GetParam();
  ModelParams m;
  m.Cv = 0.8;
  m.alpha = 0.001;
  m.walls_in_average = walls_in_average;
  m.eta = eta;
  m.h = h_over_d * m.d;
  for (unsigned seed : {1u, 2u}) {
    const ParticleState s = sweep::test::random_dense_state(14, 1.0, seed);
    const auto fast = compute_forces(m, s);
    const auto reference = sweep::test::brute_force_forces(m, s);
    ASSERT_EQ(fast.force.size(), reference.force.size());
    for (std::size_t i = 0; i < s.n_agents; ++i) {
      const double scale = 1.0 + reference.force[i].norm();
      ASSERT_LT((fast.force[i] - reference.force[i]).norm(), 1e-12 * scale) << "agent " << i;
      ASSERT_LT((fast.crowd_velocity[i] - reference.crowd_velocity[i]).norm(), 1e-13);
      ASSERT_EQ(fast.neighbours[i], reference.neighbours[i]);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Models, KernelVersusBruteForce,
                         ::testing::Values(std::tuple{true, 1.0, 5.0}, std::tuple{false, 1.0, 5.0},
                                           std::tuple{true, 3.0, 3.0}, std::tuple{true, 0.5, 1.0}));

// The bins are rebuilt only after a particle has moved skin/2 (0.1 m by default), so the
// kernel must see every pair within h however the particles drifted since: its candidate
// windows are cut in binned x, and chunks running past a window's end must add nothing.
TEST(KernelVersusBruteForce, EqualToRoundOffAfterDriftSinceBinning) {
  ModelParams m;
  m.Cv = 0.8;
  for (unsigned seed : {3u, 4u, 5u}) {
    ParticleState s = sweep::test::random_dense_state(20, 1.0, seed);
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> angle(0.0, 2 * std::acos(-1.0));
    s.r_binned = s.r;
    for (std::size_t i = 0; i < s.n_agents; ++i) {  // walls stay where they were binned
      const double a = angle(random);
      s.r_binned[i] -= 0.0499 * Vec2(std::cos(a), std::sin(a));  // just under skin/2
    }
    const auto fast = compute_forces(m, s);
    const auto reference = sweep::test::brute_force_forces(m, s);
    for (std::size_t i = 0; i < s.n_agents; ++i) {
      const double scale = 1.0 + reference.force[i].norm();
      ASSERT_LT((fast.force[i] - reference.force[i]).norm(), 1e-12 * scale) << "agent " << i;
      ASSERT_LT((fast.crowd_velocity[i] - reference.crowd_velocity[i]).norm(), 1e-13);
      ASSERT_EQ(fast.neighbours[i], reference.neighbours[i]) << "agent " << i;
    }
  }
}

}  // namespace
