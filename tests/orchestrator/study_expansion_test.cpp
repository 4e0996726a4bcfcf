// Expansion of every study kind into its run graph: counts, edges, order, backward start;
// and run identity (same study -> same run_ids, any change that matters -> new ones).

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "sweep/orchestrator/studies/grid_study.hpp"
#include "sweep/orchestrator/studies/impulse_bisection_study.hpp"
#include "sweep/orchestrator/studies/study_kinds.hpp"

namespace sweep::orchestrator {
namespace {

using nlohmann::json;

json hysteresis_document() {
  return json::parse(R"({
    "name": "h", "kind": "hysteresis",
    "model": {"R_over_d": 5, "kn": 2.8e6},
    "run": {"steady_state": {"min_time": 2, "window": 2, "max_time": 6}, "measurement_time": 2},
    "R_over_d": [4, 5],
    "Cv": {"from": 0.5, "to": 2.5, "step": 1},
    "seeds": [1, 2]
  })");
}

RunGraph expand(const json& document) {
  return parse_study(document, "s.json")->expand({});
}

std::vector<std::string> ids(const RunGraph& graph) {
  std::vector<std::string> out;
  for (const RunNode& n : graph.nodes()) out.push_back(n.run_id);
  return out;
}

TEST(HysteresisExpansion, ForwardChainsThenBackwardFromTheForwardEnd) {
  const RunGraph graph = expand(hysteresis_document());
  // 2 seeds x 2 sizes x 3 Cv x 2 directions.
  ASSERT_EQ(graph.run_count(), 24u);
  EXPECT_EQ(graph.chain_count(), 4u);
  EXPECT_EQ(graph.longest_chain(), 6u);
  const std::vector<std::string> all = ids(graph);
  EXPECT_EQ(std::set<std::string>(all.begin(), all.end()).size(), 24u);

  // The first six nodes: seed 1, R/d = 4, forward up, then backward down.
  const std::vector<double> Cv = {0.5, 1.5, 2.5, 2.5, 1.5, 0.5};
  for (std::size_t i = 0; i < 6; ++i) {
    const RunNode& n = graph.node(i);
    EXPECT_DOUBLE_EQ(n.config.sim.model.Cv, Cv[i]) << i;
    EXPECT_DOUBLE_EQ(n.config.sim.arena.R, 4 * 0.5);
    EXPECT_EQ(n.config.sim.arena.seed, 1u);
    EXPECT_EQ(n.direction, i < 3 ? "forward" : "backward");
    EXPECT_EQ(n.position, static_cast<int>(i % 3));
    if (i == 0)
      EXPECT_FALSE(n.parent);
    else
      EXPECT_EQ(n.parent, i - 1) << "each run starts from the previous one, the backward "
                                    "branch from the forward branch's last state";
  }
  EXPECT_EQ(graph.node(6).config.sim.arena.R, 5 * 0.5);
  EXPECT_FALSE(graph.node(6).parent);
  EXPECT_EQ(graph.node(12).config.sim.arena.seed, 2u);
}

TEST(HysteresisExpansion, FreshBackwardStartAndBackwardAlone) {
  json document = hysteresis_document();
  document["backward_start"] = "fresh";
  document.erase("seeds");
  RunGraph graph = expand(document);
  ASSERT_EQ(graph.run_count(), 12u);
  EXPECT_EQ(graph.chain_count(), 4u);
  EXPECT_FALSE(graph.node(3).parent);
  EXPECT_DOUBLE_EQ(graph.node(3).config.sim.model.Cv, 2.5);

  document["directions"] = {"backward"};
  graph = expand(document);
  ASSERT_EQ(graph.run_count(), 6u);
  EXPECT_EQ(graph.node(0).direction, "backward");
  EXPECT_DOUBLE_EQ(graph.node(0).config.sim.model.Cv, 2.5);
  EXPECT_FALSE(graph.node(0).parent);
  EXPECT_EQ(graph.node(1).parent, 0u);
}

json grid_document() {
  return json::parse(R"({
    "name": "g", "kind": "grid",
    "model": {"R_over_d": 4},
    "run": {"steady_state": false, "equilibration_time": 1, "measurement_time": 1},
    "axes": {"Cv": [0.5, 1, 2], "beta": [0.01, 0.02]}
  })");
}

TEST(GridExpansion, FullProductWithoutEdges) {
  const RunGraph graph = expand(grid_document());
  ASSERT_EQ(graph.run_count(), 6u);
  EXPECT_EQ(graph.chain_count(), 6u);
  EXPECT_EQ(graph.longest_chain(), 1u);
  std::set<std::pair<double, double>> points;
  for (const RunNode& n : graph.nodes())
    points.insert({n.config.sim.model.Cv, n.config.sim.model.beta});
  EXPECT_EQ(points.size(), 6u);
}

TEST(GridExpansion, ChainAlongAnAxisAscendingOrDescending) {
  json document = grid_document();
  document["chain_along"] = "Cv";
  RunGraph graph = expand(document);
  ASSERT_EQ(graph.run_count(), 6u);
  EXPECT_EQ(graph.chain_count(), 2u);  // one chain per beta
  EXPECT_EQ(graph.longest_chain(), 3u);
  for (std::size_t i = 0; i < 6; ++i) {
    const RunNode& n = graph.node(i);
    EXPECT_DOUBLE_EQ(n.config.sim.model.beta, i < 3 ? 0.01 : 0.02);
    const std::vector<double> Cv = {0.5, 1, 2};
    EXPECT_DOUBLE_EQ(n.config.sim.model.Cv, Cv[i % 3]);
    if (i % 3 == 0)
      EXPECT_FALSE(n.parent);
    else
      EXPECT_EQ(n.parent, i - 1);
  }
  document["chain_direction"] = "descending";
  graph = expand(document);
  EXPECT_DOUBLE_EQ(graph.node(0).config.sim.model.Cv, 2);
  EXPECT_DOUBLE_EQ(graph.node(2).config.sim.model.Cv, 0.5);
  EXPECT_EQ(graph.node(2).parent, 1u);
}

TEST(GridExpansion, SizeAxisReplacesTheBaseSize) {
  json document = grid_document();
  document["model"] = {{"R", 3.0}};
  document["axes"] = {{"R_over_d", {4, 6}}};
  const RunGraph graph = expand(document);
  ASSERT_EQ(graph.run_count(), 2u);
  EXPECT_DOUBLE_EQ(graph.node(1).config.sim.arena.R, 3.0);
}

json impulse_document() {
  return json::parse(R"({
    "name": "i", "kind": "impulse_bisection",
    "model": {"R_over_d": 5},
    "run": {"steady_state": {"min_time": 2, "window": 2, "max_time": 6}, "measurement_time": 2},
    "Cv": 1.0,
    "base": {"backward_from_Cv": 4.0},
    "modes": ["dispersed", {"mode": "stripe", "r0_over_R": 0.6}, "centre",
              {"mode": "offcentre", "x0_over_R": 0.4}],
    "u": [1, 2],
    "probe": {"duration": 4, "measure": 1},
    "fraction": {"low": 0, "high": 0.8, "tolerance": 0.1}
  })");
}

TEST(ImpulseExpansion, BaseRunsFirstProbesLater) {
  const auto study = parse_study(impulse_document(), "s.json");
  const RunGraph graph = study->expand({});
  // Forward base (fresh at Cv), backward: fresh at backward_from_Cv, then down to Cv.
  ASSERT_EQ(graph.run_count(), 3u);
  EXPECT_EQ(graph.node(0).direction, "forward");
  EXPECT_DOUBLE_EQ(graph.node(0).config.sim.model.Cv, 1.0);
  EXPECT_DOUBLE_EQ(graph.node(1).config.sim.model.Cv, 4.0);
  EXPECT_EQ(graph.node(2).parent, 1u);
  EXPECT_DOUBLE_EQ(graph.node(2).config.sim.model.Cv, 1.0);
  for (const RunNode& n : graph.nodes()) EXPECT_TRUE(n.state_needed);
  const auto& searches = dynamic_cast<const ImpulseBisectionStudy&>(*study).searches();
  EXPECT_EQ(searches.size(), 2u * 4u * 2u);  // directions x modes x u
  EXPECT_EQ(searches[0].base_run_id, graph.node(0).run_id);
  EXPECT_EQ(searches.back().base_run_id, graph.node(2).run_id);
  EXPECT_EQ(searches[2].key, "forward stripe(r0=0.6) u=1 seed=1");
  const Study::DynamicEstimate estimate = study->dynamic_estimate(graph);
  EXPECT_EQ(estimate.runs, 16u * (2 + 3));  // ends + log2(0.8 / 0.1) bisection steps
}

TEST(ImpulseExpansion, CvPerDirection) {
  json document = impulse_document();
  document["Cv"] = {{"forward", 1.2}, {"backward", 0.9}};
  const RunGraph graph = expand(document);
  EXPECT_DOUBLE_EQ(graph.node(0).config.sim.model.Cv, 1.2);
  EXPECT_DOUBLE_EQ(graph.node(2).config.sim.model.Cv, 0.9);
}

TEST(RunIdentity, SameStudySameIdsAnyRelevantChangeNewIds) {
  const json document = hysteresis_document();
  const std::vector<std::string> original = ids(expand(document));
  EXPECT_EQ(ids(expand(document)), original);

  json renamed = document;  // identity is the run's content, not the study it is in
  renamed["name"] = "other";
  renamed["output"] = {{"msd", false}};
  renamed["description"] = "same runs";
  EXPECT_EQ(ids(expand(renamed)), original);

  json stiffer = document;
  stiffer["model"]["kn"] = 3e6;
  for (const std::string& id : ids(expand(stiffer)))
    EXPECT_EQ(std::count(original.begin(), original.end(), id), 0);

  json longer = document;
  longer["run"]["measurement_time"] = 3;
  for (const std::string& id : ids(expand(longer)))
    EXPECT_EQ(std::count(original.begin(), original.end(), id), 0);

  json reseeded = document;
  reseeded["seeds"] = {1, 3};
  const std::vector<std::string> reseeded_ids = ids(expand(reseeded));
  EXPECT_TRUE(std::equal(original.begin(), original.begin() + 12, reseeded_ids.begin()));
  for (std::size_t i = 12; i < 24; ++i)
    EXPECT_EQ(std::count(original.begin(), original.end(), reseeded_ids[i]), 0);

  // A new last Cv point: the runs before it keep their ids, the backward chain (which now
  // starts from a different state) gets new ones.
  json extended = document;
  extended["Cv"] = {0.5, 1.5, 2.5, 3.5};
  const RunGraph graph = expand(extended);
  EXPECT_EQ(graph.node(0).run_id, original[0]);
  EXPECT_EQ(graph.node(2).run_id, original[2]);
  EXPECT_EQ(std::count(original.begin(), original.end(), graph.node(4).run_id), 0);
}

TEST(ShippedStudies, AllParseAndExpand) {
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(SWEEP_SOURCE_DIR "/studies")) {
    if (entry.path().extension() != ".json") continue;
    ++files;
    const auto study = load_study(entry.path().string());
    EXPECT_EQ(study->definition().name + ".json", entry.path().filename().string());
    EXPECT_FALSE(study->definition().description.empty()) << entry.path();
    EXPECT_GT(study->expand({}).run_count(), 0u) << entry.path();
  }
  EXPECT_EQ(files, 17u);  // 8 crowd studies, 9 slurry ones
  const auto full = load_study(SWEEP_SOURCE_DIR "/studies/hysteresis.json");
  const RunGraph graph = full->expand({});
  EXPECT_EQ(graph.run_count(), 4u * 2u * 10u);  // 4 sizes, 2 coarse branches of 10 Cv each
  // ... refined: every branch's widest gap (2 Pa s) takes 5 bisections to 0.1, + 2 spare.
  EXPECT_EQ(full->dynamic_estimate(graph).runs, 4u * 2u * 7u);
}

TEST(RunIdentity, ParentAndImpulseEnterTheId) {
  const RunConfig config = parse_run_config(json::parse(R"({"model": {"R_over_d": 5}})"), "c");
  const std::string fresh = run_identity(config, "", std::nullopt);
  EXPECT_NE(run_identity(config, "0123456789abcdef", std::nullopt), fresh);
  engine::ImpulseSpec kick;
  kick.fraction = 0.25;
  const std::string kicked = run_identity(config, "0123456789abcdef", kick);
  kick.fraction = 0.5;
  EXPECT_NE(run_identity(config, "0123456789abcdef", kick), kicked);
  EXPECT_EQ(fresh.size(), 16u);
}

}  // namespace
}  // namespace sweep::orchestrator
