#pragma once
// Slurry grid studies with 3 seeds whose results are known, written through the
// orchestrator's Store as `sweep run` records runs.
//
// Drum (Cv 0.02, 20 x Fr 0.1, 3): rolling, cataracting (at Fr 3), slipping (Cv 20, Fr 0.1),
// and at (20, 3) seeds 1, 2 cataracting, seed 3 centrifuging. Depth profiles of 4 bins
// (depths 5, 15, 25, 35 mm): seed s's velocity 0.1 s (1 - b / 2) in bin b, so V_s = 0.1 s
// (mean 0.2, sd 0.1) and delta = 25 mm; seed 3's grains never visit bin 3.
//
// Dam (Cv 0.05, 0.2 x H/h 0.75, 2.5): Fr = 1 + 0.1 seed (mean 1.2, sd 0.1), a dead zone
// for seed 1 at H/h 2.5 alone; free surfaces of 5 bins, x = 0.01 b, NFS = 1 + 0.1 seed b.
//
// Friction (Cv 0.02, Fr 0.1, e 0.5 x mu 0, 0.5; seeds 1, 2): the drum's rolling profiles.

#include <nlohmann/json.hpp>

#include "sweep/orchestrator/graph/run_result.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "sweep/orchestrator/studies/study_kinds.hpp"

namespace sweep::results::testing {

inline engine::DrumRegime synthetic_drum_regime(double Cv, double Fr, std::uint64_t seed) {
  if (Fr > 1)
    return Cv > 1 && seed == 3 ? engine::DrumRegime::centrifuging : engine::DrumRegime::cataracting;
  return Cv > 1 ? engine::DrumRegime::slipping : engine::DrumRegime::rolling;
}

inline void write_synthetic_slurry_db(const std::string& path) {
  orchestrator::Store store(path, orchestrator::Store::Access::read_write);
  const auto no_external = [](const std::string&) {
    return std::optional<orchestrator::RunConfig>();
  };
  const nlohmann::json drum = {
      {"name", "seeds-drum"},
      {"kind", "grid"},
      {"scenario", {{"kind", "drum"}, {"D", 0.06}, {"fill", 0.4}, {"Fr", 0.1}}},
      {"run", {{"depth_bins", 4}}},
      {"axes", {{"Cv", {0.02, 20}}, {"Fr", {0.1, 3}}}},
      {"seeds", {1, 2, 3}}};
  const nlohmann::json dam = {{"name", "seeds-dam"},
                              {"kind", "grid"},
                              {"scenario",
                               {{"kind", "incline_dam"},
                                {"flow_height", 0.02},
                                {"release_length", 0.1},
                                {"run_length", 0.1},
                                {"runout_length", 0.05},
                                {"H_over_h", 1}}},
                              {"run", {{"surface_bins", 5}}},
                              {"axes", {{"Cv", {0.05, 0.2}}, {"H_over_h", {0.75, 2.5}}}},
                              {"seeds", {1, 2, 3}}};
  // Liao-like drum beds that differ in friction alone (the curves' titles must say so).
  const nlohmann::json friction = {
      {"name", "seeds-friction"},
      {"kind", "grid"},
      {"model", {{"restitution", 0.5}}},
      {"scenario", {{"kind", "drum"}, {"D", 0.06}, {"fill", 0.4}, {"Fr", 0.1}}},
      {"run", {{"depth_bins", 4}}},
      {"axes", {{"Cv", {0.02}}, {"friction", {0, 0.5}}}},
      {"seeds", {1, 2}}};
  for (const nlohmann::json& file : {drum, dam, friction}) {
    const auto study = orchestrator::parse_study(file, file.at("name").get<std::string>());
    const orchestrator::RunGraph graph = study->expand(no_external);
    store.register_study(study->definition(), graph);
    for (const orchestrator::RunNode& node : graph.nodes()) {
      const std::uint64_t seed = node.config.seed();
      const double s = static_cast<double>(seed);
      engine::SlurryResult r;
      r.grains = 50;
      r.steps = 100;
      r.converged = true;
      const orchestrator::FinishedRun finished{node, 0.01, 1, study->definition().output, false};
      if (file.at("scenario").at("kind") == "drum") {
        const auto& params = std::get<engine::DrumParams>(node.config.slurry()->scenario);
        r.scenario = "drum";
        r.omega = 1;
        r.Fr = params.Fr;
        r.regime = synthetic_drum_regime(node.config.sim.model.Cv, params.Fr, seed);
        r.drum_metrics.wall_follow = 0.9 - 0.1 * s;
        for (int b = 0; b < 4; ++b) {
          r.depth.depth.push_back(0.005 + 0.01 * b);
          r.depth.velocity.push_back(0.1 * s * (1 - b / 2.0));
          r.depth.count.push_back(seed == 3 && b == 3 ? 0 : 1);
        }
        r.depth.surface_velocity = 0.1 * s;
        r.depth.fluidized_depth = 0.025;
        store.record(finished, orchestrator::DrumResult{r});
      } else {
        const auto& params = std::get<engine::InclineDamParams>(node.config.slurry()->scenario);
        r.scenario = "incline_dam";
        r.surface.froude = 1 + 0.1 * s;
        r.Fr = r.surface.froude;
        r.surface.incoming_height = 0.02;
        r.surface.incoming_speed = 0.5;
        r.surface.dead_zone = seed == 1 && params.H_over_h > 2;
        for (int b = 0; b < 5; ++b) {
          r.surface.x.push_back(0.01 * b);
          r.surface.height.push_back(0.02 * (1 + 0.1 * s * b));
          r.surface.nfs.push_back(1 + 0.1 * s * b);
          r.surface.L_star.push_back(0.25 * b);
          r.surface.speed.push_back(0.5);
          r.surface.local_froude.push_back(1);
        }
        store.record(finished, orchestrator::InclineDamResult{r});
      }
    }
  }
}

}  // namespace sweep::results::testing
