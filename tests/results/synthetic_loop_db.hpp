#pragma once
// A hysteresis study whose loops are known exactly, written through the orchestrator's
// public Store the way `sweep run` writes one, with made-up results: R/d 4 and 8, Cv 0.25
// .. 3 in steps of 0.25, ordered (Vavg 0.35) below the critical point and disordered
// (0.05) above it on each branch. The ordered runs turn counter-clockwise at R/d 4 and
// clockwise at R/d 8, their v_theta histograms mirror images (mass at +0.75 and -0.75 U);
// v_r's bins at +-0.75 are empty.

#include <cmath>
#include <nlohmann/json.hpp>

#include "sweep/engine/circular_arena.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "sweep/orchestrator/studies/study_kinds.hpp"

namespace sweep::results::testing {

/// Where each branch's Vavg jumps (midpoints of the Cv grid).
inline double synthetic_critical_Cv(double R_over_d, const std::string& direction) {
  if (R_over_d == 4) return direction == "forward" ? 2.125 : 1.625;
  return direction == "forward" ? 1.125 : 0.875;
}

inline nlohmann::json synthetic_loop_study(const std::string& name, double beta) {
  nlohmann::json Cv = nlohmann::json::array();
  for (int i = 1; i <= 12; ++i) Cv.push_back(0.25 * i);
  return {{"name", name},
          {"kind", "hysteresis"},
          {"description", "synthetic loop with known critical points"},
          {"model", {{"density", 3}, {"beta", beta}}},
          {"run", {{"steady_state", false}, {"equilibration_time", 1}, {"measurement_time", 1}}},
          {"R_over_d", {4, 8}},
          {"Cv", Cv}};
}

/// Registers `finished` (results recorded) and `pending` (runs registered, none done).
inline void write_synthetic_loop_db(const std::string& path, const std::string& finished,
                                    const std::string& pending) {
  orchestrator::Store store(path, orchestrator::Store::Access::read_write);
  const auto no_external = [](const std::string&) {
    return std::optional<orchestrator::RunConfig>();
  };
  for (const std::string& name : {finished, pending}) {
    // Another beta for the pending study: equal parameters would make them share runs.
    const auto study = orchestrator::parse_study(
        synthetic_loop_study(name, name == finished ? 0.01 : 0.02), name + ".json");
    const orchestrator::RunGraph graph = study->expand(no_external);
    store.register_study(study->definition(), graph);
    if (name != finished) continue;
    for (const orchestrator::RunNode& node : graph.nodes()) {
      const double Cv = node.config.sim.model.Cv;
      const double R_over_d = node.config.sim.arena.R / node.config.sim.model.d;
      const bool ordered = Cv < synthetic_critical_Cv(R_over_d, node.direction);
      engine::RunResult result;
      result.Vavg = ordered ? 0.35 : 0.05;
      result.Vavg_err = 0.01;
      result.G = ordered ? 0.65 : 0.35;
      result.speed = 1.0;
      result.phase = ordered ? engine::Phase::rotary : engine::Phase::thermal_like;
      result.converged = true;
      result.measure_end = 2;
      for (int b = 0; b < 10; ++b) {
        const double r = (b + 0.5) / 10;
        result.profile.r_over_R.push_back(r);
        result.profile.vr.push_back(0.0);
        result.profile.vtheta.push_back(result.Vavg * r);
        result.profile.speed.push_back(1.0);
        result.profile.density.push_back(1.0);
        result.profile.panic.push_back(0.9);
      }
      const int sense = ordered ? (R_over_d == 4 ? 1 : -1) : 0;
      result.vtheta = 0.3 * sense;
      result.rotation_sense = sense;
      for (engine::Histogram* h : {&result.hist_vr, &result.hist_vtheta}) {
        h->lo = -1;
        h->hi = 1;
        h->density = {0, 1, 1, 0};
      }
      if (sense > 0) result.hist_vtheta.density = {0, 0, 0.5, 1.5};
      if (sense < 0) result.hist_vtheta.density = {1.5, 0.5, 0, 0};
      for (int k = 1; k <= 5; ++k) {
        result.msd.lag.push_back(0.1 * k);
        result.msd.msd.push_back(0.01 * k);
      }
      result.final_state = engine::initial_state(node.config.sim);
      store.record(orchestrator::FinishedRun{node, 0.01, 1, study->definition().output, true},
                   result);
    }
  }
}

}  // namespace sweep::results::testing
