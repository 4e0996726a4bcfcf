#include "sweep/engine/impulse.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace sweep::engine;

// 21 x 21 agents on a unit grid centred at the origin, R = 10 m.
ParticleState grid_state() {
  ParticleState s;
  for (int i = -10; i <= 10; ++i)
    for (int j = -10; j <= 10; ++j) {
      s.r.push_back({double(i), double(j)});
      s.v.push_back({0.0, 0.0});
    }
  s.n_agents = s.r.size();
  s.a.assign(s.r.size(), Vec2::Zero());
  return s;
}

TEST(Impulse, CentrePocketTakesTheAgentsNearestTheCentre) {
  const ParticleState s = grid_state();
  ImpulseSpec spec;
  spec.mode = ImpulseMode::centre;
  spec.fraction = 5.0 / 441;  // 5 agents: the centre and its 4 nearest
  const auto chosen = select_impulse_agents(s, spec, 10);
  ASSERT_EQ(chosen.size(), 5u);
  for (std::size_t k : chosen) EXPECT_LE(s.r[k].norm(), 1.0 + 1e-12);
}

TEST(Impulse, OffCentrePocketIsCentredOnItsPoint) {
  const ParticleState s = grid_state();
  ImpulseSpec spec;
  spec.mode = ImpulseMode::offcentre;
  spec.fraction = 9.0 / 441;
  spec.x0_over_R = 0.5;
  spec.y0_over_R = -0.3;
  const auto chosen = select_impulse_agents(s, spec, 10);
  ASSERT_EQ(chosen.size(), 9u);
  for (std::size_t k : chosen) EXPECT_LE((s.r[k] - Vec2(5, -3)).norm(), std::sqrt(2.0) + 1e-12);
}

TEST(Impulse, StripeTakesTheAgentsNearestTheRadius) {
  const ParticleState s = grid_state();
  ImpulseSpec spec;
  spec.mode = ImpulseMode::stripe;
  spec.r0_over_R = 0.7;
  spec.fraction = 0.1;
  const auto chosen = select_impulse_agents(s, spec, 10);
  ASSERT_EQ(chosen.size(), 44u);
  double worst_in = 0, best_out = 1e9;
  for (std::size_t k = 0; k < s.n_agents; ++k) {
    const double gap = std::abs(s.r[k].norm() - 7.0);
    const bool in = std::find(chosen.begin(), chosen.end(), k) != chosen.end();
    (in ? worst_in : best_out) = in ? std::max(worst_in, gap) : std::min(best_out, gap);
  }
  EXPECT_LE(worst_in, best_out);
  EXPECT_LT(worst_in, 0.7);  // 44 grid points lie within 0.6 m of r = 7 m
}

TEST(Impulse, DispersedIsRandomButSeeded) {
  const ParticleState s = grid_state();
  ImpulseSpec spec;
  spec.fraction = 0.2;
  const auto a = select_impulse_agents(s, spec, 10);
  EXPECT_EQ(a.size(), 88u);
  EXPECT_EQ(a, select_impulse_agents(s, spec, 10));
  spec.seed = 99;
  EXPECT_NE(a, select_impulse_agents(s, spec, 10));
  // Spread over the arena, not clumped: the mean position is near the centre.
  Vec2 mean = Vec2::Zero();
  for (std::size_t k : a) mean += s.r[k] / static_cast<double>(a.size());
  EXPECT_LT(mean.norm(), 2.0);
}

TEST(Impulse, KickIsTangentialWithMagnitudeUTimesSqrtBetaR) {
  ParticleState s = grid_state();
  ModelParams model;
  model.beta = 0.04;  // U = sqrt(0.04 * 10) = 0.632 m/s
  ImpulseSpec spec;
  spec.mode = ImpulseMode::stripe;
  spec.fraction = 0.1;
  spec.u = 2.0;
  spec.sense = -1;
  const auto chosen = apply_impulse(s, spec, model, 10);
  for (std::size_t k : chosen) {
    EXPECT_NEAR(s.v[k].norm(), 2.0 * std::sqrt(0.4), 1e-12);
    EXPECT_NEAR(s.v[k].dot(s.r[k]), 0.0, 1e-12);                        // tangential
    EXPECT_LT(s.r[k].x() * s.v[k].y() - s.r[k].y() * s.v[k].x(), 0.0);  // clockwise
  }
  EXPECT_EQ(rotation_sense(s), -1);
}

TEST(Impulse, SenseZeroOpposesTheCurrentRotation) {
  ParticleState s = grid_state();
  for (std::size_t k = 0; k < s.n_agents; ++k)
    s.v[k] = 0.1 * Vec2(-s.r[k].y(), s.r[k].x());  // counter-clockwise
  ImpulseSpec spec;
  spec.mode = ImpulseMode::stripe;  // keeps the centre agent (no tangent) out
  spec.fraction = 0.05;
  spec.sense = 0;
  const auto chosen = apply_impulse(s, spec, ModelParams{}, 10);
  for (std::size_t k : chosen)
    EXPECT_LT(s.r[k].x() * s.v[k].y() - s.r[k].y() * s.v[k].x(), 0.0) << k;
  EXPECT_THROW(impulse_mode_from_name("ring"), std::invalid_argument);
}

}  // namespace
