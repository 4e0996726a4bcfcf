// Every rejection names the parameter, its value and what is allowed.

#include "sweep/engine/parameters.hpp"

#include <gtest/gtest.h>

#include <functional>

#include "sweep/engine/circular_arena.hpp"

namespace {

using sweep::engine::ParameterError;
using sweep::engine::SimulationParams;

void expect_rejected(const std::function<void(SimulationParams&)>& change, const std::string& name,
                     const std::string& text) {
  SimulationParams p;
  change(p);
  try {
    sweep::engine::validate(p);
    FAIL() << "accepted a bad " << name;
  } catch (const ParameterError& error) {
    EXPECT_EQ(error.parameter(), name);
    EXPECT_NE(std::string(error.what()).find(text), std::string::npos) << error.what();
  }
}

TEST(Parameters, DefaultsAreValid) {
  EXPECT_NO_THROW(sweep::engine::validate(SimulationParams{}));
}

TEST(Parameters, RejectsNonPositiveSizesAndStiffness) {
  expect_rejected([](auto& p) { p.model.d = 0; }, "d", "d = 0: must be > 0 m");
  expect_rejected([](auto& p) { p.model.m = -60; }, "m", "m = -60: must be > 0 kg");
  expect_rejected([](auto& p) { p.model.kn = 0; }, "kn", "must be > 0 N/m");
  expect_rejected([](auto& p) { p.dt = -1e-4; }, "dt", "must be > 0 s");
  expect_rejected([](auto& p) { p.arena.R = 0; }, "R", "R = 0: must be > 0 m");
}

TEST(Parameters, RejectsNegativeCoefficients) {
  expect_rejected([](auto& p) { p.model.Cv = -0.1; }, "Cv", "Cv = -0.1: must be >= 0 Pa s");
  expect_rejected([](auto& p) { p.model.beta = -0.01; }, "beta", "must be >= 0 m/s^2");
  expect_rejected([](auto& p) { p.model.alpha = -1; }, "alpha", "must be >= 0");
}

TEST(Parameters, RejectsNeighbourhoodSmallerThanAnAgent) {
  expect_rejected([](auto& p) { p.model.h = 0.4; }, "h", "h = 0.4: must be >= d = 0.5 m");
}

TEST(Parameters, RejectsMoreAgentsThanFit) {
  expect_rejected([](auto& p) { p.arena.N = 600; }, "N", "area fraction 1.04167");
  expect_rejected([](auto& p) { p.arena.density = 5; }, "density", "exceeds 0.9");
}

TEST(Parameters, RejectsATimeStepThatCannotResolveAContact) {
  // t_contact = pi sqrt(60 / 5.6e6) = 0.01028 s; dt must be <= 0.001028 s.
  expect_rejected([](auto& p) { p.dt = 2e-3; }, "dt", "must be <= t_contact/10 = 0.00102833");
  SimulationParams ok;
  ok.dt = 1e-3;
  EXPECT_NO_THROW(sweep::engine::validate(ok));
  EXPECT_NEAR(ok.model.contact_time(), 0.0102833, 1e-6);
  EXPECT_NEAR(SimulationParams{}.time_step(), 0.0102833 / 20, 1e-8);
}

TEST(InitialState, PlacesTheThesisDensityWithoutOverlapInsideTheWall) {
  for (double density : {4.0, 4.2}) {  // 4.2 /m^2: area fraction 0.82
    SimulationParams p;
    p.arena.R = 12 * p.model.d;
    p.arena.density = density;
    const auto s = sweep::engine::initial_state(p);
    ASSERT_EQ(s.n_agents, static_cast<std::size_t>(p.arena.agent_count()));
    double closest = 1e9, farthest = 0;
    for (std::size_t i = 0; i < s.n_agents; ++i) {
      farthest = std::max(farthest, s.r[i].norm());
      EXPECT_NEAR(s.v[i].norm(), p.arena.v0, 1e-12);
      for (std::size_t j = i + 1; j < s.n_agents; ++j)
        closest = std::min(closest, (s.r[i] - s.r[j]).norm());
    }
    EXPECT_GE(closest, p.model.d * (1 - 1e-5)) << "density " << density;
    EXPECT_LE(farthest, p.arena.R - p.model.d / 2 + 1e-9);
    // Wall ring: centres on R + d/2, neighbours at most d/2 apart.
    const double spacing = (s.r[s.n_agents] - s.r[s.n_agents + 1]).norm();
    EXPECT_LE(spacing, p.model.d / 2 + 1e-12);
    EXPECT_NEAR(s.r.back().norm(), p.arena.R + p.model.d / 2, 1e-12);
  }
}

TEST(InitialState, IsDeterminedByTheSeed) {
  SimulationParams p;
  const auto a = sweep::engine::initial_state(p);
  EXPECT_EQ(a, sweep::engine::initial_state(p));
  p.arena.seed = 2;
  EXPECT_NE(a, sweep::engine::initial_state(p));
}

}  // namespace
