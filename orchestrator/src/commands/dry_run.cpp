#include "dry_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "sweep/orchestrator/config/text_format.hpp"
#include "sweep/orchestrator/graph/cost_estimate.hpp"
#include "sweep/orchestrator/graph/schedule_estimate.hpp"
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

// The engine's speed per second clock and system size, with `concurrent` runs at once: a
// run's cost is its agent-steps over the rate measured at its own clock and size, and at the
// threads it holds.
struct MeasuredRates {
  using Key = std::pair<int, int>;  ///< (crowd_interval, N)
  int concurrent = 1;
  std::map<Key, double> rate;   ///< agent-steps/s per thread, `concurrent` runs at once
  std::map<Key, double> alone;  ///< agent-steps/s of one run alone on `concurrent` threads

  /// Seconds per agent-step at `n` agents on clock `k` and `threads` threads: the rates of
  /// the nearest timed size of that clock; between one thread and all `concurrent`, the
  /// speed taken as linear in the threads (measured at both ends).
  double seconds_per_step(int k, int n, int threads) const {
    const auto first = rate.lower_bound({k, 0}), last = rate.lower_bound({k + 1, 0});
    auto it = rate.lower_bound({k, n});
    if (it == last) --it;
    if (it != first && it->first.second != n) {
      const auto below = std::prev(it);
      if (n - below->first.second < it->first.second - n) it = below;
    }
    const auto lone = alone.find(it->first);
    if (threads <= 1 || concurrent <= 1 || lone == alone.end()) return 1.0 / it->second;
    // A run given more threads is not taken as slower than on one (a busy machine's timing).
    const double all = std::max(lone->second, it->second);
    const double share = std::min(1.0, (threads - 1.0) / (concurrent - 1.0));
    return 1.0 / (it->second + share * (all - it->second));
  }
  /// More than one clock among the timed runs (the printout names each rate's).
  bool several_clocks() const { return rate.begin()->first.first != rate.rbegin()->first.first; }
};

// Per clock at most 8 sizes are timed (0.3 s each, and as long again for a run alone on
// every thread); the others take the nearest timed size's rates. Throws what the engine
// throws while timing.
MeasuredRates measure_rates(const std::vector<const RunConfig*>& configs, int jobs) {
  MeasuredRates rates;
  rates.concurrent =
      std::max(1, std::min(jobs, static_cast<int>(std::thread::hardware_concurrency())));
  std::map<int, std::map<int, const RunConfig*>> clocks;  // clock -> size -> a config
  for (const RunConfig* config : configs)
    clocks[config->crowd_interval()].try_emplace(config->particle_count(), config);
  for (const auto& [k, sizes] : clocks) {
    const std::size_t stride = (sizes.size() + 7) / 8;
    std::size_t i = 0;
    for (const auto& [n, config] : sizes)
      if (i++ % stride == 0 || n == sizes.rbegin()->first) {
        try {
          rates.rate[{k, n}] = measure_throughput(*config, rates.concurrent);
          if (rates.concurrent > 1)
            rates.alone[{k, n}] = measure_lone_throughput(*config, rates.concurrent);
        } catch (const std::exception& error) {
          throw std::runtime_error("timing a run of " + std::to_string(n) +
                                   " particles: " + error.what());
        }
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

// Agent-steps, expected and at most.
struct WorkCost {
  double steps = 0, steps_most = 0;
};

struct StudyEstimate {
  WorkCost total;
  double seconds = 0, seconds_most = 0;  ///< on one thread, the runs side by side
  double wall = 0, wall_most = 0;        ///< the simulated schedule
  double critical_path = 0;              ///< the longest chain alone, on all threads
};

// A run of the simulated schedule: its agent-steps at the steady state's first chance, the
// expected ones (scaled by its lateness), at most, and its agents.
struct PlannedRun {
  double first_chance = 0, steps = 0, steps_most = 0;
  int agents = 0;
  int clock = 1;  ///< its crowd_interval
};

PlannedRun plan(const RunConfig& config, const SteadyStateFactor& steady) {
  const RunCost cost = run_cost(config);
  const bool waits = !config.slurry() && config.control().wait_for_steady;
  return {.first_chance = cost.expected_particle_steps(),
          .steps = cost.expected_particle_steps() * (waits ? steady.factor : 1.0),
          .steps_most = cost.max_particle_steps(),
          .agents = config.particle_count(),
          .clock = config.crowd_interval()};
}

// The graph's runs, then the dynamic ones: in `rounds` (refinement), chains of that many
// after the graph's chains that end last, longest first; without rounds (probes), runs that
// wait for nothing.
void add_runs(const RunGraph& graph, const Study::DynamicEstimate& dynamic,
              const SteadyStateFactor& steady, std::vector<ScheduledRun>& runs,
              std::vector<PlannedRun>& planned) {
  std::vector<std::optional<std::size_t>> index(graph.size());
  std::vector<double> path;
  std::vector<bool> leaf;
  for (std::size_t i = 0; i < graph.size(); ++i) {
    const RunNode& node = graph.node(i);
    if (node.external) continue;
    ScheduledRun run;
    if (node.parent && index[*node.parent]) {
      run.parent = index[*node.parent];
      leaf[*run.parent] = false;
    }
    index[i] = runs.size();
    planned.push_back(plan(node.config, steady));
    path.push_back(planned.back().steps + (run.parent ? path[*run.parent] : 0));
    leaf.push_back(true);
    runs.push_back(run);
  }
  std::vector<std::size_t> ends;
  for (std::size_t i = 0; i < leaf.size(); ++i)
    if (leaf[i]) ends.push_back(i);
  std::stable_sort(ends.begin(), ends.end(),
                   [&](std::size_t a, std::size_t b) { return path[a] > path[b]; });
  for (std::size_t k = 0; k < dynamic.configs.size(); ++k) {
    ScheduledRun run;
    if (dynamic.rounds > 0 && k % dynamic.rounds != 0)
      run.parent = runs.size() - 1;
    else if (dynamic.rounds > 0 && !ends.empty())
      run.parent = ends[(k / dynamic.rounds) % ends.size()];
    planned.push_back(plan(dynamic.configs[k], steady));
    runs.push_back(run);
  }
}

StudyEstimate estimate(const RunGraph& graph, const Study::DynamicEstimate& dynamic,
                       const MeasuredRates& rates, const SteadyStateFactor& steady, int jobs,
                       bool remote) {
  std::vector<ScheduledRun> runs;
  std::vector<PlannedRun> planned;
  add_runs(graph, dynamic, steady, runs, planned);
  StudyEstimate e;
  for (const PlannedRun& run : planned) {
    e.total.steps += run.first_chance, e.total.steps_most += run.steps_most;
    e.seconds += run.steps * rates.seconds_per_step(run.clock, run.agents, 1);
    e.seconds_most += run.steps_most * rates.seconds_per_step(run.clock, run.agents, 1);
  }
  // Locally, more jobs than CPUs share them: the runs at once are the CPUs, and the thread
  // pool lends idle ones; MPI worker slots hold one run each, on other machines' CPUs.
  const ScheduleOptions options = remote ? ScheduleOptions{.jobs = jobs, .threads_per_run = 1}
                                         : ScheduleOptions{.jobs = rates.concurrent};
  const int alone = remote ? 1 : rates.concurrent;
  for (bool most : {false, true}) {
    const RunSeconds seconds = [&](std::size_t i, int threads) {
      const PlannedRun& run = planned[i];
      return (most ? run.steps_most : run.steps) *
             rates.seconds_per_step(run.clock, run.agents, threads);
    };
    (most ? e.wall_most : e.wall) = simulate_schedule(runs, options, seconds);
    if (most) continue;
    std::vector<double> path(runs.size(), 0);
    for (std::size_t i = 0; i < runs.size(); ++i) {
      path[i] = seconds(i, alone) + (runs[i].parent ? path[*runs[i].parent] : 0);
      e.critical_path = std::max(e.critical_path, path[i]);
    }
  }
  return e;
}

void print_estimate(const StudyEstimate& e, const MeasuredRates& rates,
                    const SteadyStateFactor& steady, int jobs, bool remote, std::ostream& out) {
  out << "cost: " << format_scientific(e.total.steps)
      << " agent-steps at the first chance of every steady state ("
      << format_scientific(e.total.steps_most) << " if no run meets the rule before its cap)\n";
  // Each rate's clock, where the study has more than one.
  const auto clock_of = [&rates](const MeasuredRates::Key& key) {
    return rates.several_clocks() ? " (crowd_interval " + std::to_string(key.first) + ")"
                                  : std::string();
  };
  out << "engine: ";
  for (auto it = rates.rate.begin(); it != rates.rate.end(); ++it)
    out << (it == rates.rate.begin() ? "" : ", ") << format_scientific(it->second)
        << " at N = " << it->first.second << clock_of(it->first);
  out << " agent-steps/s per thread, " << rates.concurrent << " run"
      << (rates.concurrent == 1 ? "" : "s") << " at a time (measured now)\n";
  if (!rates.alone.empty()) {
    out << "alone: a run on all " << rates.concurrent
        << " threads (a last chain, lent the idle ones) ";
    for (auto it = rates.alone.begin(); it != rates.alone.end(); ++it) {
      char ratio[32];
      std::snprintf(ratio, sizeof ratio, " (%.2fx)", it->second / rates.rate.at(it->first));
      out << (it == rates.alone.begin() ? "" : ", ") << format_scientific(it->second) << ratio
          << " at N = " << it->first.second << clock_of(it->first);
    }
    out << " agent-steps/s, x a thread's of runs side by side, taken as >= 1x (measured now)\n";
  }
  out << "steady state: " << steady.note << "\n";
  out << "work: " << format_duration(e.seconds) << " on one thread (at most "
      << format_duration(e.seconds_most) << ")\n";
  out << "estimate with "
      << (remote ? std::to_string(jobs) + " worker slots" : "--jobs " + std::to_string(jobs))
      << (!remote && jobs > rates.concurrent ? " on " + std::to_string(rates.concurrent) + " CPUs"
                                             : "")
      << ": " << format_duration(e.wall) << " (at most " << format_duration(e.wall_most)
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
  print_estimate(estimate(graph, dynamic, rates, steady, jobs, remote), rates, steady, jobs, remote,
                 out);
  print_already_done(store.get(), graph, db_path, out);
}

}  // namespace sweep::orchestrator
