#pragma once
// Small slurry scenarios the slurry tests share: seconds of simulated time, not minutes.

#include "sweep/engine/slurry.hpp"

namespace sweep::engine {

// A small incline (2 cm layer, 10 cm release and run, 5 cm runout).
inline InclineDamParams small_dam() {
  InclineDamParams dam;
  dam.flow_height = 0.02;
  dam.release_length = 0.1;
  dam.run_length = 0.1;
  dam.runout_length = 0.05;
  return dam;
}

// A control that measures the incline from the release on, every 0.02 s over 10 surface bins.
inline SlurryControl dam_control(double measurement_time) {
  SlurryControl control;
  control.equilibration_time = 0;
  control.measurement_time = measurement_time;
  control.sample_interval = 0.02;
  control.surface_bins = 10;
  return control;
}

}  // namespace sweep::engine
