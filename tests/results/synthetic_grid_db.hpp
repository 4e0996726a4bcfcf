#pragma once
// A grid study over (Cv, beta) with 3 seeds whose phases are known, written through the
// orchestrator's Store as `sweep run` records runs: beta 0.005, 0.01, 0.02 (a geometric
// grid spanning less than a decade), Cv 1, 2, 4; a run is ordered (rotary, clockwise for
// odd seeds) when Cv > synthetic_grid_jump(beta, seed), else thermal-like.

#include <cmath>
#include <nlohmann/json.hpp>

#include "sweep/engine/circular_arena.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "sweep/orchestrator/studies/study_kinds.hpp"

namespace sweep::results::testing {

/// Seed 1 orders above Cv 1.5, seeds 2 and 3 above 3 (at every beta): at Cv 2, 1 of 3.
/// `sloped`: seed 1 orders above 1.5 at beta 0.005 only, above 3 at the larger beta; and
/// seed 1's run at Cv 1, beta 0.02 met no steady state (converged false).
inline double synthetic_grid_jump(std::uint64_t seed, double beta = 0, bool sloped = false) {
  if (sloped && seed == 1 && beta > 0.006) return 3.0;
  return seed == 1 ? 1.5 : 3.0;
}

inline void write_synthetic_grid_db(const std::string& path, const std::string& name,
                                    bool sloped = false) {
  orchestrator::Store store(path, orchestrator::Store::Access::read_write);
  const auto no_external = [](const std::string&) {
    return std::optional<orchestrator::RunConfig>();
  };
  const nlohmann::json file = {
      {"name", name},
      {"kind", "grid"},
      {"model", {{"density", 3}, {"R_over_d", 4}}},
      {"run", {{"steady_state", false}, {"equilibration_time", 1}, {"measurement_time", 1}}},
      {"axes", {{"beta", {0.005, 0.01, 0.02}}, {"Cv", {1, 2, 4}}}},
      {"seeds", {1, 2, 3}},
      {"chain_along", "Cv"}};
  const auto study = orchestrator::parse_study(file, name + ".json");
  const orchestrator::RunGraph graph = study->expand(no_external);
  store.register_study(study->definition(), graph);
  for (const orchestrator::RunNode& node : graph.nodes()) {
    const std::uint64_t seed = node.config.sim.arena.seed;
    const bool ordered =
        node.config.sim.model.Cv > synthetic_grid_jump(seed, node.config.sim.model.beta, sloped);
    engine::RunResult result;
    result.Vavg = ordered ? 0.35 : 0.05;
    result.Vavg_err = 0.01;
    result.G = ordered ? 0.65 : 0.35;
    result.speed = 1.0;
    result.vtheta = ordered ? (seed % 2 ? -0.3 : 0.3) : 0.0;
    result.rotation_sense = result.vtheta > 0 ? 1 : (result.vtheta < 0 ? -1 : 0);
    result.phase = ordered ? engine::Phase::rotary : engine::Phase::thermal_like;
    result.converged = !(sloped && seed == 1 && node.config.sim.model.Cv == 1 &&
                         node.config.sim.model.beta == 0.02);
    result.measure_end = 2;
    result.final_state = engine::initial_state(node.config.sim);
    store.record(orchestrator::FinishedRun{node, 0.01, 1, study->definition().output, true},
                 result);
  }
}

}  // namespace sweep::results::testing
