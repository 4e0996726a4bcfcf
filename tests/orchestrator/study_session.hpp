#pragma once
// One `sweep run` session as the command line does it, for tests with a test-double
// executor: parse, expand, register, restore the dynamic runs of earlier sessions, run.

#include <memory>
#include <nlohmann/json.hpp>
#include <stop_token>

#include "sweep/orchestrator/execution/scheduler.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "sweep/orchestrator/studies/study_kinds.hpp"

namespace sweep::orchestrator::testing {

inline SchedulerReport session(const nlohmann::json& document, Store& store, RunExecutor& executor,
                               int jobs, bool retry_failed = false,
                               std::unique_ptr<Study>* keep = nullptr, std::stop_token stop = {}) {
  std::unique_ptr<Study> study = parse_study(document, "s.json");
  RunGraph graph = study->expand({});
  store.register_study(study->definition(), graph);
  const std::size_t n = graph.size();
  study->restore(graph, store.probes(study->definition().name));
  std::vector<std::size_t> restored;
  for (std::size_t i = n; i < graph.size(); ++i) restored.push_back(i);
  if (!restored.empty()) store.add_runs(study->definition(), graph, restored);
  Scheduler scheduler(*study, graph, store, executor, SchedulerOptions{jobs, retry_failed});
  SchedulerReport report = scheduler.run(stop);
  if (keep) *keep = std::move(study);
  return report;
}

}  // namespace sweep::orchestrator::testing
