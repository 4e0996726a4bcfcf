// The run-control tables drive a crowd run's and a slurry run's "run" block, the scenario
// tables a drum's and an incline_dam's "scenario" block: every key
// round-trips through the canonical JSON, every key is refused out of its range with its
// JSON path and what is allowed, unknown keys get a suggestion, and the engine's names map
// back to JSON paths.

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "expect_message.hpp"
#include "sweep/orchestrator/config/parameter_table.hpp"
#include "sweep/orchestrator/config/run_config.hpp"
#include "sweep/orchestrator/graph/run_graph.hpp"

namespace sweep::orchestrator {
namespace {

using nlohmann::json;

std::string error_of(const json& run) {
  try {
    parse_run_config(json{{"run", run}}, "t.json");
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

// The "run" object giving `value` to the entry (in its group's object when it has one).
void put(json& run, const RunControlParameter& p, const json& value) {
  if (p.group.empty())
    run[p.key] = value;
  else
    run[p.group][p.key] = value;
}

// A value other than the default, still allowed with every other key at its default.
json other_value(const RunControlParameter& p) {
  const json value = p.get(engine::RunControl{});
  if (p.type == ParameterType::whole) return value.get<int>() + 3;
  return value.get<double>() * 2 + 1;
}

void expect_same(const engine::RunControl& a, const engine::RunControl& b, const char* what) {
  EXPECT_EQ(a.wait_for_steady, b.wait_for_steady) << what;
  for (const RunControlParameter& p : run_control_table())
    EXPECT_EQ(p.get(a), p.get(b)) << what << ": " << p.path;
}

TEST(RunControlTable, EveryEntryIsAKeyWithItsDefaultFromTheEngine) {
  const engine::RunControl defaults;
  const RunConfig parsed = parse_run_config(json::object(), "t.json");
  std::set<std::string> paths;
  for (const RunControlParameter& p : run_control_table()) {
    EXPECT_TRUE(paths.insert(p.path).second) << p.path << " declared twice";
    EXPECT_EQ(find_run_control_parameter(p.engine_name), &p);
    EXPECT_EQ(p.get(parsed.control()), p.get(defaults)) << p.path;
  }
  EXPECT_EQ(run_keys(), run_control_keys(""));
  EXPECT_EQ(run_control_keys("steady_state"),
            (std::vector<std::string>{"min_time", "window", "z", "abs_tol", "max_time"}));
}

// parse -> canonical -> parse gives the same RunControl, every key set away from its default:
// once waiting for a steady state (the rule's keys), once not (a fixed equilibration_time).
TEST(RunControlTable, EveryKeyRoundTripsThroughTheCanonicalJson) {
  json waiting = json::object(), fixed = {{"steady_state", false}};
  for (const RunControlParameter& p : run_control_table()) {
    if (p.path != "equilibration_time") put(waiting, p, other_value(p));
    if (p.group.empty()) put(fixed, p, other_value(p));
  }
  for (const json& run : {waiting, fixed}) {
    const RunConfig first = parse_run_config(json{{"run", run}}, "t.json");
    for (const RunControlParameter& p : run_control_table()) {
      const bool given = p.group.empty()
                             ? run.contains(p.key)
                             : run.at(p.group).is_object() && run.at(p.group).contains(p.key);
      if (given) {
        EXPECT_NE(p.get(first.control()), p.get(engine::RunControl{})) << p.path;
      }
    }
    const json canonical = canonical_json(first);
    const RunConfig second = parse_canonical_config(canonical, "t.json");
    expect_same(first.control(), second.control(), run.dump().c_str());
    EXPECT_EQ(canonical_json(second).dump(), canonical.dump());
  }
  EXPECT_TRUE(parse_run_config(json{{"run", waiting}}, "t.json").control().wait_for_steady);
  EXPECT_FALSE(parse_run_config(json{{"run", fixed}}, "t.json").control().wait_for_steady);
}

// Out of range, with the engine's words of what is allowed; the values are written here, so
// that a new entry without a case fails.
TEST(RunControlTable, EveryEntryRejectsAValueOutOfItsRangeWithItsJsonPath) {
  const std::map<std::string, json> bad = {
      {"sample_interval", 0},     {"steady_state/min_time", -1}, {"steady_state/window", 1},
      {"steady_state/z", 0},      {"steady_state/abs_tol", -1},  {"steady_state/max_time", 10},
      {"equilibration_time", -1}, {"measurement_time", 0.25},    {"profile_bins", 0},
      {"histogram_bins", 0},      {"histogram_range", 0},        {"msd_frames", 1},
      {"frame_interval", -1},
  };
  std::size_t checked = 0;
  for (const RunControlParameter& p : run_control_table()) {
    ASSERT_TRUE(bad.count(p.path)) << "no out-of-range case for " << p.path;
    json run = p.path == "equilibration_time" ? json{{"steady_state", false}} : json::object();
    put(run, p, bad.at(p.path));
    const std::string where = "t.json: /run/" + p.path + ": ";
    const std::string allowed = "must be " + p.allowed;
    const std::string value = bad.at(p.path).dump();
    EXPECT_MESSAGE(error_of(run), where.c_str(), allowed.c_str(), value.c_str());
    ++checked;
  }
  EXPECT_EQ(checked, bad.size());
}

TEST(RunControlTable, WrongTypesAndUnknownKeysAreRefused) {
  for (const RunControlParameter& p : run_control_table()) {
    json run = json::object();
    put(run, p, p.type == ParameterType::whole ? json(1.5) : json("1"));
    const std::string where = "t.json: /run/" + p.path + ": ";
    EXPECT_MESSAGE(error_of(run), where.c_str(), "expected");
  }
  EXPECT_MESSAGE(error_of({{"steady_state", 3}}), "/run/steady_state: expected a JSON object");
  EXPECT_MESSAGE(error_of({{"sample_intervl", 1}}), "/run/sample_intervl: unknown key",
                 "did you mean 'sample_interval'?", "allowed keys: sample_interval, steady_state");
  EXPECT_MESSAGE(error_of({{"steady_state", {{"windw", 3}}}}),
                 "/run/steady_state/windw: unknown key", "did you mean 'window'?",
                 "allowed keys: min_time, window, z, abs_tol, max_time");
}

// Frames change no result: a config that does not ask for them (or asks for none, 0) keeps
// the canonical JSON, so the run id, it had before frame_interval existed.
TEST(RunControlTable, FrameIntervalEntersTheRunIdOnlyWhenSet) {
  const RunConfig plain = parse_run_config(json{{"run", {{"measurement_time", 10}}}}, "t.json");
  const RunConfig none =
      parse_run_config(json{{"run", {{"measurement_time", 10}, {"frame_interval", 0}}}}, "t.json");
  const RunConfig framed = parse_run_config(
      json{{"run", {{"measurement_time", 10}, {"frame_interval", 2.5}}}}, "t.json");
  EXPECT_FALSE(canonical_json(plain).at("run").contains("frame_interval"));
  EXPECT_EQ(canonical_json(none).dump(), canonical_json(plain).dump());
  EXPECT_EQ(run_identity(none, "", std::nullopt), run_identity(plain, "", std::nullopt));
  EXPECT_EQ(canonical_json(framed).at("run").at("frame_interval"), 2.5);
  EXPECT_NE(run_identity(framed, "", std::nullopt), run_identity(plain, "", std::nullopt));
  EXPECT_EQ(parse_run_config(canonical_json(framed), "c").control().frame_interval, 2.5);
}

const char* kDrum = R"({"kind": "drum", "D": 0.1, "fill": 0.5, "rpm": 2.3})";
const char* kDam =
    R"({"kind": "incline_dam", "angle_deg": 35, "flow_height": 0.02, "H_over_h": 1.5})";

RunConfig slurry(const char* scenario, const json& run) {
  return parse_run_config(json{{"scenario", json::parse(scenario)}, {"run", run}}, "t.json");
}

TEST(SlurryControlTable, EveryEntryIsAKeyWithItsDefaultFromTheEngine) {
  const engine::SlurryControl defaults;
  const RunConfig parsed = slurry(kDrum, json::object());
  std::vector<std::string> keys;
  for (const SlurryControlParameter& p : slurry_control_table()) {
    keys.push_back(p.key);
    EXPECT_EQ(p.get(parsed.slurry()->control), p.get(defaults)) << p.key;
  }
  EXPECT_EQ(slurry_run_keys(), keys);
}

// parse -> canonical -> parse: every key away from its default (dt given, or dt_per_contact,
// which the canonical JSON resolves into dt); each scenario keeps its own keys (a drum's
// windows in turns, an incline's in seconds), the steady-state rule's only while it waits.
TEST(SlurryControlTable, EveryKeyRoundTripsThroughTheCanonicalJson) {
  const json drum_given = {{"dt", 2e-5},
                           {"min_turns", 0.3},
                           {"window_turns", 0.3},
                           {"steady_z", 3},
                           {"steady_abs_tol", 0.05},
                           {"max_turns", 3},
                           {"measurement_turns", 2},
                           {"samples_per_turn", 100},
                           {"delta_blocks", 5},
                           {"depth_bins", 12}};
  json fixed = drum_given;
  fixed["steady_state"] = false;
  const json dam_given = {{"dt", 2e-5},
                          {"equilibration_time", 3},
                          {"measurement_time", 2},
                          {"sample_interval", 0.1},
                          {"surface_bins", 50}};
  for (const auto& [scenario, given] :
       {std::pair{kDrum, drum_given}, std::pair{kDrum, fixed}, std::pair{kDam, dam_given}}) {
    json per_contact = given;
    per_contact.erase("dt");
    per_contact["dt_per_contact"] = 40;
    for (const json& run : {given, per_contact}) {
      const RunConfig first = slurry(scenario, run);
      const engine::SlurryControl& c = first.slurry()->control;
      for (const SlurryControlParameter& p : slurry_control_table())
        if (run.contains(p.key)) {
          EXPECT_NE(p.get(c), p.get(engine::SlurryControl{})) << p.key;
        }
      const json canonical = canonical_json(first);
      const RunConfig second = parse_canonical_config(canonical, "t.json");
      for (const SlurryControlParameter& p : slurry_control_table())
        if (p.key != "dt" && !p.canonical(first).is_null()) {  // dt: the time step below
          EXPECT_EQ(p.get(second.slurry()->control), p.get(c)) << p.key << " in " << run.dump();
        }
      EXPECT_EQ(second.sim.time_step(), first.sim.time_step());
      EXPECT_EQ(canonical_json(second).dump(), canonical.dump());
    }
  }
  const json drum_run = canonical_json(slurry(kDrum, drum_given)).at("run");
  const json fixed_run = canonical_json(slurry(kDrum, fixed)).at("run");
  const json dam_run = canonical_json(slurry(kDam, dam_given)).at("run");
  EXPECT_TRUE(drum_run.contains("depth_bins") && !drum_run.contains("surface_bins"));
  EXPECT_TRUE(drum_run.contains("window_turns") && !drum_run.contains("measurement_time"));
  EXPECT_TRUE(fixed_run.contains("min_turns") && !fixed_run.contains("window_turns"));
  EXPECT_TRUE(dam_run.contains("surface_bins") && !dam_run.contains("depth_bins"));
  EXPECT_TRUE(dam_run.contains("measurement_time") && !dam_run.contains("measurement_turns"));
}

TEST(SlurryControlTable, EveryEntryRejectsAValueOutOfItsRangeWithItsJsonPath) {
  const std::map<std::string, json> bad = {
      {"dt", 0.01},
      {"dt_per_contact", 5},
      {"equilibration_time", -2},
      {"measurement_time", 0.01},
      {"sample_interval", 1e-7},
      {"surface_bins", 1},
      {"steady_state", "yes"},
      {"min_turns", -1},
      {"window_turns", 0},
      {"steady_z", 0},
      {"steady_abs_tol", -1},
      {"max_turns", 0.1},
      {"measurement_turns", 0.5},
      {"samples_per_turn", 10},
      {"delta_blocks", 2000},
      {"depth_bins", 1},
      {"frame_interval", -0.5},
      {"crowd_interval", 0},
  };
  std::size_t checked = 0;
  for (const SlurryControlParameter& p : slurry_control_table()) {
    ASSERT_TRUE(bad.count(p.key)) << "no out-of-range case for " << p.key;
    std::string message;
    try {
      slurry(p.scenario == "incline_dam" ? kDam : kDrum, json{{p.key, bad.at(p.key)}});
    } catch (const ConfigError& error) {
      message = error.what();
    }
    const std::string where = "t.json: /run/" + p.key + ": ";
    const std::string allowed =
        p.type == ParameterType::boolean ? "expected true or false" : "must be " + p.allowed;
    EXPECT_MESSAGE(message, where.c_str(), allowed.c_str());
    ++checked;
  }
  EXPECT_EQ(checked, bad.size());
}

// Every scenario key away from its default, parse -> canonical -> parse; then each key out
// of its range, refused with /scenario/<key> and what is allowed.
template <typename Scenario>
void check_scenario_table(const std::vector<ScenarioParameter<Scenario>>& table,
                          const std::vector<json>& scenarios, const json& base,
                          const std::map<std::string, json>& bad) {
  for (const json& scenario : scenarios) {
    const RunConfig first = parse_run_config(json{{"scenario", scenario}}, "t.json");
    const Scenario& a = std::get<Scenario>(first.slurry()->scenario);
    const json canonical = canonical_json(first);
    const RunConfig second = parse_canonical_config(canonical, "t.json");
    const Scenario& b = std::get<Scenario>(second.slurry()->scenario);
    for (const ScenarioParameter<Scenario>& p : table) {
      if (scenario.contains(p.key)) {
        EXPECT_NE(p.get(a), p.get(Scenario{})) << p.key;
      }
      // What the canonical JSON holds parses back to itself (a drum's N derived from fill
      // comes back as that count); a key given comes back as given.
      if (!p.canonical(a, first.sim.model).is_null()) {
        EXPECT_EQ(p.canonical(b, second.sim.model), p.canonical(a, first.sim.model))
            << p.key << " in " << scenario.dump();
        if (scenario.contains(p.key)) {
          EXPECT_EQ(p.get(b), p.get(a)) << p.key << " in " << scenario.dump();
        }
      }
    }
    EXPECT_EQ(canonical_json(second).dump(), canonical.dump());
  }
  std::size_t checked = 0;
  for (const ScenarioParameter<Scenario>& p : table) {
    ASSERT_TRUE(bad.count(p.key)) << "no out-of-range case for " << p.key;
    json scenario = base;
    scenario.merge_patch(bad.at(p.key));
    std::string message;
    try {
      parse_run_config(json{{"scenario", scenario}}, "t.json");
    } catch (const ConfigError& error) {
      message = error.what();
    }
    const std::string where = "t.json: /scenario/" + p.key + ": ";
    const std::string allowed = "must be " + p.allowed;
    EXPECT_MESSAGE(message, where.c_str(), allowed.c_str());
    ++checked;
  }
  EXPECT_EQ(checked, bad.size());
}

TEST(ScenarioTables, DrumKeysRoundTripAndAreRefusedOutOfRange) {
  json by_rpm = json::parse(
      R"({"kind": "drum", "D": 0.1, "fill": 0.4, "packing": 0.7, "rpm": 3,
          "wall_spacing": 0.002, "seed": 7})");
  json by_Fr = by_rpm;
  by_Fr.erase("rpm");
  by_Fr["Fr"] = 0.1;
  json by_N = by_rpm;  // the grains as a count: without fill and packing
  by_N.erase("fill");
  by_N.erase("packing");
  by_N["N"] = 120;
  check_scenario_table(drum_table(), {by_rpm, by_Fr, by_N}, json::parse(kDrum),
                       {{"D", {{"D", 0.01}}},
                        {"fill", {{"fill", 0.95}}},
                        {"packing", {{"packing", 0.95}}},
                        {"N", {{"fill", nullptr}, {"N", 0}}},
                        {"rpm", {{"rpm", 700}}},
                        {"Fr", {{"rpm", nullptr}, {"Fr", 60}}},
                        {"wall_spacing", {{"wall_spacing", 1}}},
                        {"seed", {{"seed", -1}}}});
  std::vector<std::string> keys = {"kind"};
  for (const auto& p : drum_table()) keys.push_back(p.key);
  EXPECT_EQ(scenario_keys("drum"), keys);
}

TEST(ScenarioTables, InclineDamKeysRoundTripAndAreRefusedOutOfRange) {
  const json dam = json::parse(
      R"({"kind": "incline_dam", "angle_deg": 20, "flow_height": 0.03, "release_length": 0.5,
          "run_length": 0.4, "H_over_h": 2, "runout_length": 0.3, "wall_spacing": 0.003,
          "seed": 9, "feed_length": 0.1})");
  check_scenario_table(incline_dam_table(), {dam}, json::parse(kDam),
                       {{"angle_deg", {{"angle_deg", 95}}},
                        {"flow_height", {{"flow_height", 0.001}}},
                        {"release_length", {{"release_length", 0.001}}},
                        {"run_length", {{"run_length", 0.001}}},
                        {"H_over_h", {{"H_over_h", 0}}},
                        {"runout_length", {{"runout_length", 0}}},
                        {"wall_spacing", {{"wall_spacing", -1}}},
                        {"seed", {{"seed", -1}}},
                        {"feed_length", {{"feed_length", 5}}}});
  std::vector<std::string> keys = {"kind"};
  for (const auto& p : incline_dam_table()) keys.push_back(p.key);
  EXPECT_EQ(scenario_keys("incline_dam"), keys);
}

}  // namespace
}  // namespace sweep::orchestrator
