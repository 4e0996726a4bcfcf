#include "sweep/engine/run_protocol.hpp"

#include <gtest/gtest.h>

#include "sweep/engine/circular_arena.hpp"

namespace {

using namespace sweep::engine;

SimulationParams tiny() {
  SimulationParams p;
  p.arena.R = 5 * p.model.d;
  p.model.Cv = 2.0;
  p.dt = 1e-3;
  return p;
}

RunControl quick() {
  RunControl c;
  c.sample_interval = 0.1;
  c.steady.min_time = 2;
  c.steady.window = 2;
  c.steady.max_time = 6;
  c.measurement_time = 3;
  c.msd_frames = 16;
  return c;
}

// Samples with the given V and a constant speed.
std::vector<Sample> series_of(const std::vector<double>& V, double speed = 0.8) {
  std::vector<Sample> out;
  for (std::size_t k = 0; k < V.size(); ++k) out.push_back({0.1 * k, V[k], 0, V[k], speed, 0});
  return out;
}

TEST(SteadyStateRule, ConstantSeriesIsSteadyOnceTwoWindowsAreThere) {
  const SteadyStateRule rule;  // abs_tol 0.01, z 2
  const std::vector<double> flat(40, 0.5);
  EXPECT_TRUE(steady_state_met(series_of(flat), 20, rule));
  EXPECT_FALSE(steady_state_met(series_of({flat.begin(), flat.end() - 1}), 20, rule))
      << "39 samples are not two windows of 20";
  EXPECT_FALSE(steady_state_met(series_of(std::vector<double>(6, 0.5)), 3, rule))
      << "fewer than 4 samples a window is never steady";
}

TEST(SteadyStateRule, AStepIsSteadyWhenBothWindowsArePastIt) {
  // V ramps up by 0.02 a sample for 30 samples, then steps to 1; windows of 10; z ~ 0
  // leaves abs_tol (0.01) as the tolerance.
  SteadyStateRule rule;
  rule.z = 1e-12;
  std::vector<double> V;
  for (int k = 0; k < 30; ++k) V.push_back(0.02 * k);
  V.resize(60, 1.0);
  std::size_t first_steady = 0;
  for (std::size_t n = 1; n <= V.size() && first_steady == 0; ++n)
    if (steady_state_met(series_of({V.begin(), V.begin() + static_cast<long>(n)}), 10, rule))
      first_steady = n;
  EXPECT_EQ(first_steady, 50u) << "the first sample both windows lie past the step: 30 + 2 x 10";
}

TEST(SteadyStateRule, WindowsAgreeWithinZCombinedStandardErrors) {
  // Windows of 8 in 4 blocks of 2: block means 0, 1, 0, 1 give a standard error of
  // sqrt(1/12) each, sqrt(1/6) = 0.408 combined; the second window is 0.5 higher.
  std::vector<double> V = {0, 0, 1, 1, 0, 0, 1, 1};
  for (int k = 0; k < 8; ++k) V.push_back(V[k] + 0.5);
  SteadyStateRule rule;
  rule.z = 2;  // allows 0.816
  EXPECT_TRUE(steady_state_met(series_of(V), 8, rule));
  rule.z = 1;  // allows 0.408
  EXPECT_FALSE(steady_state_met(series_of(V), 8, rule));
  rule.abs_tol = 0.5;  // abs_tol allows it in any case
  EXPECT_TRUE(steady_state_met(series_of(V), 8, rule));
}

TEST(SteadyStateRule, TheSpeedMustSettleToo) {
  std::vector<Sample> samples = series_of(std::vector<double>(40, 0.5));
  for (std::size_t k = 20; k < 40; ++k) samples[k].speed = 1.0;
  EXPECT_FALSE(steady_state_met(samples, 20, SteadyStateRule{}));
}

TEST(RunProtocol, MeetsTheSteadyStateRuleAtTheFirstTestThatCanPass) {
  // With an abs_tol nothing exceeds, the rule passes at the first sample after min_time
  // that completes two windows: 2 x (2 s / 0.1 s) = 40 samples, t = 4 s.
  const SimulationParams p = tiny();
  RunControl c = quick();
  c.steady.abs_tol = 1e9;
  RunProtocol run(p, c, initial_state(p));
  while (!run.advance(10)) {
  }
  const RunResult r = run.result();
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.steady_time, 4.0, 1e-9);
  EXPECT_NEAR(r.measure_start, 4.0, 1e-9);
}

TEST(RunProtocol, RefusesAWindowOfFewerThanFourSamples) {
  const SimulationParams p = tiny();
  RunControl c = quick();
  c.steady.window = 0.35;  // 3.5 sample intervals of 0.1 s
  try {
    RunProtocol run(p, c, initial_state(p));
    FAIL() << "a window of 3.5 samples was accepted";
  } catch (const ParameterError& error) {
    EXPECT_NE(std::string(error.what()).find("steady.window"), std::string::npos) << error.what();
  }
  c.steady.window = 0.4;  // exactly 4: allowed
  EXPECT_NO_THROW(RunProtocol(p, c, initial_state(p)));
}

TEST(RunProtocol, FinishesWithEveryObservable) {
  const SimulationParams p = tiny();
  const RunControl c = quick();
  RunProtocol run(p, c, initial_state(p));
  while (!run.advance(5)) {
  }
  const RunResult r = run.result();
  EXPECT_GE(r.measure_end - r.measure_start, c.measurement_time - 1e-9);
  EXPECT_LE(r.measure_start, c.steady.max_time + 1e-9);
  EXPECT_EQ(r.profile.r_over_R.size(), 20u);
  EXPECT_EQ(r.hist_vr.density.size(), 40u);
  EXPECT_GT(r.msd.lag.size(), 5u);
  EXPECT_GT(r.speed, 0);
  EXPECT_GE(r.G, -1.0);
  EXPECT_LE(r.G, 2.0 / 3.0 + 1e-12);
  // Histogram densities integrate to one (minus what fell outside).
  double total = 0;
  for (double d : r.hist_vtheta.density) total += d * (r.hist_vtheta.hi - r.hist_vtheta.lo) / 40;
  EXPECT_NEAR(total + r.hist_vtheta.outside, 1.0, 1e-9);
  // Density profile averages to one over the disk (area-weighted).
  double mass = 0;
  for (std::size_t b = 0; b < 20; ++b) {
    const double lo = b / 20.0, hi = (b + 1) / 20.0;
    mass += r.profile.density[b] * (hi * hi - lo * lo);
  }
  EXPECT_NEAR(mass, 1.0, 1e-9);
  EXPECT_EQ(r.series.size(), static_cast<std::size_t>(std::lround(r.measure_end / 0.1)));
}

TEST(RunProtocol, FixedEquilibrationWithoutSteadyStateRule) {
  const SimulationParams p = tiny();
  RunControl c = quick();
  c.wait_for_steady = false;
  c.equilibration_time = 1.0;
  RunProtocol run(p, c, initial_state(p));
  while (!run.advance(10)) {
  }
  const RunResult r = run.result();
  EXPECT_NEAR(r.measure_start, 1.0, 1e-9);
  EXPECT_FALSE(r.converged);
}

TEST(RunProtocol, ResumedFromACheckpointGivesTheSameResultBitForBit) {
  const SimulationParams p = tiny();
  const RunControl c = quick();
  RunProtocol straight(p, c, initial_state(p));
  RunProtocol first_half(p, c, initial_state(p));
  first_half.advance(37);  // stop mid-way (before measuring starts or during)
  const std::vector<std::uint8_t> blob = first_half.checkpoint();
  RunProtocol resumed = RunProtocol::resume(p, c, blob, 2);
  while (!straight.advance(10)) {
  }
  while (!resumed.advance(10)) {
  }
  const RunResult a = straight.result(), b = resumed.result();
  EXPECT_EQ(a.Vavg, b.Vavg);
  EXPECT_EQ(a.G, b.G);
  EXPECT_EQ(a.final_state, b.final_state);
  EXPECT_EQ(a.profile.panic, b.profile.panic);
  EXPECT_EQ(a.msd.msd, b.msd.msd);
}

TEST(RunProtocol, RejectsACheckpointOfAnotherTimeStep) {
  const SimulationParams p = tiny();
  RunProtocol run(p, quick(), initial_state(p));
  run.advance(3);
  SimulationParams other = p;
  other.dt = 5e-4;
  EXPECT_THROW(RunProtocol::resume(other, quick(), run.checkpoint()), std::runtime_error);
}

}  // namespace
