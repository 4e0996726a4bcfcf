#pragma once
// Adaptive refinement of chained branches (the Cv branches of a hysteresis study, the chain
// axis of a grid study). Once a branch's coarse points are done, its transition as the
// `critical_points` view defines it (among all its runs, the neighbouring pair with the
// largest jump of Vavg, if that passes critical_point_rule.hpp), or with "rule":
// "half_height" the pair in which Vavg crosses half its plateau (the `transition_points`
// view's half-height row), is bisected: a run at the
// pair's midpoint, then the view's pair again, until the pair is no wider than the study's
// target, no longer passes the rule (the change is spread out at that resolution), or the
// branch's refinement budget is spent. A new point starts from the final state of the pair's
// end that the branch visits first (ascending branch: the next lower value already run;
// descending: the next higher), so every state still comes from the branch's previous state.
// One point per branch at a time, chosen from finished runs alone: a resumed session
// proposes the same runs (same run ids) and finds them done.

#include <cstddef>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sweep/orchestrator/graph/run_graph.hpp"
#include "sweep/orchestrator/studies/critical_point_rule.hpp"
#include "sweep/orchestrator/studies/study.hpp"

namespace sweep::orchestrator {

/// "refine": {"to": width, "rule": "jump" | "half_height"} of a study file.
struct RefineTarget {
  double to = 0;                               ///< bracket width, in the units of the axis
  TransitionRule rule = TransitionRule::jump;  ///< which rule's pair is bisected
};
/// Parses "refine" (width > 0, in the units of the refined axis `axis`; "rule" optional,
/// "jump" by default, "half_height" only where `half_height_allowed`); nullopt when the key
/// is absent.
std::optional<RefineTarget> parse_refine_target(const nlohmann::json& document,
                                                const std::string& file, const std::string& axis,
                                                bool half_height_allowed);

/// `config` with the model parameter `key` (a parameter_table() key) set to `value`.
RunConfig with_model_value(RunConfig config, const std::string& key, double value);

class BranchRefinement {
 public:
  /// The run at `value` on the branch of `neighbour`, starting from `neighbour`'s final
  /// state (parent, branch, direction and labels set; run_id left to RunGraph::add).
  using PointMaker = std::function<RunNode(const RunGraph&, std::size_t neighbour, double value)>;
  /// The refined axis' value of a node.
  using ValueOf = std::function<double(const RunNode&)>;

  BranchRefinement(double target, ValueOf value_of, PointMaker make_point,
                   TransitionRule rule = TransitionRule::jump)
      : target_(target),
        rule_(rule),
        value_of_(std::move(value_of)),
        make_point_(std::move(make_point)) {}

  /// Registers the coarse branches of an expanded graph: nodes sharing `branch`, visited in
  /// `position` order; a branch is ascending when its values grow along it.
  void track(const RunGraph& graph);

  void on_run_done(const RunGraph& graph, std::size_t index, const RunSummary& summary);
  void on_run_failed(const RunGraph& graph, std::size_t index);
  /// Adds the next bisection point of every branch that can take one now.
  std::vector<std::size_t> propose(RunGraph& graph);

  /// The most refinement runs there can be (every branch's budget), each as a coarse node of
  /// its branch (its runs cost about the same): for estimates.
  std::vector<std::size_t> max_run_templates() const;
  /// At most this many refinement rounds (the largest budget) follow a branch's coarse points.
  std::size_t max_rounds() const;
  /// One line per branch: the bracket reached, its width and the runs it took.
  std::vector<std::string> report() const;

  double target() const { return target_; }
  TransitionRule rule() const { return rule_; }

  /// The refinement part of a study's dry-run estimate.
  Study::DynamicEstimate estimate(const RunGraph& graph) const;

 private:
  struct Point {
    double value = 0;
    std::size_t index = 0;  ///< in the graph
    enum class State { waiting, done, failed } state = State::waiting;
    double Vavg = 0, Vavg_err = 0;
  };
  struct Branch {
    std::string name;
    bool ascending = true;
    std::vector<double> coarse;      ///< the coarse values in visit order
    std::map<double, Point> points;  ///< by value: coarse and refined
    std::size_t refined = 0;         ///< refinement runs added
  };
  /// Where a branch's refinement stands: the view's pair (in visit order) and the midpoint
  /// to add or wait for (nullopt: finished, or stopped with `why`).
  struct Bracket {
    double before = 0, after = 0;
    std::optional<double> next;
    bool stopped = false;
    std::string why;  ///< for a stop: a run failed, the rule, the budget
  };
  std::optional<Bracket> bracket(const Branch& branch) const;
  std::optional<Bracket> half_height_bracket(const Branch& branch,
                                             const std::vector<const Point*>& visit) const;
  Bracket narrowed(const Branch& branch, double before, double after) const;
  bool coarse_done(const Branch& branch) const;
  std::size_t bisections(double gap) const;
  /// Refinement runs a branch may take: the bisections of its widest coarse gap, plus two
  /// for a jump that splits (the view's pair moves to a neighbouring interval).
  std::size_t budget(const Branch& branch) const;

  double target_;
  TransitionRule rule_;
  ValueOf value_of_;
  PointMaker make_point_;
  std::vector<Branch> branches_;
  std::map<std::string, std::size_t> branch_of_run_;  ///< run_id -> branches_ index
};

/// A study whose chained branches may be refined ("refine" in its file): the dynamic part of
/// Study goes to its BranchRefinement; without one it is a static study.
class RefinableStudy : public Study {
 public:
  using Study::Study;
  void on_run_done(const RunGraph& graph, std::size_t index, const RunSummary& summary) override;
  void on_run_failed(const RunGraph& graph, std::size_t index) override;
  std::vector<std::size_t> propose(RunGraph& graph, int idle) override;
  DynamicEstimate dynamic_estimate(const RunGraph& graph) const override;
  std::vector<std::string> report() const override;
  const std::optional<BranchRefinement>& refinement() const { return refinement_; }

 protected:
  std::optional<BranchRefinement> refinement_;  ///< set by the kind's parse
};

}  // namespace sweep::orchestrator
