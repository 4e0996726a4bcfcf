#include "sweep/orchestrator/graph/run_graph_dot.hpp"

#include <map>
#include <sstream>
#include <vector>

namespace sweep::orchestrator {
namespace {

// A DOT string literal; a newline becomes a line break of the label.
std::string dot_string(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::string run_graph_dot(const std::string& study_name, const RunGraph& graph) {
  std::ostringstream out;
  out << "digraph " << dot_string(study_name) << " {\n"
      << "  rankdir=LR;\n  node [shape=box, fontsize=10];\n";
  // Branches in order of first appearance, each a cluster.
  std::vector<std::string> order;
  std::map<std::string, std::vector<std::size_t>> members;
  for (std::size_t i = 0; i < graph.size(); ++i) {
    const RunNode& node = graph.node(i);
    const std::string branch = node.external ? "" : node.branch;
    auto [it, fresh] = members.try_emplace(branch);
    if (fresh) order.push_back(branch);
    it->second.push_back(i);
  }
  for (std::size_t b = 0; b < order.size(); ++b) {
    const bool clustered = !order[b].empty();
    if (clustered)
      out << "  subgraph cluster_" << b << " {\n    label=" << dot_string(order[b]) << ";\n";
    for (std::size_t i : members[order[b]]) {
      const RunNode& node = graph.node(i);
      std::string label = node.run_id.substr(0, 8);
      if (!node.point.empty()) label += "\n" + node.point;
      if (node.external) label += "\n(another study's run)";
      out << (clustered ? "    " : "  ") << dot_string(node.run_id)
          << " [label=" << dot_string(label) << (node.external ? ", style=dashed" : "") << "];\n";
    }
    if (clustered) out << "  }\n";
  }
  for (const RunNode& node : graph.nodes())
    if (node.parent)
      out << "  " << dot_string(graph.node(*node.parent).run_id) << " -> "
          << dot_string(node.run_id) << (node.impulse ? " [style=dashed, label=\"impulse\"]" : "")
          << ";\n";
  out << "}\n";
  return out.str();
}

}  // namespace sweep::orchestrator
