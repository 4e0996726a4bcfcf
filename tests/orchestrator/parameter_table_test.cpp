// The parameter table drives parsing: every entry is accepted, rejected with a wrong type
// and out of its range (file, JSON path, what is allowed); the spellings per d; the
// canonical JSON (the run id's input) of existing configs is unchanged, crowd and slurry;
// crowd_interval in the model block and as a grid axis.

#include "sweep/orchestrator/config/parameter_table.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "expect_message.hpp"
#include "sweep/orchestrator/config/content_hash.hpp"
#include "sweep/orchestrator/config/run_config.hpp"
#include "sweep/orchestrator/graph/run_graph.hpp"
#include "sweep/orchestrator/studies/grid_study.hpp"
#include "sweep/orchestrator/studies/study_kinds.hpp"

namespace sweep::orchestrator {
namespace {

using nlohmann::json;

// A crowd's config with `model`; for a slurry-only key (the grain contact law's), a drum's.
json config_with(const Parameter& p, const json& model) {
  json config = {{"model", model}};
  if (!p.crowd) config["scenario"] = {{"kind", "drum"}, {"rpm", 2.3}};
  return config;
}

std::string error_of_config(const json& config) {
  try {
    parse_run_config(config, "t.json");
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

std::string error_of(const json& model) {
  return error_of_config(json{{"model", model}});
}

TEST(ParameterTable, EveryKeyIsAModelKeyWithItsDefaultFromTheEngine) {
  const engine::SimulationParams defaults;
  const RunConfig parsed = parse_run_config(json::object(), "t.json");
  std::set<std::string> names;
  for (const Parameter& p : parameter_table()) {
    EXPECT_TRUE(names.insert(p.name).second) << p.name << " declared twice";
    EXPECT_EQ(find_parameter(p.name), &p);
    if (!p.per_d.empty()) {
      EXPECT_EQ(find_parameter(p.per_d), &p);
    }
    EXPECT_EQ(p.get(parsed.sim), p.get(defaults)) << p.name;
    EXPECT_TRUE(p.crowd || p.slurry) << p.name << " is in no model block";
  }
  // A crowd's keys; the grain contact law's are a slurry's only.
  EXPECT_EQ(model_keys(), parameter_keys([](const Parameter& p) { return p.crowd; }));
  EXPECT_EQ(std::find(model_keys().begin(), model_keys().end(), "friction"), model_keys().end());
  EXPECT_NE(std::find(model_keys().begin(), model_keys().end(), "crowd_interval"),
            model_keys().end());
}

TEST(ParameterTable, EveryEntryParsesAValueOfItsType) {
  for (const Parameter& p : parameter_table()) {
    const engine::SimulationParams defaults;
    json value = p.get(defaults);
    if (p.name == "N") value = 100;    // the default 0 means "from density"
    if (p.name == "dt") value = 1e-4;  // the default 0 means "from dt_per_contact"
    if (p.name == "density") continue;
    const json config = config_with(p, {{p.name, value}});
    EXPECT_EQ(error_of_config(config), "") << p.name;
    EXPECT_EQ(p.get(parse_run_config(config, "t.json").sim), value) << p.name;
  }
}

TEST(ParameterTable, EveryEntryRejectsAValueOfAnotherType) {
  const std::map<ParameterType, json> wrong = {{ParameterType::real, "1"},
                                               {ParameterType::whole, 1.5},
                                               {ParameterType::boolean, 1},
                                               {ParameterType::vector2, json::array({1})}};
  for (const Parameter& p : parameter_table()) {
    const std::string where = "t.json: /model/" + p.name + ": ";
    const std::string value = wrong.at(p.type).dump();
    EXPECT_MESSAGE(error_of_config(config_with(p, {{p.name, wrong.at(p.type)}})), where.c_str(),
                   "expected", value.c_str());
  }
}

// Out of range, with the words of what is allowed; written here, not read from the table,
// so that a wrong range in the table fails.
TEST(ParameterTable, EveryEntryRejectsAValueOutOfItsRange) {
  struct Bad {
    json value;
    const char* allowed;
  };
  const std::map<std::string, Bad> bad = {
      {"d", {0, "must be > 0 m"}},
      {"m", {0, "must be > 0 kg"}},
      {"kn", {-1, "must be > 0 N/m"}},
      {"alpha", {-1, "must be >= 0 1/s"}},
      {"beta", {-0.5, "must be >= 0 m/s^2"}},
      {"Cv", {-1, "must be >= 0 Pa s"}},
      {"eta", {701, "must be in [0, 700]"}},
      {"h", {0.1, "must be >= d = 0.5 m"}},
      {"R", {0.2, "must be >= d"}},
      {"N", {0, "= 0: must be >= 1"}},
      {"density", {-1, "must be > 0 agents/m^2"}},
      {"wall_spacing", {0.6, "must be in (0, d] m"}},
      {"v0", {-1, "must be >= 0 m/s"}},
      {"seed", {-1, "= -1: must be >= 0"}},
      {"dt", {-1, "= -1: must be > 0 s"}},
      {"dt_per_contact", {5, "must be >= 10"}},
      {"skin", {0, "must be in (0, h] m"}},
      {"crowd_interval", {0, "= 0: must be a whole number in [1, 100000] steps"}},
      {"restitution", {1.5, "must be in (0, 1]"}},
      {"friction", {-0.1, "must be >= 0"}},
      {"kt_over_kn", {0, "must be in (0, 10]"}},
  };
  std::size_t checked = 0;
  for (const Parameter& p : parameter_table()) {
    if (p.type == ParameterType::boolean || p.type == ParameterType::vector2) continue;
    if (p.name == "wall_friction") continue;  // every finite value means something (< 0: mu)
    ASSERT_TRUE(bad.count(p.name)) << "no out-of-range case for " << p.name;
    const Bad& b = bad.at(p.name);
    const std::string where = "t.json: /model/" + p.name + ": ";
    EXPECT_MESSAGE(error_of_config(config_with(p, {{p.name, b.value}})), where.c_str(), b.allowed);
    ++checked;
  }
  EXPECT_EQ(checked, bad.size());
}

TEST(ParameterTable, PerDSpellingsScaleWithD) {
  const RunConfig config =
      parse_run_config(json{{"model", {{"d", 0.4}, {"R_over_d", 10}, {"h_over_d", 3}}}}, "t.json");
  EXPECT_DOUBLE_EQ(config.sim.arena.R, 4.0);
  EXPECT_DOUBLE_EQ(config.sim.model.h, 1.2);
  // h left out: 5 d, as the engine's defaults (h = 2.5 m at d = 0.5 m).
  EXPECT_DOUBLE_EQ(parse_run_config(json{{"model", {{"d", 0.4}}}}, "t.json").sim.model.h, 2.0);
  for (const auto& [a, b] : std::vector<std::pair<std::string, std::string>>{
           {"R", "R_over_d"}, {"h", "h_over_d"}, {"N", "density"}, {"dt", "dt_per_contact"}}) {
    EXPECT_EQ(alternative_parameter_key(a), b);
    EXPECT_EQ(alternative_parameter_key(b), a);
    const std::string where = "/model/" + b;
    EXPECT_MESSAGE(error_of({{a, 1}, {b, 1}}), where.c_str(), "not both");
  }
}

TEST(ParameterTable, CrowdIntervalIsANumericsParameter) {
  const RunConfig plain = parse_run_config(json::object(), "t.json");
  EXPECT_EQ(plain.sim.crowd_interval, engine::SimulationParams{}.crowd_interval);
  const RunConfig one = parse_run_config(json{{"model", {{"crowd_interval", 1}}}}, "t.json");
  const RunConfig four = parse_run_config(json{{"model", {{"crowd_interval", 4}}}}, "t.json");
  EXPECT_EQ(four.sim.crowd_interval, 4);
  // In the canonical JSON only when not 1: exact runs keep their ids; the default (20) is in.
  EXPECT_FALSE(canonical_json(one).at("model").contains("crowd_interval"));
  EXPECT_EQ(canonical_json(plain).at("model").at("crowd_interval"), 20);
  EXPECT_EQ(canonical_json(four).at("model").at("crowd_interval"), 4);
  EXPECT_NE(run_identity(four, "", std::nullopt), run_identity(plain, "", std::nullopt));
  EXPECT_EQ(parse_run_config(canonical_json(four), "c").sim.crowd_interval, 4);
  EXPECT_MESSAGE(error_of({{"crowd_interval", 2.5}}),
                 "t.json: /model/crowd_interval: ", "expected a whole number in [1, 100000] steps",
                 "2.5");
  EXPECT_MESSAGE(error_of({{"crowd_interval", 100001}}), "t.json: /model/crowd_interval: ",
                 "= 100001: must be a whole number in [1, 100000] steps");
  EXPECT_MESSAGE(error_of({{"crowd_interval", "2"}}), "/model/crowd_interval: ", "\"2\"");
}

TEST(ParameterTable, CrowdIntervalIsAGridAxis) {
  json grid = json::parse(R"({"name": "g", "kind": "grid", "model": {"R_over_d": 4},
                              "axes": {"crowd_interval": [1, 5]}})");
  const RunGraph graph = parse_study(grid, "studies/g.json")->expand({});
  ASSERT_EQ(graph.size(), 2u);
  EXPECT_EQ(graph.node(0).config.sim.crowd_interval, 1);
  EXPECT_EQ(graph.node(1).config.sim.crowd_interval, 5);
  grid["axes"]["crowd_interval"] = {1, 0};
  try {
    parse_study(grid, "studies/g.json");
    ADD_FAILURE() << "crowd_interval 0 accepted";
  } catch (const ConfigError& error) {
    EXPECT_MESSAGE(error.what(), "studies/g.json: /axes/crowd_interval",
                   "must be a whole number in [1, 100000] steps");
  }
}

TEST(ParameterTable, ColumnsFollowTheTable) {
  const RunConfig config =
      parse_run_config(json{{"model", {{"R_over_d", 8}, {"crowd_interval", 3}}}}, "t.json");
  std::map<std::string, ColumnValue> columns;
  for (const auto& [name, value] : parameter_columns(config)) columns[name] = value;
  EXPECT_EQ(parameter_column_names().size(), columns.size());
  EXPECT_EQ(std::get<double>(columns.at("Cv")), config.sim.model.Cv);
  EXPECT_EQ(std::get<double>(columns.at("R_over_d")), 8.0);
  EXPECT_EQ(std::get<std::int64_t>(columns.at("crowd_interval")), 3);
  EXPECT_EQ(std::get<double>(columns.at("dt")), config.sim.time_step());
}

// Canonical JSON and ids of slurry runs, pinned when the slurry walls became touching (spacing
// d) and a drum's windows turns (which changed every slurry run id on purpose; the ids of
// before were pinned here from the code before the parameter table).
TEST(ParameterTable, SlurryConfigsKeepTheirCanonicalJsonAndIds) {
  const RunConfig drum = parse_run_config(json::parse(R"({
    "model": {"Cv": 0.2},
    "scenario": {"kind": "drum", "D": 0.1, "fill": 0.5, "rpm": 2.3},
    "run": {"min_turns": 0.25, "measurement_turns": 2}})"),
                                          "drum.json");
  EXPECT_EQ(
      canonical_json(drum).dump(),
      R"({"model":{"Cv":0.2,"alpha":0.0,"beta":0.0,"d":0.005,"eta":1.0,"g":[0.0,-9.81],"h":0.025,"kn")"
      R"(:1000.0,"m":0.00016362461737446838,"walls_in_average":true},"run":{"delta_blocks":10,"depth_)"
      R"(bins":30,"dt":4.4929253329061893e-05,"max_turns":4.0,"measurement_turns":2.0,"min_turns":0.2)"
      R"(5,"samples_per_turn":200,"steady_abs_tol":0.02,"steady_state":true,"steady_z":2.0,"window_tu)"
      R"(rns":0.25},"scenario":{"D":0.1,"N":164,"fill":0.5,"kind":"drum","packing":0.82,"rpm":2.3,"se)"
      R"(ed":1,"wall_spacing":0.005}})");
  EXPECT_EQ(content_hash(canonical_json(drum)), "05270a9e1b900604");
  const RunConfig dam = parse_run_config(json::parse(R"({
    "model": {"Cv": 0.1, "h_over_d": 4},
    "scenario": {"kind": "incline_dam", "angle_deg": 35, "flow_height": 0.02, "H_over_h": 1.5},
    "run": {"equilibration_time": 1, "measurement_time": 1, "surface_bins": 40}})"),
                                         "dam.json");
  EXPECT_EQ(
      canonical_json(dam).dump(),
      R"({"model":{"Cv":0.1,"alpha":0.0,"beta":0.0,"d":0.005,"eta":1.0,"h":0.02,"kn":1000.0,"m":0.000)"
      R"(16362461737446838,"walls_in_average":true},"run":{"dt":4.4929253329061893e-05,"equilibration)"
      R"(_time":1.0,"measurement_time":1.0,"sample_interval":0.05,"surface_bins":40},"scenario":{"H_o)"
      R"(ver_h":1.5,"angle_deg":35.0,"flow_height":0.02,"kind":"incline_dam","release_length":1.0,"ru)"
      R"(n_length":1.0,"runout_length":0.5,"seed":1,"wall_spacing":0.005}})");
  EXPECT_EQ(content_hash(canonical_json(dam)), "f3a73b428aa75f00");
  // Their run ids; the identity's layout holds.
  const auto id = [](const RunConfig& config, const std::string& engine) {
    return content_hash({{"config", canonical_json(config)},
                         {"parent", nullptr},
                         {"impulse", nullptr},
                         {"engine", engine}});
  };
  EXPECT_EQ(run_identity(drum, "", std::nullopt), id(drum, engine_version()));
  EXPECT_EQ(run_identity(dam, "", std::nullopt), id(dam, engine_version()));
}

}  // namespace
}  // namespace sweep::orchestrator
