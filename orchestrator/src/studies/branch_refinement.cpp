#include "sweep/orchestrator/studies/branch_refinement.hpp"

#include <algorithm>
#include <cmath>

#include "sweep/orchestrator/config/parameter_table.hpp"
#include "sweep/orchestrator/config/text_format.hpp"
#include "sweep/orchestrator/config/value_list.hpp"
#include "sweep/orchestrator/studies/critical_point_rule.hpp"

namespace sweep::orchestrator {

std::optional<RefineTarget> parse_refine_target(const nlohmann::json& document,
                                                const std::string& file, const std::string& axis,
                                                bool half_height_allowed) {
  if (!document.contains("refine")) return std::nullopt;
  const nlohmann::json& r = document.at("refine");
  const std::string example = "e.g. {\"to\": 0.1}: bisect the transition along " + axis +
                              " until its bracket is at most 0.1 wide";
  if (!r.is_object()) fail(file, "/refine", "expected an object, " + example);
  for (const auto& [key, value] : r.items())
    if (key != "to" && key != "rule") {
      const std::string near = closest_key(key, {"to", "rule"});
      fail(file, "/refine/" + key,
           "unknown key '" + key + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)") +
               "; allowed: to, rule");
    }
  if (!r.contains("to"))
    fail(file, "/refine/to", "missing: the bracket width to reach, " + example);
  const nlohmann::json& to = r.at("to");
  if (!to.is_number() || !(to.get<double>() > 0) || !std::isfinite(to.get<double>()))
    fail(file, "/refine/to",
         "= " + to.dump() + ": the bracket width must be a number > 0 (in the units of " + axis +
             ")");
  RefineTarget target{to.get<double>(), TransitionRule::jump};
  if (r.contains("rule")) {
    const nlohmann::json& rule = r.at("rule");
    const std::string allowed = half_height_allowed ? "\"jump\" or \"half_height\"" : "\"jump\"";
    if (!rule.is_string()) fail(file, "/refine/rule", "= " + rule.dump() + ": expected " + allowed);
    if (rule == "half_height" && half_height_allowed)
      target.rule = TransitionRule::half_height;
    else if (rule != "jump")
      fail(file, "/refine/rule",
           "= " + rule.dump() + ": expected " + allowed +
               (half_height_allowed ? "" : " (the half-height rule refines hysteresis branches)"));
  }
  return target;
}

RunConfig with_model_value(RunConfig config, const std::string& key, double value) {
  find_parameter(key)->set(config.sim, value);
  return config;
}

void BranchRefinement::track(const RunGraph& graph) {
  std::map<std::string, std::vector<std::size_t>> members;
  std::vector<std::string> order;
  for (std::size_t i = 0; i < graph.size(); ++i) {
    const RunNode& node = graph.node(i);
    if (node.external) continue;
    auto [it, added] = members.try_emplace(node.branch);
    if (added) order.push_back(node.branch);
    it->second.push_back(i);
  }
  for (const std::string& name : order) {
    std::vector<std::size_t>& nodes = members.at(name);
    std::stable_sort(nodes.begin(), nodes.end(), [&](std::size_t a, std::size_t b) {
      return graph.node(a).position < graph.node(b).position;
    });
    Branch branch;
    branch.name = name;
    for (std::size_t i : nodes) {
      const double value = value_of_(graph.node(i));
      branch.coarse.push_back(value);
      branch.points[value] = Point{value, i};
      branch_of_run_[graph.node(i).run_id] = branches_.size();
    }
    if (branch.coarse.size() > 1) branch.ascending = branch.coarse[1] > branch.coarse[0];
    branches_.push_back(std::move(branch));
  }
}

void BranchRefinement::on_run_done(const RunGraph& graph, std::size_t index,
                                   const RunSummary& summary) {
  const auto it = branch_of_run_.find(graph.node(index).run_id);
  if (it == branch_of_run_.end()) return;
  Point& point = branches_[it->second].points.at(value_of_(graph.node(index)));
  point.state = Point::State::done;
  point.Vavg = summary.Vavg;
  point.Vavg_err = summary.Vavg_err;
}

void BranchRefinement::on_run_failed(const RunGraph& graph, std::size_t index) {
  const auto it = branch_of_run_.find(graph.node(index).run_id);
  if (it == branch_of_run_.end()) return;
  branches_[it->second].points.at(value_of_(graph.node(index))).state = Point::State::failed;
}

bool BranchRefinement::coarse_done(const Branch& branch) const {
  return std::all_of(branch.coarse.begin(), branch.coarse.end(), [&](double value) {
    return branch.points.at(value).state == Point::State::done;
  });
}

std::optional<BranchRefinement::Bracket> BranchRefinement::bracket(const Branch& branch) const {
  if (branch.coarse.size() < 2 || !coarse_done(branch)) return std::nullopt;
  // The branch's runs in visit order; a refinement run in flight is waited for.
  std::vector<const Point*> visit;
  for (const auto& [value, point] : branch.points) {
    if (point.state == Point::State::waiting) return Bracket{0, 0, value, false, ""};
    if (point.state == Point::State::failed)
      return Bracket{0, 0, std::nullopt, true, "a refinement run failed"};
    visit.push_back(&point);
  }
  if (!branch.ascending) std::reverse(visit.begin(), visit.end());
  if (rule_ == TransitionRule::half_height) return half_height_bracket(branch, visit);
  // The pair the critical_points view reports: the largest jump, the first on ties.
  std::size_t best = 1;
  const auto jump = [&](std::size_t k) { return std::abs(visit[k]->Vavg - visit[k - 1]->Vavg); };
  for (std::size_t k = 2; k < visit.size(); ++k)
    if (jump(k) > jump(best)) best = k;
  const Point& a = *visit[best - 1];
  const Point& b = *visit[best];
  if (!is_critical_jump(a.Vavg, a.Vavg_err, b.Vavg, b.Vavg_err)) {
    if (branch.refined == 0) return std::nullopt;  // no transition on the coarse branch
    return Bracket{a.value, b.value, std::nullopt, true,
                   "the change spreads over several points: no single step passes the rule"};
  }
  return narrowed(branch, a.value, b.value);
}

// The pair (before, after) found by either rule: finished once no bisection is left, stopped
// once the branch's budget is spent, else its midpoint is next.
BranchRefinement::Bracket BranchRefinement::narrowed(const Branch& branch, double before,
                                                     double after) const {
  Bracket bracket{before, after, std::nullopt, false, ""};
  if (bisections(std::abs(after - before)) == 0) return bracket;
  if (branch.refined >= budget(branch)) {
    bracket.stopped = true;
    bracket.why = "its budget of " + std::to_string(budget(branch)) + " runs is spent";
    return bracket;
  }
  bracket.next = 0.5 * (before + after);
  return bracket;
}

std::optional<BranchRefinement::Bracket> BranchRefinement::half_height_bracket(
    const Branch& branch, const std::vector<const Point*>& visit) const {
  // The pair the transition_points view's half-height row reports.
  std::vector<BranchPoint> points;
  for (const Point* p : visit) points.push_back({p->value, p->Vavg, p->Vavg_err});
  const std::optional<HalfHeightCrossing> crossing = half_height_crossing(points, branch.ascending);
  if (!crossing) {
    if (branch.refined == 0) return std::nullopt;  // no change on the coarse branch
    return Bracket{0, 0, std::nullopt, true, "Vavg no longer crosses half its plateau"};
  }
  const Point& a = *visit[crossing->after - 1];
  const Point& b = *visit[crossing->after];
  return narrowed(branch, a.value, b.value);
}

std::vector<std::size_t> BranchRefinement::propose(RunGraph& graph) {
  std::vector<std::size_t> added;
  for (std::size_t b = 0; b < branches_.size(); ++b) {
    Branch& branch = branches_[b];
    const std::optional<Bracket> next = bracket(branch);
    if (!next || !next->next || branch.points.count(*next->next)) continue;
    // From the bracket's end the branch visits first: the next lower value on an
    // ascending branch, the next higher on a descending one.
    RunNode node = make_point_(graph, branch.points.at(next->before).index, *next->next);
    node.branch = branch.name;
    node.position = static_cast<int>(branch.coarse.size() + branch.refined);
    node.state_needed = true;  // the next midpoint may start from it
    const std::size_t index = graph.add(std::move(node));
    ++branch.refined;
    branch.points[*next->next] = Point{*next->next, index};
    branch_of_run_[graph.node(index).run_id] = b;
    added.push_back(index);
  }
  return added;
}

std::size_t BranchRefinement::bisections(double gap) const {
  if (!(gap > target_ * (1 + 1e-9))) return 0;
  return static_cast<std::size_t>(std::ceil(std::log2(gap / target_) - 1e-9));
}

std::size_t BranchRefinement::budget(const Branch& branch) const {
  std::size_t widest = 0;
  for (std::size_t k = 1; k < branch.coarse.size(); ++k)
    widest = std::max(widest, bisections(std::abs(branch.coarse[k] - branch.coarse[k - 1])));
  return widest == 0 ? 0 : widest + 2;
}

std::size_t BranchRefinement::max_rounds() const {
  std::size_t rounds = 0;
  for (const Branch& branch : branches_) rounds = std::max(rounds, budget(branch));
  return rounds;
}

std::vector<std::size_t> BranchRefinement::max_run_templates() const {
  std::vector<std::size_t> templates;
  for (const Branch& branch : branches_)
    templates.insert(templates.end(), budget(branch),
                     branch.points.at(branch.coarse.front()).index);
  return templates;
}

Study::DynamicEstimate BranchRefinement::estimate(const RunGraph& graph) const {
  Study::DynamicEstimate estimate;
  for (std::size_t index : max_run_templates())
    estimate.configs.push_back(graph.node(index).config);
  estimate.runs = estimate.configs.size();
  estimate.rounds = max_rounds();
  estimate.noun = "refinement runs";
  estimate.bound = "at most";
  estimate.explanation =
      "bisecting each branch's transition (" +
      std::string(rule_ == TransitionRule::jump ? "its largest jump" : "its half-height crossing") +
      ") to a bracket <= " + format_value(target_) + " wide, at most " +
      std::to_string(estimate.rounds) +
      " rounds after its coarse points (an upper bound: a branch without a "
      "jump takes none)";
  return estimate;
}

std::vector<std::string> BranchRefinement::report() const {
  std::vector<std::string> lines;
  for (const Branch& branch : branches_) {
    std::string line = branch.name + ": ";
    const std::optional<Bracket> b = bracket(branch);
    if (!coarse_done(branch))
      line += "coarse branch not finished, not refined";
    else if (!b)
      line += "no transition on the coarse branch, not refined";
    else if (b->before == b->after)  // a run in flight or failed: no pair to show
      line += b->stopped ? "refinement stopped: " + b->why
                         : "refinement unfinished (`sweep run` again goes on)";
    else {
      const double lo = std::min(b->before, b->after), hi = std::max(b->before, b->after);
      line += "transition in [" + format_value(lo) + ", " + format_value(hi) + "], width " +
              format_value(hi - lo) + " after " + std::to_string(branch.refined) +
              " refinement run" + (branch.refined == 1 ? "" : "s");
      if (b->stopped)
        line += " (target " + format_value(target_) + " not reached: " + b->why + ")";
      else if (b->next)
        line += " (target " + format_value(target_) + " not reached yet)";
    }
    lines.push_back(line);
  }
  return lines;
}

void RefinableStudy::on_run_done(const RunGraph& graph, std::size_t index,
                                 const RunSummary& summary) {
  if (refinement_) refinement_->on_run_done(graph, index, summary);
}

void RefinableStudy::on_run_failed(const RunGraph& graph, std::size_t index) {
  if (refinement_) refinement_->on_run_failed(graph, index);
}

std::vector<std::size_t> RefinableStudy::propose(RunGraph& graph, int) {
  return refinement_ ? refinement_->propose(graph) : std::vector<std::size_t>{};
}

Study::DynamicEstimate RefinableStudy::dynamic_estimate(const RunGraph& graph) const {
  return refinement_ ? refinement_->estimate(graph) : DynamicEstimate{};
}

std::vector<std::string> RefinableStudy::report() const {
  return refinement_ ? refinement_->report() : std::vector<std::string>{};
}

}  // namespace sweep::orchestrator
