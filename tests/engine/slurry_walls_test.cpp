// The slurry's walls: no grain leaks through the default ring of touching wall particles
// (docs/model.md "Walls of a slurry") at the loads of the thesis' regime map.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sweep/engine/simulation.hpp"
#include "sweep/engine/slurry.hpp"

namespace {

using namespace sweep::engine;

// No grain leaks between the touching wall particles of the default ring at the regime
// map's largest Froude number (Fr = 3, the wall at 1.7 m/s): at its largest Cv the bed is
// pressed onto the wall (centrifuging), at the thesis' Cv grains are flung at it
// (cataracting). A grain between two touching wall particles sits in their pocket, its
// centre 0.87 d inside their line; to pass it would have to reach that line, overlapping
// each by d/2.
TEST(DrumState, NoGrainLeaksThroughTheRingOfTouchingWallsAtTheLargestFr) {
  for (const double Cv : {20.0, 0.02}) {
    ModelParams model = slurry_model();
    model.Cv = Cv;
    DrumParams drum;
    drum.Fr = 3;
    model.wall_omega = drum.omega(model);
    const double d = model.d, R = drum.D / 2, wall_line = R + d / 2;
    Simulation sim(model, model.contact_time() / 20, drum_state(model, drum), 1, model.d);
    double outermost = 0, deepest = 0;  // grain centre radius; overlap with a wall particle
    const double turn = 2 * std::numbers::pi / model.wall_omega;
    while (sim.time() < 1.5 * turn) {
      ASSERT_NO_THROW(sim.advance(50)) << "Cv " << Cv << ", t = " << sim.time();
      const ParticleState s = sim.state();
      for (std::size_t i = 0; i < s.n_agents; ++i) {
        outermost = std::max(outermost, s.r[i].norm());
        for (std::size_t w = s.n_agents; w < s.size(); ++w)
          deepest = std::max(deepest, d - (s.r[i] - s.r[w]).norm());
      }
    }
    EXPECT_LT(outermost, wall_line - 0.5 * d) << "Cv " << Cv;  // pocket: wall_line - 0.87 d
    EXPECT_LT(deepest, 0.25 * d) << "Cv " << Cv;               // passing needs d/2
    EXPECT_GT(deepest, 0.0) << "Cv " << Cv;                    // the bed does load the wall
  }
}

}  // namespace
