#include "sweep/orchestrator/studies/json_schema.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "sweep/orchestrator/config/parameter_table.hpp"
#include "sweep/orchestrator/config/run_config.hpp"
#include "sweep/orchestrator/studies/grid_study.hpp"
#include "sweep/orchestrator/studies/hysteresis_study.hpp"
#include "sweep/orchestrator/studies/impulse_bisection_study.hpp"
#include "sweep/orchestrator/studies/study.hpp"
#include "sweep/orchestrator/studies/study_file.hpp"

namespace sweep::orchestrator {
namespace {

using json = nlohmann::json;

std::string describe(const std::string& unit, const std::string& allowed) {
  std::string text = unit.empty() ? "" : "[" + unit + "]";
  if (!allowed.empty()) text += (text.empty() ? "" : " ") + allowed;
  return text;
}

json typed(ParameterType type, std::int64_t min_whole, std::int64_t max_whole,
           const std::string& description) {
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
  if (!description.empty()) s["description"] = description;
  return s;
}

json closed_object(json properties) {
  return {
      {"type", "object"}, {"properties", std::move(properties)}, {"additionalProperties", false}};
}

json model_schema() {
  json properties = json::object();
  for (const Parameter& p : parameter_table()) {
    properties[p.name] = typed(p.type, p.min_whole, p.max_whole, describe(p.unit, p.allowed));
    if (!p.per_d.empty())
      properties[p.per_d] = typed(p.type, p.min_whole, p.max_whole, "the same in units of d");
  }
  json s = closed_object(std::move(properties));
  s["description"] = "The model's parameters (README, \"Parameters\").";
  return s;
}

json crowd_run_schema() {
  json own = json::object(), steady = json::object();
  for (const RunControlParameter& p : run_control_table()) {
    json& target = p.group.empty() ? own : steady;
    target[p.key] = typed(p.type, p.min_whole, p.max_whole, describe(p.unit, p.allowed));
  }
  own["steady_state"] = {
      {"description", "true or false (wait for a steady state or not), or the rule's keys"},
      {"anyOf", json::array({{{"type", "boolean"}}, closed_object(steady)})}};
  json s = closed_object(std::move(own));
  s["title"] = "crowd run";
  return s;
}

json slurry_run_schema() {
  json properties = json::object();
  for (const SlurryControlParameter& p : slurry_control_table())
    properties[p.key] = typed(p.type, p.min_whole, p.max_whole, describe(p.unit, p.allowed));
  json s = closed_object(std::move(properties));
  s["title"] = "slurry run";
  return s;
}

template <typename Scenario>
json scenario_kind_schema(const std::string& kind,
                          const std::vector<ScenarioParameter<Scenario>>& table) {
  json properties = {{"kind", {{"const", kind}}}};
  for (const ScenarioParameter<Scenario>& p : table)
    properties[p.key] = typed(p.type, p.min_whole, p.max_whole, describe(p.unit, p.allowed));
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
  if (key == "chain_direction" || key == "backward_start") return {{"type", "string"}};
  if (key == "probe" || key == "fraction" || key == "base") return {{"type", "object"}};
  if (key == "modes") return {{"type", "array"}};
  if (key == "verify_bracket") return {{"type", "boolean"}};
  if (key == "refine") {
    json refine = closed_object({{"to", {{"type", "number"}, {"exclusiveMinimum", 0}}}});
    refine["required"] = {"to"};
    return refine;
  }
  return json::object();  // Cv: a value list (hysteresis) or one per direction (impulse)
}

const std::vector<std::string>& kind_keys(const std::string& kind) {
  if (kind == "hysteresis") return HysteresisStudy::keys();
  if (kind == "grid") return GridStudy::keys();
  if (kind == "impulse_bisection") return ImpulseBisectionStudy::keys();
  throw std::logic_error("json_schema.cpp: no key list for study kind '" + kind + "'");
}

}  // namespace

json study_file_schema() {
  json properties = json::object();
  std::vector<json> per_kind;
  for (const std::string& key : common_study_keys()) properties[key] = study_key_schema(key);
  for (const std::string& kind : study_kinds()) {
    std::vector<std::string> names = common_study_keys();
    for (const std::string& key : kind_keys(kind)) {
      names.push_back(key);
      if (!properties.contains(key)) properties[key] = study_key_schema(key);
    }
    per_kind.push_back({{"if", {{"properties", {{"kind", {{"const", kind}}}}}}},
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
