#pragma once
// A hysteresis study with 3 seeds whose critical points, half-height crossings and times to
// order are known, written through the orchestrator's Store as `sweep run` records runs
// (so the results columns from the samples are computed at record time): R/d 4 and 8, Cv
// 0.25 .. 3 in steps of 0.25, Vavg_err 0.01 everywhere.
// - Forward: Vavg 0.05 below the jump, 0.35 above, the jump at synthetic_forward_Cv(R/d,
//   seed); the first ordered run's samples step from 0.05 to 0.35 at
//   synthetic_order_time(seed) (then measured over 50 .. 100 s): it orders; the later ones,
//   from a rotating parent, step from 0.2 to 0.35 then (a relaxation, not an ordering).
// - Backward, R/d 4: a jump at synthetic_forward_Cv - 0.5; R/d 8: a gradual decline,
//   0.35 at and above 1.5 + shift, 0.1 less per 0.25 below, down to 0.05 (shift =
//   0.25 (seed - 2)): half the plateau (0.175) is crossed at 1.0625 + shift.
// Disordered runs' samples are an AR(1) of phi 0.95 about 0.05 (tau ~ 10 s: a window of
// 50 s is short), ordered ones 0.35 with independent noise.

#include <cmath>
#include <nlohmann/json.hpp>

#include "sweep/orchestrator/store/store.hpp"
#include "sweep/orchestrator/studies/study_kinds.hpp"

namespace sweep::results::testing {

inline double synthetic_forward_Cv(double R_over_d, std::uint64_t seed) {
  return (R_over_d == 4 ? 2.125 : 1.125) + 0.25 * (static_cast<double>(seed) - 2);
}
inline double synthetic_backward_shift(std::uint64_t seed) {
  return 0.25 * (static_cast<double>(seed) - 2);
}
inline double synthetic_order_time(std::uint64_t seed) {
  return 20 + 5 * static_cast<double>(seed);
}

inline double synthetic_ensemble_V(double R_over_d, const std::string& direction, double Cv,
                                   std::uint64_t seed) {
  if (direction == "forward" || R_over_d == 4) {
    const double jump = synthetic_forward_Cv(R_over_d, seed) - (direction == "forward" ? 0.0 : 0.5);
    return Cv > jump ? 0.35 : 0.05;
  }
  const double top = 1.5 + synthetic_backward_shift(seed);
  return std::max(0.05, 0.35 - 0.1 * std::round((top - Cv) / 0.25 > 0 ? (top - Cv) / 0.25 : 0));
}

inline void write_synthetic_ensemble_db(const std::string& path, const std::string& name) {
  orchestrator::Store store(path, orchestrator::Store::Access::read_write);
  nlohmann::json Cv = nlohmann::json::array();
  for (int i = 1; i <= 12; ++i) Cv.push_back(0.25 * i);
  const nlohmann::json file = {
      {"name", name},
      {"kind", "hysteresis"},
      {"description", "synthetic ensemble with known critical points"},
      {"model", {{"density", 3}, {"beta", 0.01}}},
      {"run", {{"steady_state", false}, {"equilibration_time", 50}, {"measurement_time", 50}}},
      {"R_over_d", {4, 8}},
      {"seeds", {1, 2, 3}},
      {"Cv", Cv}};
  const auto study = orchestrator::parse_study(file, name + ".json");
  const orchestrator::RunGraph graph =
      study->expand([](const std::string&) { return std::optional<orchestrator::RunConfig>(); });
  store.register_study(study->definition(), graph);
  std::uint64_t lcg = 99;
  const auto uniform = [&lcg] {  // in [-0.5, 0.5)
    lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(lcg >> 11) / 9007199254740992.0 - 0.5;
  };
  for (const orchestrator::RunNode& node : graph.nodes()) {
    const double c = node.config.sim.model.Cv;
    const double R_over_d = node.config.sim.arena.R / node.config.sim.model.d;
    const std::uint64_t seed = node.config.seed();
    engine::RunResult result;
    result.Vavg = synthetic_ensemble_V(R_over_d, node.direction, c, seed);
    result.Vavg_err = 0.01;
    const bool ordered = result.Vavg > 0.3;
    const bool from_rotating = node.direction == "forward" && c > 0.25 &&
                               synthetic_ensemble_V(R_over_d, "forward", c - 0.25, seed) > 0.3;
    result.G = ordered ? 0.666 : 0.35;
    result.speed = 1.0;
    result.phase = ordered ? engine::Phase::rotary : engine::Phase::thermal_like;
    result.converged = true;
    result.measure_start = 50;
    result.measure_end = 100;
    double noise = 0;
    for (int i = 1; i <= 200; ++i) {
      engine::Sample s;
      s.t = 0.5 * i;
      noise = 0.95 * noise + 0.01 * uniform();
      if (node.direction == "forward" && ordered)
        s.V = (s.t >= synthetic_order_time(seed) ? 0.35
               : from_rotating                   ? 0.2
                                                 : 0.05) +
              0.002 * uniform();
      else
        s.V = ordered ? 0.35 + 0.002 * uniform() : result.Vavg + noise;
      s.vtheta = s.V;
      s.speed = 1;
      result.series.push_back(s);
    }
    store.record(orchestrator::FinishedRun{node, 0.01, 1, study->definition().output, false},
                 result);
  }
}

}  // namespace sweep::results::testing
