#include "sweep/orchestrator/studies/hysteresis_study.hpp"

#include "sweep/orchestrator/config/text_format.hpp"
#include "sweep/orchestrator/config/value_list.hpp"
#include "sweep/orchestrator/studies/study_size.hpp"

namespace sweep::orchestrator {

using nlohmann::json;

void parse_directions(const json& document, const std::string& file, bool& forward,
                      bool& backward) {
  if (!document.contains("directions")) return;
  const json& d = document.at("directions");
  if (!d.is_array() || d.empty())
    fail(file, "/directions",
         "expected a non-empty list of \"forward\" and/or \"backward\", got " + d.dump());
  forward = backward = false;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const std::string path = "/directions/" + std::to_string(i);
    if (!d[i].is_string())
      fail(file, path, "expected \"forward\" or \"backward\", got " + d[i].dump());
    const std::string name = d[i].get<std::string>();
    bool& flag = name == "forward" ? forward : backward;
    if (name != "forward" && name != "backward") {
      const std::string near = closest_key(name, {"forward", "backward"});
      fail(file, path,
           "unknown direction \"" + name + "\"" +
               (near.empty() ? "" : " (did you mean \"" + near + "\"?)") +
               "; allowed values: \"forward\", \"backward\"");
    }
    if (flag) fail(file, path, "direction \"" + name + "\" appears twice");
    flag = true;
  }
}

const std::vector<std::string>& HysteresisStudy::keys() {
  static const std::vector<std::string> keys = {"R_over_d",       "R",     "Cv", "directions",
                                                "backward_start", "refine"};
  return keys;
}

std::unique_ptr<HysteresisStudy> HysteresisStudy::parse(const json& document,
                                                        const std::string& file) {
  std::unique_ptr<HysteresisStudy> study(
      new HysteresisStudy(parse_study_definition(document, file, keys())));
  if (document.contains("R_over_d") == document.contains("R"))
    fail(file, "/R_over_d",
         document.contains("R") ? "give either 'R_over_d' or 'R' (in m), not both"
                                : "missing: the arena sizes, as 'R_over_d' (or 'R' in m)");
  study->size_key_ = document.contains("R_over_d") ? "R_over_d" : "R";
  study->sizes_ = parse_value_list(document.at(study->size_key_), file, "/" + study->size_key_);
  if (!document.contains("Cv"))
    fail(file, "/Cv",
         "missing: the Cv values to sweep, e.g. {\"from\": 0.2, \"to\": 0.5, "
         "\"step\": 0.01}");
  study->Cv_ = parse_value_list(document.at("Cv"), file, "/Cv");
  parse_directions(document, file, study->forward_, study->backward_);
  if (document.contains("backward_start")) {
    const json& s = document.at("backward_start");
    if (s == "forward_end")
      study->backward_start_ = BackwardStart::forward_end;
    else if (s == "fresh")
      study->backward_start_ = BackwardStart::fresh;
    else
      fail(file, "/backward_start",
           "= " + s.dump() + ": allowed values: \"forward_end\", \"fresh\"");
    if (study->backward_start_ == BackwardStart::forward_end && !study->forward_)
      fail(file, "/backward_start",
           "\"forward_end\" needs \"forward\" in /directions; use \"fresh\" for a backward "
           "branch alone");
  }
  if (!study->forward_) study->backward_start_ = BackwardStart::fresh;
  const std::optional<RefineTarget> refine = parse_refine_target(document, file, "Cv", true);
  const std::size_t directions = (study->forward_ ? 1 : 0) + (study->backward_ ? 1 : 0);
  check_study_runs(static_cast<double>(study->definition().seeds.size()) *
                       static_cast<double>(study->sizes_.size()) *
                       static_cast<double>(study->Cv_.size()) * static_cast<double>(directions),
                   std::to_string(study->definition().seeds.size()) + " seeds x " +
                       std::to_string(study->sizes_.size()) + " " + study->size_key_ + " x " +
                       std::to_string(study->Cv_.size()) + " Cv x " + std::to_string(directions) +
                       " directions",
                   file, "/Cv");
  // Expanding validates every run's parameters now, before anything is written.
  const RunGraph graph = study->expand({});
  if (refine) {
    // A midpoint: the neighbour's run with Cv changed, started from the neighbour's state.
    auto make_point = [](const RunGraph& g, std::size_t neighbour, double Cv) {
      const RunNode& from = g.node(neighbour);
      RunNode node;
      node.config = with_model_value(from.config, "Cv", Cv);
      node.parent = neighbour;
      node.direction = from.direction;
      node.point = "Cv=" + format_value(Cv);
      return node;
    };
    study->refinement_.emplace(
        refine->to, [](const RunNode& node) { return node.config.sim.model.Cv; }, make_point,
        refine->rule);
    study->refinement_->track(graph);
  }
  return study;
}

RunGraph HysteresisStudy::expand(const ExternalRunLookup&) const {
  const StudyDefinition& def = definition();
  RunGraph graph;
  for (std::size_t s = 0; s < def.seeds.size(); ++s) {
    for (std::size_t r = 0; r < sizes_.size(); ++r) {
      const std::string size_label = size_key_ + "=" + format_value(sizes_[r]);
      const std::string seed_label = " seed=" + std::to_string(def.seeds[s]);
      const auto config_at = [&](std::size_t c) {
        std::vector<ModelOverride> overrides = seed_override(def, def.seeds[s], s);
        overrides.push_back({size_key_, sizes_[r], "/" + size_key_});
        overrides.push_back({"Cv", Cv_[c], "/Cv"});
        return derive_config(def, overrides);
      };

      // One run of a branch, chained to the branch's previous run.
      std::optional<std::size_t> previous;
      auto add_run = [&](std::size_t c, const std::string& direction, std::size_t position) {
        RunNode node;
        node.config = config_at(c);
        node.parent = previous;
        node.direction = direction;
        node.point = "Cv=" + format_value(Cv_[c]);
        node.branch = size_label + " " + direction + seed_label;
        node.position = static_cast<int>(position);
        previous = graph.add(std::move(node));
      };
      if (forward_)
        for (std::size_t c = 0; c < Cv_.size(); ++c) add_run(c, "forward", c);
      if (backward_) {
        if (backward_start_ == BackwardStart::fresh) previous.reset();
        for (std::size_t k = 0; k < Cv_.size(); ++k) add_run(Cv_.size() - 1 - k, "backward", k);
      }
    }
  }
  return graph;
}

}  // namespace sweep::orchestrator
