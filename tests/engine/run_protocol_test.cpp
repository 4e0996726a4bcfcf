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
