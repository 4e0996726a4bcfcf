#include "sweep/orchestrator/graph/run_graph.hpp"

#include <algorithm>
#include <stdexcept>

#include "sweep/engine/kernel_variant.hpp"
#include "sweep/engine/state_io.hpp"
#include "sweep/engine/version.hpp"
#include "sweep/orchestrator/config/content_hash.hpp"

namespace sweep::orchestrator {

std::string engine_version() {
  // The oldest checkpoint format read, not the newest written: a new format that still
  // reads the old ones changes no result, so it keeps every run's identity.
  return std::string("sweep-engine ") + SWEEP_VERSION + ", checkpoint v" +
         std::to_string(engine::kOldestCheckpointVersion) + ", physics v" +
         std::to_string(engine::kEngineVersion);
}

nlohmann::json impulse_json(const engine::ImpulseSpec& spec) {
  nlohmann::json j = {{"mode", engine::impulse_mode_name(spec.mode)},
                      {"fraction", spec.fraction},
                      {"u", spec.u},
                      {"sense", spec.sense},
                      {"seed", spec.seed}};
  // Only the position parameter of the chosen mode shapes the kick.
  if (spec.mode == engine::ImpulseMode::stripe) j["r0_over_R"] = spec.r0_over_R;
  if (spec.mode == engine::ImpulseMode::offcentre) {
    j["x0_over_R"] = spec.x0_over_R;
    j["y0_over_R"] = spec.y0_over_R;
  }
  return j;
}

std::string run_identity(const RunConfig& config, const std::string& parent_run_id,
                         const std::optional<engine::ImpulseSpec>& impulse) {
  nlohmann::json identity = {
      {"config", canonical_json(config)},
      {"parent", parent_run_id.empty() ? nlohmann::json() : nlohmann::json(parent_run_id)},
      {"impulse", impulse ? impulse_json(*impulse) : nlohmann::json()},
      {"engine", engine_version()}};
  // A kernel variant that rounds otherwise than the default one makes other runs; the
  // default adds nothing, so that the ids of its runs stay those of before.
  if (const std::string kernel = engine::kernel_variant_identity(); !kernel.empty())
    identity["kernel"] = kernel;
  return content_hash(identity);
}

std::size_t RunGraph::add(RunNode node) {
  if (node.parent && *node.parent >= nodes_.size())
    throw std::logic_error("RunGraph::add: parent index out of range");
  if (!node.external) {
    const std::string parent_id = node.parent ? nodes_[*node.parent].run_id : "";
    node.run_id = run_identity(node.config, parent_id, node.impulse);
  }
  if (auto found = index_of_.find(node.run_id); found != index_of_.end()) return found->second;
  const std::size_t index = nodes_.size();
  index_of_.emplace(node.run_id, index);
  if (node.parent) children_[*node.parent].push_back(index);
  nodes_.push_back(std::move(node));
  children_.emplace_back();
  return index;
}

std::optional<std::size_t> RunGraph::find(const std::string& run_id) const {
  auto found = index_of_.find(run_id);
  if (found == index_of_.end()) return std::nullopt;
  return found->second;
}

std::size_t RunGraph::run_count() const {
  return static_cast<std::size_t>(
      std::count_if(nodes_.begin(), nodes_.end(), [](const RunNode& n) { return !n.external; }));
}

std::size_t RunGraph::chain_count() const {
  std::size_t chains = 0;
  for (const RunNode& n : nodes_)
    if (!n.external && (!n.parent || nodes_[*n.parent].external)) ++chains;
  return chains;
}

std::size_t RunGraph::longest_chain() const {
  // Parents always precede their children, so one forward pass gives every depth.
  std::vector<std::size_t> depth(nodes_.size(), 0);
  std::size_t longest = 0;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    if (nodes_[i].external) continue;
    depth[i] = 1 + (nodes_[i].parent ? depth[*nodes_[i].parent] : 0);
    longest = std::max(longest, depth[i]);
  }
  return longest;
}

}  // namespace sweep::orchestrator
