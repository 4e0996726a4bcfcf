#pragma once
// `sweep bench --accuracy`: what holding v_c for k steps does to the observables and to
// the trajectory (docs/model.md "Two clocks"), the measurement the default k rests on.

namespace sweep::apps {

struct AccuracyOptions {
  double equilibration_s = 300;  ///< simulated with k = 1 before the common state
  double measurement_s = 200;    ///< window of each k's observables
  bool json = false;
};

/// Runs the comparison on all CPUs and prints the table (or one JSON object).
void print_crowd_interval_accuracy(const AccuracyOptions& options);

}  // namespace sweep::apps
