#include "dry_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <map>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "sweep/orchestrator/config/text_format.hpp"
#include "sweep/orchestrator/graph/cost_estimate.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "sweep/orchestrator/studies/study.hpp"

namespace sweep::orchestrator {
namespace {

// The graph's branches in order of first appearance, as the dry run lists them.
struct BranchSummary {
  std::size_t runs = 0;
  double Cv_lo = INFINITY, Cv_hi = -INFINITY;
  std::string start;
  int agents = 0;
};

void print_summary(const Study& study, const RunGraph& graph, std::ostream& out) {
  const StudyDefinition& def = study.definition();
  out << "study " << def.name << " (" << def.kind << "): " << graph.run_count() << " runs in "
      << graph.chain_count() << " chain" << (graph.chain_count() == 1 ? "" : "s")
      << ", longest chain " << graph.longest_chain() << " runs\n";
  if (!def.description.empty()) out << "  " << def.description << "\n";

  std::vector<std::string> order;
  std::map<std::string, BranchSummary> branches;
  for (const RunNode& node : graph.nodes()) {
    if (node.external) continue;
    auto [it, fresh] = branches.try_emplace(node.branch);
    if (fresh) order.push_back(node.branch);
    BranchSummary& b = it->second;
    ++b.runs;
    b.Cv_lo = std::min(b.Cv_lo, node.config.sim.model.Cv);
    b.Cv_hi = std::max(b.Cv_hi, node.config.sim.model.Cv);
    b.agents = node.config.particle_count();
    if (b.start.empty())
      b.start = node.parent ? "from run " + graph.node(*node.parent).run_id.substr(0, 8) +
                                  (graph.node(*node.parent).external ? " (external)" : "")
                            : "fresh";
  }
  const std::size_t shown = std::min<std::size_t>(order.size(), 24);
  for (std::size_t k = 0; k < shown; ++k) {
    const BranchSummary& b = branches[order[k]];
    out << "  " << order[k] << ": " << b.runs << " run" << (b.runs == 1 ? "" : "s") << ", Cv "
        << format_value(b.Cv_lo);
    if (b.Cv_hi > b.Cv_lo) out << " .. " << format_value(b.Cv_hi);
    out << ", N = " << b.agents << ", starts " << b.start << "\n";
  }
  if (order.size() > shown) out << "  ... and " << order.size() - shown << " more branches\n";
}

// The engine's speed per system size, with `concurrent` runs at once: a run's cost is its
// agent-steps over the rate measured at its own size.
struct MeasuredRates {
  int concurrent = 1;
  std::map<int, double> rate;  ///< agent-steps/s per thread, by N

  /// Seconds per agent-step at `n` agents: the rate of the nearest timed size.
  double seconds_per_step(int n) const {
    auto it = rate.lower_bound(n);
    if (it == rate.end()) --it;
    if (it != rate.begin() && it->first != n) {
      const auto below = std::prev(it);
      if (n - below->first < it->first - n) it = below;
    }
    return 1.0 / it->second;
  }
};

// At most 8 sizes are timed (0.3 s each); the others take the nearest timed size's rate.
// Throws what the engine throws while timing.
MeasuredRates measure_rates(const std::vector<const RunConfig*>& configs, int jobs) {
  MeasuredRates rates;
  rates.concurrent =
      std::max(1, std::min(jobs, static_cast<int>(std::thread::hardware_concurrency())));
  std::map<int, const RunConfig*> sizes;
  for (const RunConfig* config : configs) sizes.try_emplace(config->particle_count(), config);
  const std::size_t stride = (sizes.size() + 7) / 8;
  std::size_t k = 0;
  for (const auto& [n, config] : sizes)
    if (k++ % stride == 0 || n == sizes.rbegin()->first) {
      try {
        rates.rate[n] = measure_throughput(*config, rates.concurrent);
      } catch (const std::exception& error) {
        throw std::runtime_error("timing a run of " + std::to_string(n) +
                                 " particles: " + error.what());
      }
    }
  return rates;
}

// Runs that wait for the steady-state rule meet it later than their first chance; the
// finished ones in the database say how much later (this study's, else any study's).
struct SteadyStateFactor {
  double factor = 1;
  std::string note;
};

SteadyStateFactor learn_steady_factor(Store* store, const std::string& study,
                                      const std::string& db_path) {
  SteadyStateFactor steady{1, "no finished steady-state runs in " + db_path +
                                  " to learn from: each run taken as steady at its first chance "
                                  "(a lower bound)"};
  if (!store) return steady;
  try {
    Store::SteadyStateLateness late = store->steady_state_lateness(study);
    std::string whose = "study " + study;
    if (late.runs < 3) late = store->steady_state_lateness(), whose = db_path;
    if (late.runs >= 3) {
      steady.factor = std::max(1.0, late.factor);
      char text[64];
      std::snprintf(text, sizeof text, "%.2fx", steady.factor);
      steady.note = "the " + std::to_string(late.runs) + " finished steady-state runs of " + whose +
                    " took " + text +
                    " their first-chance agent-steps; the expected figures use that";
    }
  } catch (const StoreError&) {
  }
  return steady;
}

// Agent-steps and seconds on one thread, expected and at most.
struct WorkCost {
  double steps = 0, steps_most = 0, seconds = 0, seconds_most = 0;

  void add(const WorkCost& c) {
    steps += c.steps, steps_most += c.steps_most;
    seconds += c.seconds, seconds_most += c.seconds_most;
  }
};

struct StudyEstimate {
  WorkCost total;
  double critical_path = 0, critical_path_most = 0;  ///< the longest chain's seconds
};

StudyEstimate estimate(const RunGraph& graph, const Study::DynamicEstimate& dynamic,
                       const MeasuredRates& rates, const SteadyStateFactor& steady) {
  const auto cost_of = [&](const RunConfig& config) {
    const RunCost cost = run_cost(config);
    const bool waits = !config.slurry() && config.control().wait_for_steady;
    const double per_step = rates.seconds_per_step(config.particle_count());
    return WorkCost{cost.expected_particle_steps(), cost.max_particle_steps(),
                    cost.expected_particle_steps() * (waits ? steady.factor : 1.0) * per_step,
                    cost.max_particle_steps() * per_step};
  };
  StudyEstimate e;
  // Time of the chain ending at each node: chained runs cannot overlap.
  std::vector<double> path(graph.size(), 0), path_most(graph.size(), 0);
  for (std::size_t i = 0; i < graph.size(); ++i) {
    const RunNode& node = graph.node(i);
    if (node.external) continue;
    const WorkCost c = cost_of(node.config);
    e.total.add(c);
    path[i] = c.seconds + (node.parent ? path[*node.parent] : 0);
    path_most[i] = c.seconds_most + (node.parent ? path_most[*node.parent] : 0);
    e.critical_path = std::max(e.critical_path, path[i]);
    e.critical_path_most = std::max(e.critical_path_most, path_most[i]);
  }
  double longest_run = 0, longest_run_most = 0;
  for (const RunConfig& probe : dynamic.configs) {
    const WorkCost c = cost_of(probe);
    e.total.add(c);
    longest_run = std::max(longest_run, c.seconds);
    longest_run_most = std::max(longest_run_most, c.seconds_most);
  }
  // Rounds that wait for one another after a branch's chain lengthen the critical path.
  e.critical_path += static_cast<double>(dynamic.rounds) * longest_run;
  e.critical_path_most += static_cast<double>(dynamic.rounds) * longest_run_most;
  return e;
}

void print_estimate(const StudyEstimate& e, const MeasuredRates& rates,
                    const SteadyStateFactor& steady, int jobs, bool remote, std::ostream& out) {
  out << "cost: " << format_scientific(e.total.steps)
      << " agent-steps at the first chance of every steady state ("
      << format_scientific(e.total.steps_most) << " if no run meets the rule before its cap)\n";
  out << "engine: ";
  for (auto it = rates.rate.begin(); it != rates.rate.end(); ++it)
    out << (it == rates.rate.begin() ? "" : ", ") << format_scientific(it->second)
        << " at N = " << it->first;
  out << " agent-steps/s per thread, " << rates.concurrent << " run"
      << (rates.concurrent == 1 ? "" : "s") << " at a time (measured now)\n";
  out << "steady state: " << steady.note << "\n";
  // Locally, more jobs than CPUs share them: the runs at once are the CPUs.
  const int slots = remote ? jobs : rates.concurrent;
  const double wall = std::max(e.total.seconds / slots, e.critical_path);
  const double wall_most = std::max(e.total.seconds_most / slots, e.critical_path_most);
  out << "work: " << format_duration(e.total.seconds) << " on one thread (at most "
      << format_duration(e.total.seconds_most) << ")\n";
  out << "estimate with "
      << (remote ? std::to_string(jobs) + " worker slots" : "--jobs " + std::to_string(jobs))
      << (!remote && jobs > rates.concurrent ? " on " + std::to_string(rates.concurrent) + " CPUs"
                                             : "")
      << ": " << format_duration(wall) << " (at most " << format_duration(wall_most)
      << "; the longest chain alone takes " << format_duration(e.critical_path) << ")\n";
}

void print_already_done(Store* store, const RunGraph& graph, const std::string& db_path,
                        std::ostream& out) {
  if (!store) return;
  try {
    std::size_t done = 0;
    for (const RunNode& node : graph.nodes())
      if (!node.external && store->status(node.run_id) == RunStatus::done) ++done;
    out << "already done in " << db_path << ": " << done << " of " << graph.run_count()
        << " runs\n";
  } catch (const StoreError&) {
  }
}

// The database read-only, if it exists and opens; nullptr otherwise (the dry run goes on).
std::unique_ptr<Store> open_if_present(const std::string& db_path) {
  if (!std::filesystem::exists(db_path)) return nullptr;
  try {
    return std::make_unique<Store>(db_path, Store::Access::read_only);
  } catch (const StoreError&) {
    return nullptr;
  }
}

}  // namespace

void print_dry_run(const Study& study, const RunGraph& graph, int jobs, bool remote,
                   std::ostream& out, const std::string& db_path) {
  print_summary(study, graph, out);

  // Configs to time, one per system size, and the dynamic runs' configs with the graph's.
  std::vector<const RunConfig*> configs;
  for (const RunNode& node : graph.nodes())
    if (!node.external) configs.push_back(&node.config);
  const Study::DynamicEstimate dynamic = study.dynamic_estimate(graph);
  for (const RunConfig& probe : dynamic.configs) configs.push_back(&probe);
  if (configs.empty()) return;

  MeasuredRates rates;
  try {
    rates = measure_rates(configs, jobs);
  } catch (const std::exception& error) {
    out << "engine throughput unknown: " << error.what() << "\n";
    return;
  }
  const std::unique_ptr<Store> store = open_if_present(db_path);
  const SteadyStateFactor steady =
      learn_steady_factor(store.get(), study.definition().name, db_path);
  if (dynamic.runs > 0)
    out << "  + " << dynamic.runs << " " << dynamic.noun << " " << dynamic.bound << ": "
        << dynamic.explanation << "\n";
  print_estimate(estimate(graph, dynamic, rates, steady), rates, steady, jobs, remote, out);
  print_already_done(store.get(), graph, db_path, out);
}

}  // namespace sweep::orchestrator
