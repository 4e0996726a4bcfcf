// Slurry run configs and studies (a "scenario" beside "model" and "run"): parsing, every
// kind of bad scenario input (file, JSON path, what is allowed), grids over Cv and scenario
// keys, run identity; and crowd configs whose canonical JSON and run ids did not change.

#include <gtest/gtest.h>

#include <set>

#include "expect_message.hpp"
#include "scratch_dir.hpp"
#include "sweep/orchestrator/config/content_hash.hpp"
#include "sweep/orchestrator/config/parameter_table.hpp"
#include "sweep/orchestrator/studies/grid_study.hpp"
#include "sweep/orchestrator/studies/study_kinds.hpp"

namespace sweep::orchestrator {
namespace {

using nlohmann::json;

const char* kDrum = R"({
  "scenario": {"kind": "drum", "D": 0.1, "fill": 0.5, "rpm": 2.3},
  "run": {"min_turns": 0.25, "measurement_turns": 1.5}
})";

const char* kDam = R"({
  "model": {"Cv": 0.1},
  "scenario": {"kind": "incline_dam", "angle_deg": 35, "flow_height": 0.02, "H_over_h": 1.5},
  "run": {"equilibration_time": 1, "measurement_time": 1, "surface_bins": 40}
})";

const char* kDrumGrid = R"({
  "name": "drums", "kind": "grid",
  "scenario": {"kind": "drum", "D": 0.1, "fill": 0.5, "rpm": 2.3},
  "run": {"min_turns": 0.25},
  "axes": {"Cv": [0.02, 0.2], "Fr": [0.01, 0.1, 1]}
})";

std::string error_of(const char* base, const char* patch) {
  json config = json::parse(base);
  config.merge_patch(json::parse(patch));
  try {
    if (config.contains("kind"))
      parse_study(config, "studies/s.json");
    else
      parse_run_config(config, "studies/s.json");
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

TEST(SlurryConfig, DrumTakesTheSlurryModelsDefaults) {
  const RunConfig config = parse_run_config(json::parse(kDrum), "drum.json");
  ASSERT_TRUE(config.slurry());
  const engine::ModelParams defaults = engine::slurry_model();
  EXPECT_EQ(config.sim.model.d, defaults.d);
  EXPECT_EQ(config.sim.model.Cv, defaults.Cv);
  EXPECT_EQ(config.sim.model.gy, -9.81);
  const auto& drum = std::get<engine::DrumParams>(config.slurry()->scenario);
  EXPECT_EQ(drum.D, 0.1);
  EXPECT_EQ(drum.rpm, 2.3);
  EXPECT_EQ(config.slurry()->control.measurement_turns, 1.5);
  EXPECT_EQ(config.slurry()->control.steady.min_turns, 0.25);
  EXPECT_TRUE(config.slurry()->control.steady_state);
  EXPECT_EQ(drum.wall_spacing, 0.0);  // the engine's default: touching, d
  EXPECT_EQ(config.particle_count(), drum.grain_count(config.sim.model));
  EXPECT_EQ(config.radius(), 0.05);

  const RunConfig dam = parse_run_config(json::parse(kDam), "dam.json");
  ASSERT_TRUE(dam.slurry());
  EXPECT_EQ(dam.sim.model.Cv, 0.1);
  EXPECT_EQ(std::get<engine::InclineDamParams>(dam.slurry()->scenario).H_over_h, 1.5);
  EXPECT_EQ(dam.slurry()->control.surface_bins, 40);
  EXPECT_FALSE(dam.radius());
  EXPECT_GT(dam.particle_count(), 0) << "an estimate of the released grains, for costs";
}

TEST(SlurryConfig, CanonicalJsonHoldsTheScenarioAndParsesBack) {
  const RunConfig config = parse_run_config(json::parse(kDrum), "drum.json");
  const json canonical = canonical_json(config);
  EXPECT_EQ(canonical.at("scenario").at("kind"), "drum");
  EXPECT_EQ(canonical.at("scenario").at("N"), config.particle_count());
  EXPECT_EQ(canonical_json(parse_canonical_config(canonical, "again")), canonical);
  const json dam = canonical_json(parse_run_config(json::parse(kDam), "dam.json"));
  EXPECT_EQ(canonical_json(parse_canonical_config(dam, "again")), dam);
  // The canonical drum keeps fill and packing beside the count it resolved (the run ids
  // hash all three), which user input may not combine.
  ASSERT_TRUE(canonical.at("scenario").contains("fill"));
  EXPECT_THROW(parse_run_config(canonical, "again"), ConfigError);
  EXPECT_FALSE(dam.at("model").contains("g")) << "the incline's gravity comes from its angle";

  // The grain count given or derived is one run; another speed is another run.
  json explicit_N = json::parse(kDrum);
  explicit_N["scenario"].erase("fill");  // kDrum's fill is the default one
  explicit_N["scenario"]["N"] = config.particle_count();
  const std::string id = run_identity(config, "", std::nullopt);
  EXPECT_EQ(run_identity(parse_run_config(explicit_N, "n"), "", std::nullopt), id);
  json faster = json::parse(kDrum);
  faster["scenario"]["rpm"] = 2.4;
  EXPECT_NE(run_identity(parse_run_config(faster, "f"), "", std::nullopt), id);
  json viscous = json::parse(kDrum);
  viscous["model"]["Cv"] = 0.05;
  EXPECT_NE(run_identity(parse_run_config(viscous, "v"), "", std::nullopt), id);
}

// A drum's windows are in turns, an incline's in seconds: each refuses the other's keys.
TEST(SlurryConfig, EachScenarioKindTakesItsOwnWindows) {
  EXPECT_MESSAGE(error_of(kDrum, R"({"run": {"measurement_time": 5}})"),
                 "studies/s.json: /run/measurement_time: not a key of this scenario (drum)",
                 "measurement_turns");
  EXPECT_MESSAGE(
      error_of(kDam, R"({"run": {"measurement_turns": 2}})"),
      "/run/measurement_turns: not a key of this scenario (incline_dam) but of drum runs");
  EXPECT_MESSAGE(error_of(kDrum, R"({"run": {"measurement_turns": 0.5}})"),
                 "/run/measurement_turns: measurement_turns = 0.5: must be >= 1");
  EXPECT_MESSAGE(error_of(kDrum, R"({"run": {"steady_state": 1}})"),
                 "/run/steady_state: expected true or false");
  const RunConfig fixed = parse_run_config(json::parse(R"({"scenario": {"kind": "drum", "rpm": 2.3},
        "run": {"steady_state": false, "min_turns": 1}})"),
                                           "f.json");
  const json run = canonical_json(fixed).at("run");
  EXPECT_FALSE(fixed.slurry()->control.steady_state);
  EXPECT_EQ(run.at("min_turns"), 1.0);
  EXPECT_FALSE(run.contains("window_turns")) << "the rule's keys only while it waits";
  EXPECT_FALSE(run.contains("measurement_time")) << "the incline's keys stay out";
  const json dam = canonical_json(parse_run_config(json::parse(kDam), "dam.json")).at("run");
  EXPECT_FALSE(dam.contains("measurement_turns"));
  EXPECT_EQ(dam.at("measurement_time"), 1.0);
}

// The grain contact law's keys: slurries only, out of the canonical JSON while off.
TEST(SlurryConfig, FrictionAndRestitutionAreSlurryKeysOffByDefault) {
  const json plain = canonical_json(parse_run_config(json::parse(kDrum), "d.json"));
  for (const char* key : {"restitution", "friction", "wall_friction", "kt_over_kn"})
    EXPECT_FALSE(plain.at("model").contains(key)) << key;
  json rough = json::parse(kDrum);
  rough["model"] = {{"friction", 0.4}, {"restitution", 0.6}};
  const RunConfig config = parse_run_config(rough, "r.json");
  EXPECT_EQ(config.sim.model.friction, 0.4);
  EXPECT_EQ(config.sim.model.restitution, 0.6);
  const json model = canonical_json(config).at("model");
  EXPECT_EQ(model.at("friction"), 0.4);
  EXPECT_EQ(model.at("restitution"), 0.6);
  EXPECT_NEAR(model.at("kt_over_kn").get<double>(), 2.0 / 7, 1e-15);
  EXPECT_FALSE(model.contains("wall_friction")) << "as friction";
  EXPECT_NE(run_identity(config, "", std::nullopt),
            run_identity(parse_run_config(json::parse(kDrum), "d.json"), "", std::nullopt));
  EXPECT_MESSAGE(error_of(kDrum, R"({"model": {"restitution": 1.5}})"),
                 "/model/restitution: restitution = 1.5: must be in (0, 1]");
  // A crowd has no such keys.
  try {
    parse_run_config(json{{"model", {{"friction", 0.3}}}}, "c.json");
    ADD_FAILURE() << "a crowd took friction";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("/model/friction: unknown key"), std::string::npos)
        << error.what();
  }
}

// The second clock is opt-in for slurries: run.crowd_interval 1 (the exact engine) by
// default and out of the canonical JSON there, so that exact runs keep their ids; refused
// with the grain contact law, which runs in the exact engine only.
TEST(SlurryConfig, CrowdIntervalIsOptInAndLeftOutAtOne) {
  const auto column = [](const RunConfig& config) {
    for (const Parameter& p : parameter_table())
      if (p.name == "crowd_interval") return p.column(config);
    ADD_FAILURE() << "no crowd_interval column";
    return ColumnValue{};
  };
  const RunConfig plain = parse_run_config(json::parse(kDrum), "d.json");
  EXPECT_EQ(plain.slurry()->control.crowd_interval, 1);
  EXPECT_FALSE(canonical_json(plain).at("run").contains("crowd_interval"));
  EXPECT_TRUE(std::holds_alternative<std::monostate>(column(plain))) << "NULL: exact";
  json one = json::parse(kDrum);
  one["run"]["crowd_interval"] = 1;
  const std::string id = run_identity(plain, "", std::nullopt);
  EXPECT_EQ(run_identity(parse_run_config(one, "one.json"), "", std::nullopt), id);
  for (const char* base : {kDrum, kDam}) {
    json held = json::parse(base);
    held["run"]["crowd_interval"] = 20;
    const RunConfig config = parse_run_config(held, "k.json");
    EXPECT_EQ(config.slurry()->control.crowd_interval, 20);
    const json canonical = canonical_json(config);
    EXPECT_EQ(canonical.at("run").at("crowd_interval"), 20);
    EXPECT_EQ(canonical_json(parse_canonical_config(canonical, "again")), canonical);
    EXPECT_EQ(std::get<std::int64_t>(column(config)), 20);
  }
  json held = json::parse(kDrum);
  held["run"]["crowd_interval"] = 20;
  EXPECT_NE(run_identity(parse_run_config(held, "k.json"), "", std::nullopt), id);
  EXPECT_MESSAGE(error_of(kDrum, R"({"run": {"crowd_interval": 0}})"),
                 "/run/crowd_interval: = 0: must be a whole number in [1, 100000]");
  EXPECT_MESSAGE(error_of(kDrum, R"({"run": {"crowd_interval": 20}, "model": {"friction": 0.3}})"),
                 "/run/crowd_interval: crowd_interval = 20: must be 1 with damped or frictional "
                 "grains");
  EXPECT_MESSAGE(
      error_of(kDrum, R"({"run": {"crowd_interval": 20}, "model": {"restitution": 0.5}})"),
      "/run/crowd_interval: crowd_interval = 20: must be 1 with damped or frictional grains");
  EXPECT_EQ(error_of(kDrum, R"({"run": {"crowd_interval": 1}, "model": {"friction": 0.3}})"), "");
  // At most a tenth of the fluid's relaxation time m/(Cv d), 1.6 ms at 20 Pa s.
  EXPECT_MESSAGE(error_of(kDrum, R"({"run": {"crowd_interval": 20}, "model": {"Cv": 20}})"),
                 "/run/crowd_interval: crowd_interval = 20: must hold v_c for at most 0.1 of the "
                 "fluid's relaxation time m/(Cv d) = 0.00163625 s, so at most 3 here");
  // A study's runs take it from its run block, and so does --set run.crowd_interval=20.
  json grid = json::parse(kDrumGrid);
  grid["run"]["crowd_interval"] = 20;
  const RunGraph graph = parse_study(grid, "s.json")->expand({});
  ASSERT_GT(graph.run_count(), 0u);
  for (const RunNode& node : graph.nodes())
    EXPECT_EQ(node.config.slurry()->control.crowd_interval, 20);
}

TEST(SlurryConfig, TheScenarioTypeSaysTheKind) {
  const RunConfig drum = parse_run_config(json::parse(kDrum), "d.json");
  const RunConfig dam = parse_run_config(json::parse(kDam), "i.json");
  const RunConfig crowd = parse_run_config(json::object(), "c.json");
  EXPECT_EQ(drum.kind(), ScenarioKind::drum);
  EXPECT_EQ(dam.kind(), ScenarioKind::incline_dam);
  EXPECT_EQ(crowd.kind(), ScenarioKind::crowd);
  for (ScenarioKind kind : {ScenarioKind::crowd, ScenarioKind::drum, ScenarioKind::incline_dam})
    EXPECT_EQ(scenario_kind_named(scenario_kind_name(kind)), kind);
  EXPECT_EQ(scenario_kind_name(drum.kind()), engine::scenario_name(drum.slurry()->scenario));
  EXPECT_FALSE(scenario_kind_named("Drum"));
  // Size, place and seed from the scenario, not from an arena.
  EXPECT_EQ(drum.radius(), 0.05);
  EXPECT_EQ(crowd.radius(), crowd.sim.arena.R);
  EXPECT_EQ(crowd.particle_count(), crowd.sim.arena.agent_count());
  EXPECT_EQ(drum.seed(), std::get<engine::DrumParams>(drum.slurry()->scenario).seed);
  EXPECT_THROW(drum.control(), std::bad_variant_access);
}

TEST(SlurryConfig, CrowdConfigsKeepTheirCanonicalJsonAndRunIds) {
  // Pinned from the code before slurries existed: the ids of exact crowd runs must not
  // change (the default crowd_interval 20 gives new ids on purpose).
  const RunConfig config = parse_run_config(json::parse(R"({
    "model": {"R_over_d": 6, "Cv": 10, "beta": 0.02, "seed": 3, "crowd_interval": 1},
    "run": {"sample_interval": 0.5, "steady_state": {"min_time": 10, "window": 5, "max_time": 40},
            "measurement_time": 15}})"),
                                            "crowd.json");
  EXPECT_FALSE(config.slurry());
  const json canonical = canonical_json(config);
  EXPECT_EQ(canonical.dump(),
            R"({"model":{"Cv":10.0,"N":113,"R":3.0,"alpha":0.0,"beta":0.02,"d":0.5,)"
            R"("dt":0.0005141637906354431,"eta":1.0,"g":[0.0,0.0],"h":2.5,"kn":2800000.0,)"
            R"("m":60.0,"seed":3,"skin":0.1,"v0":0.1,"wall_spacing":0.25,)"
            R"("walls_in_average":true},"run":{"equilibration_time":0.0,"histogram_bins":40,)"
            R"("histogram_range":3.0,"measurement_time":15.0,"msd_frames":256,)"
            R"("profile_bins":20,"sample_interval":0.5,"steady_state":{"abs_tol":0.01,)"
            R"("max_time":40.0,"min_time":10.0,"window":5.0,"z":2.0}}})");
  EXPECT_EQ(content_hash(canonical), "652b742e4cdddb12");
  // The run id of that config with the engine of that time; the identity's layout holds.
  const json identity = {{"config", canonical},
                         {"parent", nullptr},
                         {"impulse", nullptr},
                         {"engine", "sweep-engine 0.1.0, checkpoint v1, physics v1"}};
  EXPECT_EQ(content_hash(identity), "1007013a2b90f08c");
  json now = identity;
  now["engine"] = engine_version();
  EXPECT_EQ(run_identity(config, "", std::nullopt), content_hash(now));
}

TEST(SlurryConfig, BadScenarioInputNamesThePathAndWhatIsAllowed) {
  EXPECT_EQ(error_of(kDrum, "{}"), "");
  EXPECT_EQ(error_of(kDam, "{}"), "");
  EXPECT_MESSAGE(error_of(kDrum, R"({"scenario": 3})"),
                 "studies/s.json: /scenario: expected a JSON object");
  EXPECT_MESSAGE(error_of(kDrum, R"({"scenario": {"kind": null}})"),
                 "/scenario/kind: missing; allowed values: drum, incline_dam");
  EXPECT_MESSAGE(error_of(kDrum, R"({"scenario": {"kind": "drun"}})"),
                 "/scenario/kind: unknown scenario \"drun\" (did you mean \"drum\"?)");
  EXPECT_MESSAGE(error_of(kDrum, R"({"scenario": {"kind": 1}})"),
                 "/scenario/kind: expected a string");
  EXPECT_MESSAGE(error_of(kDrum, R"({"scenario": {"rmp": 2}})"),
                 "/scenario/rmp: unknown key 'rmp' (did you mean 'rpm'?)", "allowed keys: kind, D");
  EXPECT_MESSAGE(error_of(kDrum, R"({"scenario": {"fil": 0.3}})"), "(did you mean 'fill'?)");
  EXPECT_MESSAGE(error_of(kDrum, R"({"scenario": {"H_over_h": 1}})"),
                 "/scenario/H_over_h: unknown key");
  EXPECT_MESSAGE(error_of(kDrum, R"({"scenario": {"rpm": "fast"}})"),
                 "/scenario/rpm: expected a number, got string");
  EXPECT_MESSAGE(error_of(kDrum, R"({"scenario": {"rpm": -1}})"),
                 "/scenario/rpm: = -1: must be > 0");
  EXPECT_MESSAGE(error_of(kDrum, R"({"scenario": {"Fr": 0.1}})"),
                 "/scenario/Fr: give either 'rpm' or 'Fr', not both");
  EXPECT_MESSAGE(error_of(kDrum, R"({"scenario": {"rpm": null}})"),
                 "/scenario/rpm: missing: give the drum's speed as 'rpm'");
  EXPECT_MESSAGE(error_of(kDrum, R"({"scenario": {"fill": null, "N": 2.5}})"),
                 "/scenario/N: expected a whole number");
  // The grains as N or as fill (with packing), as the speed is rpm or Fr: N would win.
  EXPECT_MESSAGE(error_of(kDrum, R"({"scenario": {"N": 100}})"),
                 "studies/s.json: /scenario/N: give the grains either as 'N' (a count >= 1) or "
                 "as 'fill' (with 'packing'), not both: N = 100 would set the count and fill = "
                 "0.5 be ignored");
  EXPECT_MESSAGE(error_of(kDrum, R"({"scenario": {"fill": null, "packing": 0.8, "N": 100}})"),
                 "/scenario/N: give the grains either as 'N'", "packing = 0.8 be ignored");
  EXPECT_EQ(error_of(kDrum, R"({"scenario": {"fill": null, "N": 100}})"), "");
  EXPECT_MESSAGE(error_of(kDrum, R"({"scenario": {"seed": -1}})"),
                 "/scenario/seed: = -1: must be >= 0");
  EXPECT_MESSAGE(error_of(kDrum, R"({"scenario": {"fill": 5}})"), "/scenario/fill: fill = 5");
  EXPECT_MESSAGE(error_of(kDrum, R"({"scenario": {"D": -0.2}})"), "/scenario/D: D = -0.2");
  EXPECT_MESSAGE(error_of(kDam, R"({"scenario": {"angle_deg": "35"}})"),
                 "/scenario/angle_deg: expected a number");
  EXPECT_MESSAGE(error_of(kDam, R"({"scenario": {"angle_deg": 95}})"), "/scenario/angle_deg:");
  EXPECT_MESSAGE(error_of(kDam, R"({"scenario": {"H_over_h": -1}})"), "/scenario/H_over_h:");
  EXPECT_MESSAGE(error_of(kDam, R"({"scenario": {"rpm": 2}})"), "/scenario/rpm: unknown key",
                 "allowed keys: kind, angle_deg");
  EXPECT_MESSAGE(error_of(kDam, R"({"model": {"g": [0, -9.81]}})"),
                 "/model/g:", "tilted by /scenario/angle_deg");
  EXPECT_MESSAGE(error_of(kDrum, R"({"model": {"R_over_d": 5}})"), "/model/R_over_d: unknown key",
                 "allowed keys: d, m, kn");
  EXPECT_MESSAGE(error_of(kDrum, R"({"model": {"Cv": -1}})"), "/model/Cv: Cv = -1");
  EXPECT_MESSAGE(error_of(kDrum, R"({"run": {"depth_bin": 3}})"),
                 "/run/depth_bin: unknown key 'depth_bin' (did you mean 'depth_bins'?)");
  EXPECT_MESSAGE(error_of(kDrum, R"({"run": {"steady": false}})"),
                 "/run/steady: unknown key 'steady'", "steady_state");
  EXPECT_MESSAGE(error_of(kDrum, R"({"run": {"depth_bins": 0}})"),
                 "/run/depth_bins: = 0: must be >= 1");
  EXPECT_MESSAGE(error_of(kDrum, R"({"run": {"dt": 0.01, "dt_per_contact": 20}})"),
                 "/run/dt_per_contact: give either");
  EXPECT_MESSAGE(error_of(kDrum, R"({"run": {"dt": 0.01}})"), "/run/dt:");
}

TEST(SlurryConfig, BadSlurryStudies) {
  EXPECT_EQ(error_of(kDrumGrid, "{}"), "");
  EXPECT_MESSAGE(error_of(kDrumGrid, R"({"axes": {"rpn": [1, 2]}})"),
                 "/axes/rpn: unknown axis 'rpn' (did you mean 'rpm'?)", "drum grid", "Cv");
  EXPECT_MESSAGE(error_of(kDrumGrid, R"({"axes": {"R_over_d": [4]}})"),
                 "/axes/R_over_d: unknown axis");
  EXPECT_MESSAGE(error_of(kDrumGrid, R"({"axes": {"fill": [0.5, 1.5]}})"),
                 "/axes/fill: fill = 1.5");
  EXPECT_MESSAGE(error_of(kDrumGrid, R"({"axes": {"Fr": [0.1, -1]}})"), "/axes/Fr: = -1");
  // A swept N over a base fill, or a swept fill over a base N: refused, not N winning.
  EXPECT_MESSAGE(error_of(kDrumGrid, R"({"axes": {"N": [100, 200]}})"), "studies/s.json: /axes/N",
                 "give the grains either as 'N'");
  EXPECT_MESSAGE(
      error_of(kDrumGrid, R"({"scenario": {"fill": null, "N": 100}, "axes": {"fill": [0.3]}})"),
      "studies/s.json: /scenario/N: give the grains either as 'N'", "fill = 0.3");
  EXPECT_MESSAGE(error_of(kDrumGrid, R"({"chain_along": "Cv"})"), "/chain_along: slurry runs");
  EXPECT_MESSAGE(
      error_of(kDrumGrid, R"({"kind": "hysteresis", "axes": null, "R_over_d": [4], "Cv": [1]})"),
      "/scenario: a slurry scenario is studied with \"kind\": \"grid\"");
}

TEST(SlurryConfig, CvByFroudeGridExpands) {
  json document = json::parse(kDrumGrid);
  document["seeds"] = {1, 2};
  const RunGraph graph = parse_study(document, "g.json")->expand({});
  ASSERT_EQ(graph.run_count(), 12u);  // 2 seeds x 2 Cv x 3 Fr
  EXPECT_EQ(graph.chain_count(), 12u);
  std::set<std::string> ids;
  for (const RunNode& node : graph.nodes()) {
    ids.insert(node.run_id);
    ASSERT_TRUE(node.config.slurry());
    const auto& drum = std::get<engine::DrumParams>(node.config.slurry()->scenario);
    EXPECT_EQ(drum.rpm, 0) << "a swept Fr replaces the base's rpm";
    EXPECT_GT(drum.Fr, 0);
  }
  EXPECT_EQ(ids.size(), 12u);
  const RunNode& first = graph.node(0);
  EXPECT_EQ(first.config.sim.model.Cv, 0.02);
  EXPECT_EQ(std::get<engine::DrumParams>(first.config.slurry()->scenario).Fr, 0.01);
  EXPECT_EQ(first.point, "Cv=0.02 Fr=0.01");
  EXPECT_EQ(std::get<engine::DrumParams>(graph.node(6).config.slurry()->scenario).seed, 2u);
  EXPECT_EQ(graph.node(5).config.sim.model.Cv, 0.2);
  EXPECT_EQ(std::get<engine::DrumParams>(graph.node(5).config.slurry()->scenario).Fr, 1);
}

}  // namespace
}  // namespace sweep::orchestrator
