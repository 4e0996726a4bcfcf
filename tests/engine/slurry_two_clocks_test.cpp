// Slurry runs on the second clock (SlurryControl::crowd_interval > 1, docs/model.md "Two
// clocks"): the fluid velocity v_c held between refreshes reaches the engine, travels
// through a checkpoint taken between two refreshes, and survives the dam's feed, which
// builds the simulation anew from the topped-up particles.

#include <gtest/gtest.h>

#include <cmath>

#include "small_slurries.hpp"
#include "sweep/engine/errors.hpp"
#include "sweep/engine/slurry.hpp"

namespace sweep::engine {
namespace {

constexpr int kInterval = 20;

DrumParams small_drum() {
  DrumParams drum;
  drum.D = 0.06;
  drum.rpm = 30;  // a turn in 2 s
  return drum;
}

SlurryControl drum_control(int crowd_interval) {
  SlurryControl control;
  control.steady_state = false;  // measure from min_turns on
  control.steady.min_turns = 0.1;
  control.samples_per_turn = 20;
  control.delta_blocks = 4;
  control.crowd_interval = crowd_interval;
  return control;
}

SlurryResult run_whole(const ModelParams& model, const SlurryScenario& scenario,
                       const SlurryControl& control) {
  SlurryRun run(model, scenario, control);
  while (!run.advance(3)) {
  }
  return run.result();
}

// Stopped after `samples` samples, checkpointed and resumed on two threads.
SlurryResult run_resumed(const ModelParams& model, const SlurryScenario& scenario,
                         const SlurryControl& control, int samples) {
  SlurryRun first(model, scenario, control);
  first.advance(samples);
  EXPECT_NE(first.state().step % kInterval, 0) << "the checkpoint should fall between refreshes";
  SlurryRun second = SlurryRun::resume(model, scenario, control, first.checkpoint(), 2);
  while (!second.advance(1)) {
  }
  return second.result();
}

void expect_same_run(const SlurryResult& a, const SlurryResult& b) {
  EXPECT_TRUE(a.final_state == b.final_state);
  ASSERT_EQ(a.series.size(), b.series.size());
  for (std::size_t k = 0; k < a.series.size(); ++k) {
    EXPECT_EQ(a.series[k].kinetic_energy, b.series[k].kinetic_energy) << "sample " << k;
    EXPECT_EQ(a.series[k].front, b.series[k].front) << "sample " << k;
  }
  EXPECT_EQ(a.depth.velocity, b.depth.velocity);
  EXPECT_EQ(a.surface.height, b.surface.height);
  EXPECT_EQ(a.steps, b.steps);
}

// Largest distance between the grains of two states of the same grains [m].
double largest_distance(const ParticleState& a, const ParticleState& b) {
  double largest = 0;
  for (std::size_t k = 0; k < a.n_agents; ++k)
    largest = std::max(largest, (a.r[k] - b.r[k]).norm());
  return largest;
}

TEST(SlurryTwoClocks, DrumHoldsTheFluidVelocityAndResumesBitIdentically) {
  const ModelParams model = slurry_model();
  const SlurryResult exact = run_whole(model, small_drum(), drum_control(1));
  const SlurryResult held = run_whole(model, small_drum(), drum_control(kInterval));
  // The held v_c is the state's (a resumed run needs it); the exact engine keeps none.
  EXPECT_TRUE(exact.final_state.vc.empty());
  EXPECT_EQ(held.final_state.vc.size(), held.final_state.n_agents);
  // The same protocol (samples, steps), another trajectory: the clock reached the engine.
  EXPECT_EQ(held.steps, exact.steps);
  EXPECT_EQ(held.series.size(), exact.series.size());
  EXPECT_GT(largest_distance(held.final_state, exact.final_state), 0.0);
  // One turn of a small drum at 30 rpm rolls on either clock.
  EXPECT_EQ(held.regime, exact.regime);
  EXPECT_NEAR(held.drum_metrics.wall_follow, exact.drum_metrics.wall_follow, 0.1);
  // Resumed between two refreshes, the run goes on with the v_c it held.
  expect_same_run(held, run_resumed(model, small_drum(), drum_control(kInterval), 2));
}

TEST(SlurryTwoClocks, FedDamResumesBitIdentically) {
  const ModelParams model = slurry_model();
  InclineDamParams dam = small_dam();
  dam.H_over_h = 0.5;
  dam.feed_length = 0.04;  // topped up after every sample: the simulation is built anew
  SlurryControl control = dam_control(0.4);
  control.crowd_interval = kInterval;
  const SlurryResult whole = run_whole(model, dam, control);
  EXPECT_GT(whole.series.back().front, dam.release_length);
  EXPECT_GT(whole.surface.incoming_speed, 0.1);
  expect_same_run(whole, run_resumed(model, dam, control, 7));
}

TEST(SlurryTwoClocks, RefusedWithTheGrainContactLaw) {
  ModelParams model = slurry_model();
  model.friction = 0.3;
  try {
    SlurryRun run(model, small_drum(), drum_control(kInterval));
    ADD_FAILURE() << "a frictional drum ran on the second clock";
  } catch (const ParameterError& error) {
    EXPECT_EQ(error.parameter(), "crowd_interval");
    EXPECT_NE(std::string(error.what()).find("must be 1 with damped or frictional grains"),
              std::string::npos)
        << error.what();
  }
  EXPECT_NO_THROW(SlurryRun(model, small_drum(), drum_control(1)));
  EXPECT_THROW(SlurryRun(slurry_model(), small_drum(), drum_control(0)), ParameterError);
}

// The hold is at most a tenth of the fluid's relaxation time m/(Cv d): at Cv 20 Pa s that is
// 1.64 ms, 36 steps of 45 us, so k = 3 runs and 4 is refused with the largest k allowed.
TEST(SlurryTwoClocks, TheHoldIsAtMostATenthOfTheFluidsRelaxationTime) {
  ModelParams model = slurry_model();
  model.Cv = 20;
  const SlurryControl allowed = drum_control(3), beyond = drum_control(4);
  validate(allowed, model);
  try {
    validate(beyond, model);
    ADD_FAILURE() << "a hold of 0.11 relaxation times was taken";
  } catch (const ParameterError& error) {
    EXPECT_EQ(error.parameter(), "crowd_interval");
    EXPECT_NE(std::string(error.what()).find("so at most 3 here"), std::string::npos)
        << error.what();
  }
  model.Cv = 0;  // no fluid: nothing to hold
  validate(drum_control(kInterval), model);
}

}  // namespace
}  // namespace sweep::engine
