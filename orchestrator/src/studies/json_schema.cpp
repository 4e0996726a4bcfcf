#include "sweep/orchestrator/studies/json_schema.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "sweep/orchestrator/config/parameter_schema.hpp"
#include "sweep/orchestrator/config/parameter_table.hpp"
#include "sweep/orchestrator/config/run_config.hpp"
#include "sweep/orchestrator/studies/grid_study.hpp"
#include "sweep/orchestrator/studies/study.hpp"
#include "sweep/orchestrator/studies/study_kinds.hpp"

namespace sweep::orchestrator {
namespace {

using json = nlohmann::json;

// One key's schema: its type, the engine's bounds (parameter_schema.hpp), its default (the
// engine struct's, left out where it is outside the bounds: 0 for "derived"), and a
// description: what it is [unit]; what is allowed.
json typed(ParameterType type, std::int64_t min_whole, std::int64_t max_whole,
           const std::string& unit, const std::string& allowed, const KeySchema* key,
           const json& default_value) {
  json s;
  switch (type) {
    case ParameterType::real:
      s = {{"type", "number"}};
      break;
    case ParameterType::whole:
      s = {{"type", "integer"}, {"minimum", min_whole}, {"maximum", max_whole}};
      break;
    case ParameterType::boolean:
      s = {{"type", "boolean"}};
      break;
    case ParameterType::vector2:
      s = {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 2}, {"maxItems", 2}};
      break;
  }
  const bool whole = type == ParameterType::whole;
  const auto number = [whole](double x) {
    return whole ? json(static_cast<std::int64_t>(x)) : json(x);
  };
  if (key && key->minimum) {
    const double lo = whole ? std::max<double>(*key->minimum, min_whole) : *key->minimum;
    if (key->exclusive_minimum) {
      s.erase("minimum");
      s["exclusiveMinimum"] = number(lo);
    } else {
      s["minimum"] = number(lo);
    }
  }
  if (key && key->maximum) {
    const double hi = whole ? std::min<double>(*key->maximum, max_whole) : *key->maximum;
    if (key->exclusive_maximum) {
      s.erase("maximum");
      s["exclusiveMaximum"] = number(hi);
    } else {
      s["maximum"] = number(hi);
    }
  }
  if (!default_value.is_null()) {
    bool inside = true;
    if (default_value.is_number()) {
      const double x = default_value.get<double>();
      if (key && key->minimum)
        inside = inside && (key->exclusive_minimum ? x > *key->minimum : x >= *key->minimum);
      if (key && key->maximum)
        inside = inside && (key->exclusive_maximum ? x < *key->maximum : x <= *key->maximum);
      if (whole) inside = inside && x >= min_whole && x <= max_whole;
    }
    if (inside) s["default"] = default_value;
  }
  if (key && !key->relative.empty()) {
    json bounds = json::object();
    for (const auto& [keyword, expression] : key->relative) bounds[keyword] = expression;
    s["x-sweep-relative-bound"] = std::move(bounds);
  }
  std::string text = key ? key->description : "";
  if (!unit.empty()) text += (text.empty() ? "[" : " [") + unit + "]";
  const std::string range = key && !key->range.empty() ? key->range : allowed;
  if (!range.empty()) text += (text.empty() ? "" : "; ") + range;
  if (!text.empty()) s["description"] = text;
  return s;
}

json closed_object(json properties) {
  return {
      {"type", "object"}, {"properties", std::move(properties)}, {"additionalProperties", false}};
}

json model_schema() {
  const engine::SimulationParams defaults;
  json properties = json::object();
  for (const Parameter& p : parameter_table()) {
    const json value = p.get(defaults);
    properties[p.name] = typed(p.type, p.min_whole, p.max_whole, p.unit, p.allowed,
                               key_schema("model", p.name), value);
    if (!p.per_d.empty())
      properties[p.per_d] =
          typed(p.type, p.min_whole, p.max_whole, "", "", key_schema("model", p.per_d),
                value.is_number() ? json(value.get<double>() / defaults.model.d) : json());
  }
  // What the relative bounds resolve a key left out to: h follows d; a slurry's defaults.
  for (const Parameter& p : parameter_table())
    if (p.default_scales_with_d)
      properties[p.name]["x-sweep-default-per-d"] =
          p.get(defaults).get<double>() / defaults.model.d;
  engine::SimulationParams slurry;
  slurry.model = engine::slurry_model();
  json slurry_defaults = json::object();
  for (const Parameter& p : parameter_table())
    if (p.slurry && p.type == ParameterType::real && !p.default_scales_with_d)
      slurry_defaults[p.name] = p.get(slurry);
  json s = closed_object(std::move(properties));
  s["description"] =
      "The model's parameters (docs/model.md, \"Notation and units\"); defaults are a crowd "
      "run's (a slurry run's differ: the same table, x-sweep-slurry-defaults).";
  s["x-sweep-slurry-defaults"] = std::move(slurry_defaults);
  return s;
}

json crowd_run_schema() {
  const engine::RunControl defaults;
  json own = json::object(), steady = json::object();
  for (const RunControlParameter& p : run_control_table()) {
    json& target = p.group.empty() ? own : steady;
    target[p.key] = typed(p.type, p.min_whole, p.max_whole, p.unit, p.allowed,
                          key_schema(p.group.empty() ? "run" : p.group, p.key), p.get(defaults));
  }
  own["steady_state"] = {
      {"description",
       "false (a fixed equilibration_time), or the rule's keys ({} for its defaults)"},
      {"default", json::object()},
      {"anyOf", json::array({{{"const", false}}, closed_object(steady)})}};
  json s = closed_object(std::move(own));
  s["title"] = "crowd run";
  return s;
}

json slurry_run_schema() {
  const engine::SlurryControl defaults;
  json properties = json::object();
  for (const SlurryControlParameter& p : slurry_control_table())
    properties[p.key] = typed(p.type, p.min_whole, p.max_whole, p.unit, p.allowed,
                              key_schema("slurry_run", p.key), p.get(defaults));
  json s = closed_object(std::move(properties));
  s["title"] = "slurry run";
  return s;
}

template <typename Scenario>
json scenario_kind_schema(const std::string& kind,
                          const std::vector<ScenarioParameter<Scenario>>& table) {
  const Scenario defaults{};
  json properties = {{"kind", {{"const", kind}}}};
  for (const ScenarioParameter<Scenario>& p : table)
    properties[p.key] = typed(p.type, p.min_whole, p.max_whole, p.unit, p.allowed,
                              key_schema(kind, p.key), p.get(defaults));
  json s = closed_object(std::move(properties));
  s["required"] = {"kind"};
  s["title"] = kind;
  return s;
}

json scenario_schema() {
  return {{"description", "A slurry scenario: a rotating drum or an incline with a dam"},
          {"oneOf", json::array({scenario_kind_schema("drum", drum_table()),
                                 scenario_kind_schema("incline_dam", incline_dam_table())})}};
}

// The schemas a run config and a study share, under $defs.
json shared_defs() {
  const json range = {{"type", "object"},
                      {"properties",
                       {{"from", {{"type", "number"}}},
                        {"to", {{"type", "number"}}},
                        {"step", {{"type", "number"}}},
                        {"count", {{"type", "integer"}, {"minimum", 1}}},
                        {"scale", {{"enum", {"linear", "log"}}}}}},
                      {"required", {"from", "to"}},
                      {"additionalProperties", false}};
  return {
      {"model", model_schema()},
      {"crowd_run", crowd_run_schema()},
      {"slurry_run", slurry_run_schema()},
      {"scenario", scenario_schema()},
      {"range", range},
      {"value_list",
       {{"description",
         "A number, a range {from, to, step} or {from, to, count, scale}, or a list of "
         "numbers and ranges"},
        {"anyOf", json::array({{{"type", "number"}},
                               {{"$ref", "#/$defs/range"}},
                               {{"type", "array"},
                                {"minItems", 1},
                                {"items",
                                 {{"anyOf", json::array({{{"type", "number"}},
                                                         {{"$ref", "#/$defs/range"}}})}}}}})}}}};
}

json run_block_ref() {
  return {
      {"anyOf", json::array({{{"$ref", "#/$defs/crowd_run"}}, {{"$ref", "#/$defs/slurry_run"}}})}};
}

json string_enum(const std::vector<std::string>& values) {
  return {{"type", "string"}, {"enum", values}};
}

// Each study key's schema; keys a kind's own parser checks in depth are only typed here.
json study_key_schema(const std::string& key) {
  const json direction = string_enum({"forward", "backward"});
  if (key == "name")
    return {{"type", "string"}, {"description", "The study's name in the database"}};
  if (key == "kind") return string_enum(study_kinds());
  if (key == "description") return {{"type", "string"}};
  if (key == "model") return {{"$ref", "#/$defs/model"}};
  if (key == "run") return run_block_ref();
  if (key == "scenario") return {{"$ref", "#/$defs/scenario"}};
  if (key == "seeds")
    return {{"type", "array"}, {"minItems", 1}, {"items", {{"type", "integer"}, {"minimum", 0}}}};
  if (key == "output") {
    json flags = json::object();
    for (const char* flag : {"samples", "profiles", "histograms", "msd", "final_states"})
      flags[flag] = {{"type", "boolean"}};
    return closed_object(flags);
  }
  if (key == "R_over_d" || key == "R" || key == "u") return {{"$ref", "#/$defs/value_list"}};
  if (key == "directions") return {{"type", "array"}, {"minItems", 1}, {"items", direction}};
  if (key == "axes") {
    std::vector<std::string> axes = GridStudy::axis_keys();
    const auto add = [&axes](const std::string& axis) {
      if (std::find(axes.begin(), axes.end(), axis) == axes.end()) axes.push_back(axis);
    };
    for (const std::string& axis : GridStudy::slurry_model_axis_keys()) add(axis);
    for (const std::string& kind : scenario_kinds())
      for (const std::string& axis : GridStudy::scenario_axis_keys(kind)) add(axis);
    return {{"type", "object"},
            {"minProperties", 1},
            {"propertyNames", {{"enum", axes}}},
            {"additionalProperties", {{"$ref", "#/$defs/value_list"}}}};
  }
  if (key == "chain_along") return string_enum(GridStudy::chainable_keys());
  if (key == "chain_direction") {
    json s = string_enum({"ascending", "descending"});
    s["default"] = "ascending";
    s["description"] = "order along the chain_along axis";
    return s;
  }
  if (key == "backward_start") {
    json s = string_enum({"forward_end", "fresh"});
    s["default"] = "forward_end";
    s["description"] =
        "the backward branch's first run starts from the forward branch's last state, or fresh";
    return s;
  }
  if (key == "probe" || key == "fraction" || key == "base") return {{"type", "object"}};
  if (key == "modes") return {{"type", "array"}};
  if (key == "verify_bracket") return {{"type", "boolean"}};
  if (key == "refine") {
    json refine = closed_object({{"to", {{"type", "number"}, {"exclusiveMinimum", 0}}},
                                 {"rule", {{"enum", json::array({"jump", "half_height"})}}}});
    refine["required"] = {"to"};
    return refine;
  }
  return json::object();  // Cv: a value list (hysteresis) or one per direction (impulse)
}

}  // namespace

json study_file_schema() {
  json properties = json::object();
  std::vector<json> per_kind;
  for (const std::string& key : common_study_keys()) properties[key] = study_key_schema(key);
  for (const StudyKind& kind : study_kind_registry()) {
    std::vector<std::string> names = common_study_keys();
    for (const std::string& key : kind.keys()) {
      names.push_back(key);
      if (!properties.contains(key)) properties[key] = study_key_schema(key);
    }
    per_kind.push_back({{"if", {{"properties", {{"kind", {{"const", kind.name}}}}}}},
                        {"then", {{"propertyNames", {{"enum", names}}}}}});
  }
  properties["Cv"] = {
      {"description",
       "hysteresis: the Cv values (a value list); impulse_bisection: {forward, backward}"},
      {"anyOf", json::array({{{"$ref", "#/$defs/value_list"}}, {{"type", "object"}}})}};
  return {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
          {"title", "sweep study file"},
          {"description",
           "Generated by `sweep schema study` from sweep's parameter tables; do not edit "
           "(studies/README.md)."},
          {"type", "object"},
          {"required", {"name", "kind"}},
          {"properties", properties},
          {"allOf", per_kind},
          {"$defs", shared_defs()}};
}

json run_config_schema() {
  return {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
          {"title", "sweep run config"},
          {"description",
           "Generated by `sweep schema run-config` from sweep's parameter tables; do not edit "
           "(the config of `sweep simulate`)."},
          {"type", "object"},
          {"properties",
           {{"description", {{"type", "string"}}},
            {"model", {{"$ref", "#/$defs/model"}}},
            {"run", run_block_ref()},
            {"scenario", {{"$ref", "#/$defs/scenario"}}}}},
          {"additionalProperties", false},
          {"$defs", shared_defs()}};
}

}  // namespace sweep::orchestrator
