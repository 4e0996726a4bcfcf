#pragma once
// The runs of a study and how they start: node = one run, edge = "starts from the final
// state of". Nodes only ever get added (bisection adds probes as outcomes arrive).

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "sweep/engine/impulse.hpp"
#include "sweep/orchestrator/config/run_config.hpp"

namespace sweep::orchestrator {

struct RunNode {
  std::string run_id;  ///< set by RunGraph::add from everything that determines the run
  RunConfig config;
  std::optional<std::size_t> parent;           ///< starts from this node's final state
  std::optional<engine::ImpulseSpec> impulse;  ///< kick applied to the parent's final state
  bool external = false;      ///< finished in another study: never executed, only its state used
  std::string direction;      ///< "forward", "backward" or "" (sweep or impulse direction)
  std::string branch;         ///< the chain it belongs to, e.g. "R_over_d=8 forward seed=1"
  int position = 0;           ///< order along its branch (the sweep order)
  std::string point;          ///< its swept values, for people: "Cv=0.31", "beta=0.02 Cv=1"
  std::string search;         ///< bisection probes: the search they belong to; "" otherwise
  bool state_needed = false;  ///< runs will start from its final state later (keep it)
};

class RunGraph {
 public:
  /// Adds `node`, deriving its run_id (an external node keeps the one it has). A node
  /// already present (same run_id) is not added twice: its index is returned.
  std::size_t add(RunNode node);

  std::size_t size() const { return nodes_.size(); }
  const RunNode& node(std::size_t index) const { return nodes_.at(index); }
  const std::vector<RunNode>& nodes() const { return nodes_; }
  const std::vector<std::size_t>& children(std::size_t index) const { return children_.at(index); }
  std::optional<std::size_t> find(const std::string& run_id) const;

  /// Nodes to execute (all but external ones).
  std::size_t run_count() const;
  /// Chains: executed nodes that start fresh or from an external state.
  std::size_t chain_count() const;
  /// Executed nodes on the longest path of "starts from" edges.
  std::size_t longest_chain() const;

 private:
  std::vector<RunNode> nodes_;
  std::vector<std::vector<std::size_t>> children_;
  std::unordered_map<std::string, std::size_t> index_of_;
};

/// Engine version that enters every run_id (a new engine means new runs): the project
/// version, the checkpoint format and a fingerprint of the engine's sources.
std::string engine_version();

/// The impulse as it enters a run's identity and the database.
nlohmann::json impulse_json(const engine::ImpulseSpec& spec);

/// Hash of the run's resolved config, its parent's run_id, its impulse and the engine version.
std::string run_identity(const RunConfig& config, const std::string& parent_run_id,
                         const std::optional<engine::ImpulseSpec>& impulse);

}  // namespace sweep::orchestrator
