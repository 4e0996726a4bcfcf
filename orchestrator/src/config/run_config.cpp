#include "sweep/orchestrator/config/run_config.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sweep/orchestrator/config/parameter_table.hpp"

namespace sweep::orchestrator {
namespace {

using nlohmann::json;

std::string type_name(const json& value) {
  return value.type_name();
}

double number_at(const json& object, const std::string& key, double fallback,
                 const std::string& file, const std::string& path) {
  if (!object.contains(key)) return fallback;
  const json& value = object.at(key);
  if (!value.is_number())
    fail(file, join_path(path, key),
         std::string("expected a number, got ") + type_name(value) + " " + value.dump());
  const double x = value.get<double>();
  if (!std::isfinite(x)) fail(file, join_path(path, key), "must be a finite number");
  return x == 0 ? 0.0 : x;  // -0.0 is 0: one physics, one run id
}

bool bool_at(const json& object, const std::string& key, bool fallback, const std::string& file,
             const std::string& path) {
  if (!object.contains(key)) return fallback;
  const json& value = object.at(key);
  if (!value.is_boolean())
    fail(file, join_path(path, key),
         std::string("expected true or false, got ") + type_name(value) + " " + value.dump());
  return value.get<bool>();
}

// A whole number within [min_whole, max_whole] (the range is named when the upper bound is
// below INT32_MAX).
std::int64_t whole_at(std::int64_t min_whole, std::int64_t max_whole, const std::string& unit,
                      const json& value, const std::string& file, const std::string& key_path) {
  const bool bounded = max_whole < INT32_MAX;
  std::ostringstream range_text;
  range_text << '[' << min_whole << ", " << max_whole << ']';
  if (!unit.empty()) range_text << ' ' << unit;
  const std::string range = range_text.str();
  if (!value.is_number() || std::floor(value.get<double>()) != value.get<double>())
    fail(file, key_path,
         std::string("expected a whole number") + (bounded ? " in " + range : "") + ", got " +
             type_name(value) + " " + value.dump());
  // An integer is compared as one: beyond 2^53 a double would round it into range.
  const auto out_of_range = [&] {
    if (value.is_number_unsigned())
      return value.get<std::uint64_t>() > static_cast<std::uint64_t>(max_whole) ||
             (min_whole > 0 && value.get<std::uint64_t>() < static_cast<std::uint64_t>(min_whole));
    if (value.is_number_integer())
      return value.get<std::int64_t>() < min_whole || value.get<std::int64_t>() > max_whole;
    return false;
  };
  if (out_of_range()) {
    if (bounded) fail(file, key_path, "= " + value.dump() + ": must be a whole number in " + range);
    fail(file, key_path,
         "= " + value.dump() + ": must be >= " + std::to_string(min_whole) +
             " and <= " + std::to_string(max_whole));
  }
  if (value.is_number_integer()) return value.get<std::int64_t>();
  const double x = value.get<double>();
  if (bounded && (x < static_cast<double>(min_whole) || x > static_cast<double>(max_whole)))
    fail(file, key_path, "= " + value.dump() + ": must be a whole number in " + range);
  if (x < static_cast<double>(min_whole))
    fail(file, key_path, "= " + value.dump() + ": must be >= " + std::to_string(min_whole));
  if (x > static_cast<double>(max_whole))
    fail(file, key_path, "= " + value.dump() + ": must be <= " + std::to_string(max_whole));
  return static_cast<std::int64_t>(x);
}

std::int64_t whole_at(const Parameter& p, const json& value, const std::string& file,
                      const std::string& key_path) {
  return whole_at(p.min_whole, p.max_whole, p.unit, value, file, key_path);
}

void require_object(const json& value, const std::string& file, const std::string& path) {
  if (!value.is_object())
    fail(file, path, std::string("expected a JSON object, got ") + type_name(value));
}

void reject_both(const json& object, const std::string& a, const std::string& b,
                 const std::string& file, const std::string& path) {
  if (object.contains(a) && object.contains(b))
    fail(file, join_path(path, b), "give either '" + a + "' or '" + b + "', not both");
}

// Reads the parameter table's keys found in `j` into `sim`; a key left out keeps the value
// `sim` holds (the engine struct's default), scaled with d where the table says so.
void parse_parameters(const json& j, bool slurry, engine::SimulationParams& sim,
                      const std::string& file, const std::string& path) {
  const engine::SimulationParams defaults = sim;
  for (const Parameter& p : parameter_table()) {
    if (slurry ? !p.slurry : !p.crowd) continue;
    if (!p.per_d.empty()) reject_both(j, p.name, p.per_d, file, path);
    if (!p.exclusive_with.empty()) reject_both(j, p.name, p.exclusive_with, file, path);
    if (!p.per_d.empty() && j.contains(p.per_d)) {
      p.set(sim, json(number_at(j, p.per_d, 0, file, path) * sim.model.d));
      continue;
    }
    if (!j.contains(p.name)) {
      if (p.default_scales_with_d)
        p.set(sim, json(p.get(defaults).get<double>() / defaults.model.d * sim.model.d));
      continue;
    }
    const json& value = j.at(p.name);
    const std::string key_path = join_path(path, p.name);
    switch (p.type) {
      case ParameterType::real: {
        const double x = number_at(j, p.name, 0, file, path);
        if (p.positive_when_given && x <= 0)
          fail(file, key_path, "= " + value.dump() + ": must be > 0 " + p.unit);
        p.set(sim, json(x));
        break;
      }
      case ParameterType::whole:
        p.set(sim, json(whole_at(p, value, file, key_path)));
        break;
      case ParameterType::boolean:
        p.set(sim, json(bool_at(j, p.name, false, file, path)));
        break;
      case ParameterType::vector2:
        if (!value.is_array() || value.size() != 2 || !value[0].is_number() ||
            !value[1].is_number())
          fail(file, key_path, "expected [gx, gy] in " + p.unit + ", got " + value.dump());
        p.set(sim, value);
        break;
    }
  }
}

// Reads a crowd run's "run" block with the run-control table. The one special case:
// "steady_state" is false (a fixed equilibration) or an object of the rule's keys
// (waiting; true is refused, the docs name no such value); "equilibration_time" without
// "steady_state" means not waiting.
engine::RunControl parse_run(const json& j, const std::string& file, const std::string& path) {
  engine::RunControl c;
  const std::string steady_path = join_path(path, "steady_state");
  bool steady_read = false;
  const json* steady = nullptr;  // the rule's object, when given as one
  for (const RunControlParameter& p : run_control_table()) {
    if (!p.group.empty() && !steady_read) {
      steady_read = true;
      if (j.contains(p.group)) {
        const json& s = j.at(p.group);
        if (s.is_boolean()) {
          if (s.get<bool>())
            fail(file, steady_path,
                 "= true: give the rule as an object ({} for its defaults: min_time 20, "
                 "window 20, z 2, abs_tol 0.01, max_time 500) or false for a fixed "
                 "equilibration_time");
          c.wait_for_steady = false;
        } else {
          require_object(s, file, steady_path);
          reject_unknown_keys(s, run_control_keys(p.group), file, steady_path);
          steady = &s;
        }
      }
    }
    const json* object = p.group.empty() ? &j : steady;
    if (object == nullptr || !object->contains(p.key)) continue;
    const std::string object_path = p.group.empty() ? path : steady_path;
    if (p.type == ParameterType::whole)
      p.set(c, json(whole_at(p.min_whole, p.max_whole, "", object->at(p.key), file,
                             join_path(object_path, p.key))));
    else
      p.set(c, json(number_at(*object, p.key, 0, file, object_path)));
  }
  if (j.contains("equilibration_time") && !j.contains("steady_state")) c.wait_for_steady = false;
  return c;
}

// ---- slurry runs ----

// Kept apart from the crowd's ModelParams parsing: another default set (slurry_model()) and
// no arena; "g" is the drum's gravity, while the incline's comes from its angle.
engine::ModelParams parse_slurry_model(const json& j, const std::string& file,
                                       const std::string& path, bool gravity_allowed) {
  if (j.contains("g") && !gravity_allowed)
    fail(file, join_path(path, "g"),
         "an incline_dam run's gravity is |g| = 9.81 m/s^2 tilted by /scenario/angle_deg; "
         "leave 'g' out");
  engine::SimulationParams sim;
  sim.model = engine::slurry_model();
  parse_parameters(j, true, sim, file, path);
  return sim.model;
}

std::string scenario_kind(const json& scenario, const std::string& file, const std::string& path) {
  const std::string kind_path = join_path(path, "kind");
  if (!scenario.contains("kind"))
    fail(file, kind_path, "missing; allowed values: drum, incline_dam");
  const json& kind = scenario.at("kind");
  if (!kind.is_string())
    fail(file, kind_path, "expected a string (drum, incline_dam), got " + kind.dump());
  const std::string name = kind.get<std::string>();
  if (std::find(scenario_kinds().begin(), scenario_kinds().end(), name) == scenario_kinds().end()) {
    const std::string near = closest_key(name, scenario_kinds());
    fail(file, kind_path,
         "unknown scenario \"" + name + "\"" +
             (near.empty() ? "" : " (did you mean \"" + near + "\"?)") +
             "; allowed values: drum, incline_dam");
  }
  return name;
}

// Reads the scenario table's keys found in `j` ("kind" is read before).
template <typename Scenario>
Scenario parse_scenario(const std::vector<ScenarioParameter<Scenario>>& table, const json& j,
                        const std::string& file, const std::string& path) {
  Scenario scenario;
  for (const ScenarioParameter<Scenario>& p : table) {
    if (!p.exclusive_with.empty()) reject_both(j, p.key, p.exclusive_with, file, path);
    if (!j.contains(p.key)) continue;
    const std::string key_path = join_path(path, p.key);
    if (p.type == ParameterType::whole) {
      p.set(scenario, json(whole_at(p.min_whole, p.max_whole, "", j.at(p.key), file, key_path)));
      continue;
    }
    const double x = number_at(j, p.key, 0, file, path);
    if (p.positive_when_given && x <= 0)
      fail(file, key_path,
           "= " + j.at(p.key).dump() + ": must be > 0" + (p.unit.empty() ? "" : " " + p.unit));
    p.set(scenario, json(x));
  }
  return scenario;
}

// The drum's table, and the two rules beside it: its speed is given, as rpm or as Fr; its
// grains as N or as fill (with packing), not both (N would win and fill say nothing). A
// canonical config keeps fill and packing beside the resolved N (run ids hash them).
engine::DrumParams parse_drum(const json& j, const std::string& file, const std::string& path,
                              bool canonical) {
  if (!j.contains("rpm") && !j.contains("Fr"))
    fail(file, join_path(path, "rpm"),
         "missing: give the drum's speed as 'rpm' [rev/min] or as the Froude number 'Fr' = "
         "omega^2 (D/2) / |g|");
  if (!canonical && j.contains("N"))
    for (const char* other : {"fill", "packing"})
      if (j.contains(other))
        fail(file, join_path(path, "N"),
             "give the grains either as 'N' (a count >= 1) or as 'fill' (with 'packing'), not "
             "both: N = " +
                 j.at("N").dump() + " would set the count and " + other + " = " +
                 j.at(other).dump() + " be ignored");
  return parse_scenario(drum_table(), j, file, path);
}

engine::InclineDamParams parse_dam(const json& j, const std::string& file,
                                   const std::string& path) {
  return parse_scenario(incline_dam_table(), j, file, path);
}

template <typename Scenario>
json canonical_scenario(const std::vector<ScenarioParameter<Scenario>>& table,
                        const Scenario& scenario, const engine::ModelParams& model,
                        ScenarioKind kind) {
  json object = {{"kind", scenario_kind_name(kind)}};
  for (const ScenarioParameter<Scenario>& p : table)
    if (json value = p.canonical(scenario, model); !value.is_null())
      object[p.key] = std::move(value);
  return object;
}

// Reads a slurry run's "run" block with the slurry run-control table; a key of the other
// scenario kind (a drum's turns, the incline's seconds) is refused.
engine::SlurryControl parse_slurry_run(const json& j, const std::string& kind,
                                       const std::string& file, const std::string& path) {
  engine::SlurryControl c;
  for (const SlurryControlParameter& p : slurry_control_table()) {
    if (!p.exclusive_with.empty()) reject_both(j, p.key, p.exclusive_with, file, path);
    if (!j.contains(p.key)) continue;
    const std::string key_path = join_path(path, p.key);
    if (!p.scenario.empty() && p.scenario != kind)
      fail(file, key_path,
           "not a key of this scenario (" + kind + ") but of " + p.scenario +
               " runs: a drum's windows are in turns (min_turns, measurement_turns, ...), an "
               "incline_dam's in seconds (equilibration_time, measurement_time)");
    if (p.type != ParameterType::real) {
      p.set(c, p.type == ParameterType::whole
                   ? json(whole_at(p.min_whole, p.max_whole, "", j.at(p.key), file, key_path))
                   : json(bool_at(j, p.key, false, file, path)));
      continue;
    }
    const double x = number_at(j, p.key, 0, file, path);
    if (p.positive_when_given && x <= 0)
      fail(file, key_path, "= " + j.at(p.key).dump() + ": must be > 0 " + p.unit);
    p.set(c, json(x));
  }
  return c;
}

// The engine names the parameter it rejects ("fill", maybe "drum.fill"); point at the key.
std::string slurry_key_path(std::string parameter, const std::string& kind,
                            const std::string& json_path) {
  if (const std::size_t dot = parameter.rfind('.'); dot != std::string::npos)
    parameter = parameter.substr(dot + 1);
  const auto has = [&](const std::vector<std::string>& keys) {
    return std::find(keys.begin(), keys.end(), parameter) != keys.end();
  };
  if (has(scenario_keys(kind))) return join_path(json_path, "scenario/" + parameter);
  if (parameter == "omega" || parameter == "wall_omega")
    return join_path(json_path, "scenario/rpm");
  if (has(slurry_run_keys())) return join_path(json_path, "run/" + parameter);
  return join_path(json_path, "model/" + parameter);
}

RunConfig parse_slurry_config(const json& model_j, const json& run_j, const json& scenario_j,
                              const std::string& file, const std::string& json_path,
                              bool canonical) {
  const std::string model_path = join_path(json_path, "model");
  const std::string run_path = join_path(json_path, "run");
  const std::string scenario_path = join_path(json_path, "scenario");
  require_object(scenario_j, file, scenario_path);
  const std::string kind = scenario_kind(scenario_j, file, scenario_path);
  reject_unknown_keys(scenario_j, scenario_keys(kind), file, scenario_path);
  reject_unknown_keys(model_j, slurry_model_keys(), file, model_path);
  reject_unknown_keys(run_j, slurry_run_keys(), file, run_path);

  RunConfig result;
  const bool drum = scenario_kind_named(kind) == ScenarioKind::drum;
  engine::ModelParams model = parse_slurry_model(model_j, file, model_path, drum);
  SlurryConfig slurry;
  slurry.control = parse_slurry_run(run_j, kind, file, run_path);
  try {
    engine::validate(model);
    if (drum) {
      const engine::DrumParams params = parse_drum(scenario_j, file, scenario_path, canonical);
      engine::validate(params, model);
      slurry.scenario = params;
    } else {
      const engine::InclineDamParams dam = parse_dam(scenario_j, file, scenario_path);
      engine::validate(dam, model);
      slurry.scenario = dam;
    }
    engine::validate(slurry.control, model);
  } catch (const engine::ParameterError& error) {
    throw ConfigError(file + ": " + slurry_key_path(error.parameter(), kind, json_path) + ": " +
                      error.what());
  }
  result.sim.model = model;
  result.sim.dt = slurry.control.dt;
  result.sim.dt_per_contact = slurry.control.dt_per_contact;
  result.scenario = slurry;
  return result;
}

json canonical_slurry_json(const RunConfig& config) {
  const engine::ModelParams& m = config.sim.model;
  json model = json::object();
  for (const Parameter& p : parameter_table())
    if (p.slurry && p.type != ParameterType::vector2)
      if (json value = p.canonical(config.sim); !value.is_null()) model[p.name] = std::move(value);
  json run = json::object();
  for (const SlurryControlParameter& p : slurry_control_table())
    if (json value = p.canonical(config); !value.is_null()) run[p.key] = std::move(value);
  json scenario;
  if (const auto* drum = std::get_if<engine::DrumParams>(&config.slurry()->scenario)) {
    model["g"] = {m.gx, m.gy};
    scenario = canonical_scenario(drum_table(), *drum, m, ScenarioKind::drum);
  } else {
    scenario = canonical_scenario(incline_dam_table(),
                                  std::get<engine::InclineDamParams>(config.slurry()->scenario), m,
                                  ScenarioKind::incline_dam);
  }
  return {{"model", model}, {"scenario", scenario}, {"run", run}};
}

// Engine messages read "name = value: allowed"; map the name back to the JSON key.
std::string json_key_of_parameter(const std::string& parameter) {
  if (const RunControlParameter* p = find_run_control_parameter(parameter)) return "run/" + p->path;
  return "model/" + parameter;
}

}  // namespace

const std::vector<std::string>& model_keys() {
  static const std::vector<std::string> keys =
      parameter_keys([](const Parameter& p) { return p.crowd; });
  return keys;
}

const std::vector<std::string>& run_keys() {
  static const std::vector<std::string> keys = run_control_keys("");
  return keys;
}

const std::vector<std::string>& slurry_model_keys() {
  static const std::vector<std::string> keys =
      parameter_keys([](const Parameter& p) { return p.slurry; });
  return keys;
}

const std::vector<std::string>& slurry_run_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const SlurryControlParameter& p : slurry_control_table()) k.push_back(p.key);
    return k;
  }();
  return keys;
}

const std::vector<std::string>& scenario_kinds() {
  static const std::vector<std::string> kinds = {scenario_kind_name(ScenarioKind::drum),
                                                 scenario_kind_name(ScenarioKind::incline_dam)};
  return kinds;
}

const std::vector<std::string>& scenario_keys(const std::string& kind) {
  const auto keys_of = [](const auto& table) {
    std::vector<std::string> keys = {"kind"};
    for (const auto& p : table) keys.push_back(p.key);
    return keys;
  };
  static const std::vector<std::string> drum = keys_of(drum_table());
  static const std::vector<std::string> dam = keys_of(incline_dam_table());
  return scenario_kind_named(kind) == ScenarioKind::drum ? drum : dam;
}

int slurry_grain_count(const engine::ModelParams& model, const SlurryConfig& slurry) {
  if (const auto* drum = std::get_if<engine::DrumParams>(&slurry.scenario))
    return drum->grain_count(model);
  const auto& dam = std::get<engine::InclineDamParams>(slurry.scenario);
  const double grain_area = M_PI * model.d * model.d / 4;
  return std::max(
      1, static_cast<int>(std::lround(0.82 * dam.flow_height * dam.release_length / grain_area)));
}

std::optional<ScenarioKind> scenario_kind_named(const std::string& name) {
  for (ScenarioKind kind : {ScenarioKind::crowd, ScenarioKind::drum, ScenarioKind::incline_dam})
    if (scenario_kind_name(kind) == name) return kind;
  return std::nullopt;
}

std::string scenario_kind_name(ScenarioKind kind) {
  switch (kind) {
    case ScenarioKind::drum:
      return "drum";
    case ScenarioKind::incline_dam:
      return "incline_dam";
    case ScenarioKind::crowd:
      break;
  }
  return "";
}

ScenarioKind RunConfig::kind() const {
  const SlurryConfig* s = slurry();
  if (!s) return ScenarioKind::crowd;
  return std::holds_alternative<engine::DrumParams>(s->scenario) ? ScenarioKind::drum
                                                                 : ScenarioKind::incline_dam;
}

int RunConfig::particle_count() const {
  if (const SlurryConfig* s = slurry()) return slurry_grain_count(sim.model, *s);
  return sim.arena.agent_count();
}

std::optional<double> RunConfig::radius() const {
  const SlurryConfig* s = slurry();
  if (!s) return sim.arena.R;
  if (const auto* drum = std::get_if<engine::DrumParams>(&s->scenario)) return drum->D / 2;
  return std::nullopt;
}

std::uint64_t RunConfig::seed() const {
  const SlurryConfig* s = slurry();
  if (!s) return sim.arena.seed;
  return std::visit([](const auto& scenario) { return scenario.seed; }, s->scenario);
}

namespace {

RunConfig parse_config(const json& config, const std::string& file, const std::string& json_path,
                       bool canonical) {
  require_object(config, file, json_path);
  reject_unknown_keys(config, {"model", "run", "scenario", "description"}, file, json_path);
  RunConfig result;
  const json empty = json::object();
  const json& model = config.contains("model") ? config.at("model") : empty;
  const json& run = config.contains("run") ? config.at("run") : empty;
  const std::string model_path = join_path(json_path, "model");
  const std::string run_path = join_path(json_path, "run");
  require_object(model, file, model_path);
  require_object(run, file, run_path);
  if (config.contains("scenario"))
    return parse_slurry_config(model, run, config.at("scenario"), file, json_path, canonical);
  reject_unknown_keys(model, model_keys(), file, model_path);
  reject_unknown_keys(run, run_keys(), file, run_path);
  parse_parameters(model, false, result.sim, file, model_path);
  result.scenario = CrowdScenario{parse_run(run, file, run_path)};
  try {
    engine::validate(result.sim);
    engine::validate(result.control());
  } catch (const engine::ParameterError& error) {
    throw ConfigError(file + ": " + join_path(json_path, json_key_of_parameter(error.parameter())) +
                      ": " + error.what());
  }
  return result;
}

}  // namespace

RunConfig parse_run_config(const json& config, const std::string& file,
                           const std::string& json_path) {
  return parse_config(config, file, json_path, false);
}

RunConfig parse_canonical_config(const json& config, const std::string& file,
                                 const std::string& json_path) {
  return parse_config(config, file, json_path, true);
}

RunConfig load_run_config(const std::string& file) {
  return parse_run_config(read_json_file(file), file);
}

json canonical_json(const RunConfig& config) {
  if (config.is_slurry()) return canonical_slurry_json(config);
  const engine::SimulationParams& s = config.sim;
  const engine::RunControl& c = config.control();
  // nlohmann::json objects keep keys sorted, so dump() is canonical.
  json model = json::object();
  for (const Parameter& p : parameter_table())
    if (json value = p.canonical(s); p.crowd && !value.is_null()) model[p.name] = std::move(value);
  json run = json::object();
  for (const RunControlParameter& p : run_control_table()) {
    if (p.group.empty()) {
      if (json value = p.canonical(c); !value.is_null()) run[p.key] = std::move(value);
    } else if (c.wait_for_steady)
      run[p.group][p.key] = p.canonical(c);
    else
      run[p.group] = false;
  }
  return {{"model", model}, {"run", run}};
}

}  // namespace sweep::orchestrator
