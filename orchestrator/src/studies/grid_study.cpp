#include "sweep/orchestrator/studies/grid_study.hpp"

#include <algorithm>

#include "sweep/orchestrator/config/parameter_table.hpp"
#include "sweep/orchestrator/config/text_format.hpp"
#include "sweep/orchestrator/config/value_list.hpp"
#include "sweep/orchestrator/studies/study_size.hpp"

namespace sweep::orchestrator {
namespace {

using nlohmann::json;

// The grid's size is the product of its axes; beyond this it is a typo, not a study.

std::string list_of(const std::vector<std::string>& keys) {
  std::string out;
  for (const std::string& k : keys) out += (out.empty() ? "" : ", ") + k;
  return out;
}

}  // namespace

const std::vector<std::string>& GridStudy::keys() {
  static const std::vector<std::string> keys = {"axes", "chain_along", "chain_direction", "refine"};
  return keys;
}

const std::vector<std::string>& GridStudy::axis_keys() {
  static const std::vector<std::string> keys =
      parameter_keys([](const Parameter& p) { return p.axis && p.crowd; });
  return keys;
}

const std::vector<std::string>& GridStudy::chainable_keys() {
  static const std::vector<std::string> keys =
      parameter_keys([](const Parameter& p) { return p.chainable; });
  return keys;
}

const std::vector<std::string>& GridStudy::slurry_model_axis_keys() {
  static const std::vector<std::string> keys =
      parameter_keys([](const Parameter& p) { return p.axis && p.slurry; });
  return keys;
}

std::vector<std::string> GridStudy::scenario_axis_keys(const std::string& kind) {
  std::vector<std::string> keys;
  for (const std::string& key : scenario_keys(kind))
    if (key != "kind" && key != "seed") keys.push_back(key);
  return keys;
}

std::unique_ptr<GridStudy> GridStudy::parse(const json& document, const std::string& file) {
  std::unique_ptr<GridStudy> study(new GridStudy(parse_study_definition(document, file, keys())));
  if (!document.contains("axes"))
    fail(file, "/axes",
         "missing: the swept parameters, e.g. {\"Cv\": [0.2, 0.5], \"beta\": "
         "[0.01, 0.02]}");
  const json& axes = document.at("axes");
  if (!axes.is_object() || axes.empty())
    fail(file, "/axes", "expected a non-empty object {model key: values}, got " + axes.dump());
  // A slurry grid sweeps the force law and the scenario; a crowd grid the model alone.
  const SlurryConfig* slurry = study->definition().base_config.slurry();
  const std::string scenario = slurry ? engine::scenario_name(slurry->scenario) : std::string();
  const std::vector<std::string> model_axes = slurry ? slurry_model_axis_keys() : axis_keys();
  const std::vector<std::string> scenario_axes =
      slurry ? scenario_axis_keys(scenario) : std::vector<std::string>{};
  std::vector<std::string> allowed = model_axes;
  allowed.insert(allowed.end(), scenario_axes.begin(), scenario_axes.end());
  const auto contains = [](const std::vector<std::string>& keys, const std::string& key) {
    return std::find(keys.begin(), keys.end(), key) != keys.end();
  };
  for (const auto& [key, spec] : axes.items()) {
    const std::string path = "/axes/" + key;
    if (key == "seed") fail(file, path, "replicas are given by the top-level 'seeds' list");
    if (!contains(allowed, key)) {
      const std::string near = closest_key(key, allowed);
      fail(file, path,
           "unknown axis '" + key + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)") +
               "; allowed axes" + (slurry ? " of a " + scenario + " grid" : std::string()) + ": " +
               list_of(allowed));
    }
    study->axes_.push_back({key, parse_value_list(spec, file, path),
                            contains(scenario_axes, key) ? "scenario" : "model"});
  }
  if (slurry && document.contains("chain_along"))
    fail(file, "/chain_along",
         "slurry runs start from their scenario's initial state; chains are for crowd grids");
  // Two spellings of one parameter (h and h_over_d, ...; the drum's rpm and Fr): the message
  // points at the one listed later.
  for (std::size_t i = 0; i < allowed.size(); ++i) {
    const std::string& a = allowed[i];
    const std::string b = a == "rpm" ? "Fr" : alternative_parameter_key(a);
    const bool later = std::find(allowed.begin() + static_cast<std::ptrdiff_t>(i), allowed.end(),
                                 b) != allowed.end();
    if (!b.empty() && later && axes.contains(a) && axes.contains(b))
      fail(file, "/axes/" + b, "'" + a + "' and '" + b + "' are the same parameter; sweep one");
  }

  double runs = static_cast<double>(study->definition().seeds.size());
  std::string how = std::to_string(study->definition().seeds.size()) + " seeds";
  for (const Axis& axis : study->axes_) {
    runs *= static_cast<double>(axis.values.size());
    how += " x " + std::to_string(axis.values.size()) + " " + axis.key;
  }
  check_study_runs(runs, how, file, "/axes");

  if (document.contains("chain_along")) {
    const json& c = document.at("chain_along");
    if (!c.is_string()) fail(file, "/chain_along", "expected an axis name, got " + c.dump());
    const std::string key = c.get<std::string>();
    auto axis = std::find_if(study->axes_.begin(), study->axes_.end(),
                             [&](const Axis& a) { return a.key == key; });
    if (axis == study->axes_.end()) {
      std::vector<std::string> names;
      for (const Axis& a : study->axes_) names.push_back(a.key);
      const std::string near = closest_key(key, names);
      fail(file, "/chain_along",
           "'" + key + "' is not an axis" +
               (near.empty() ? "" : " (did you mean '" + near + "'?)") +
               "; allowed: " + list_of(names));
    }
    if (std::find(chainable_keys().begin(), chainable_keys().end(), key) == chainable_keys().end())
      fail(file, "/chain_along",
           "'" + key +
               "' changes the geometry, so runs cannot start from each other's state "
               "along it; allowed: " +
               list_of(chainable_keys()));
    std::rotate(axis, axis + 1, study->axes_.end());  // the chain axis goes innermost
    study->chained_ = true;
  }
  if (document.contains("chain_direction")) {
    const json& d = document.at("chain_direction");
    if (d != "ascending" && d != "descending")
      fail(file, "/chain_direction",
           "= " + d.dump() + ": allowed values: \"ascending\", \"descending\"");
    if (!study->chained_) fail(file, "/chain_direction", "needs 'chain_along'");
    study->descending_ = d == "descending";
  }
  const RunGraph graph = study->expand({});
  if (document.contains("refine")) {
    if (!study->chained_)
      fail(file, "/refine", "refines a chain: give 'chain_along' (the axis to refine along)");
    const std::string key = study->axes_.back().key;
    const Parameter* parameter = find_parameter(key);
    if (!parameter || parameter->type == ParameterType::whole)
      fail(file, "/refine",
           "'" + key + "' takes whole numbers; refinement bisects a continuous axis");
    if (parameter->name != key)
      fail(file, "/refine",
           "refinement along '" + key + "' is not supported; chain along '" + parameter->name +
               "' (in " + parameter->unit + ") to refine it");
    const std::optional<RefineTarget> refine = parse_refine_target(document, file, key, false);
    // A midpoint: the neighbour's run with the chain axis changed, from its state.
    auto make_point = [key](const RunGraph& g, std::size_t neighbour, double value) {
      const RunNode& from = g.node(neighbour);
      RunNode node;
      node.config = with_model_value(from.config, key, value);
      node.parent = neighbour;
      node.direction = from.direction;
      const std::size_t at = from.point.rfind(key + "=");
      node.point = from.point.substr(0, at) + key + "=" + format_value(value);
      return node;
    };
    auto value_of = [parameter](const RunNode& node) {
      return parameter->get(node.config.sim).get<double>();
    };
    study->refinement_.emplace(refine->to, value_of, make_point);
    study->refinement_->track(graph);
  }
  return study;
}

RunGraph GridStudy::expand(const ExternalRunLookup&) const {
  const StudyDefinition& def = definition();
  RunGraph graph;
  // Odometer over the axes, the last (the chain axis, if any) turning fastest.
  const std::size_t n_axes = axes_.size();
  const std::size_t inner = axes_.back().values.size();
  for (std::size_t s = 0; s < def.seeds.size(); ++s) {
    std::vector<std::size_t> digit(n_axes, 0);
    int position = 0;
    std::optional<std::size_t> previous;
    for (bool more = true; more;) {
      std::vector<ModelOverride> overrides = seed_override(def, def.seeds[s], s);
      std::string outer_label, point;
      for (std::size_t a = 0; a < n_axes; ++a) {
        std::size_t k = digit[a];
        if (chained_ && a + 1 == n_axes && descending_) k = inner - 1 - k;
        overrides.push_back(
            {axes_[a].key, axes_[a].values[k], "/axes/" + axes_[a].key, axes_[a].section});
        const std::string value = axes_[a].key + "=" + format_value(axes_[a].values[k]);
        point += (point.empty() ? "" : " ") + value;
        if (chained_ && a + 1 < n_axes) outer_label += value + " ";
      }
      RunNode node;
      node.config = derive_config(def, overrides);
      node.point = point;
      if (chained_) {
        node.parent = digit.back() == 0 ? std::nullopt : previous;
        node.branch =
            outer_label + "along " + axes_.back().key + " seed=" + std::to_string(def.seeds[s]);
        node.position = static_cast<int>(digit.back());
      } else {
        node.branch = "grid seed=" + std::to_string(def.seeds[s]);
        node.position = position;
      }
      ++position;
      previous = graph.add(std::move(node));

      more = false;
      for (std::size_t a = n_axes; a-- > 0;) {
        if (++digit[a] < axes_[a].values.size()) {
          more = true;
          break;
        }
        digit[a] = 0;
      }
    }
  }
  return graph;
}

}  // namespace sweep::orchestrator
