#pragma once
// A study's run graph for Graphviz (`sweep run STUDY --dry-run --dot | dot -Tsvg`): one node
// per run (its id's first 8 characters and its swept values), one cluster per branch, an
// edge from each run to the runs that start from its final state (dashed: with an impulse).

#include <string>

#include "sweep/orchestrator/graph/run_graph.hpp"

namespace sweep::orchestrator {

std::string run_graph_dot(const std::string& study_name, const RunGraph& graph);

}  // namespace sweep::orchestrator
