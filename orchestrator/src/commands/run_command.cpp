#include "sweep/orchestrator/commands/run_command.hpp"

#include <cstdio>
#include <filesystem>
#include <ostream>
#include <set>
#include <stop_token>
#include <thread>

#include "dry_run.hpp"
#include "sweep/engine/circular_arena.hpp"
#include "sweep/engine/errors.hpp"
#include "sweep/orchestrator/config/config_overrides.hpp"
#include "sweep/orchestrator/execution/engine_run_executor.hpp"
#include "sweep/orchestrator/execution/scheduler.hpp"
#include "sweep/orchestrator/execution/stop_signal.hpp"
#include "sweep/orchestrator/graph/cost_estimate.hpp"
#include "sweep/orchestrator/graph/run_graph_dot.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "sweep/orchestrator/studies/study_kinds.hpp"
#include "sweep/orchestrator/studies/study_size.hpp"
#include "writer_lock.hpp"

namespace sweep::orchestrator {
namespace {

int default_jobs() {
  const unsigned cores = std::thread::hardware_concurrency();
  return cores > 0 ? static_cast<int>(cores) : 1;
}

// Placements that cannot succeed are bad input, refused before the database is written:
// each first run of a chain (the others start from a state) that starts from scratch is
// placed once here, where that is cheap (up to kPlacedAtValidation agents); the placement
// is deterministic for its seed, so the run would meet the same failure.
constexpr long kPlacedAtValidation = 5000;

void check_placements(const RunGraph& graph, const std::string& study_file) {
  std::set<std::string> placed;
  for (const RunNode& node : graph.nodes()) {
    if (node.external || node.parent || node.config.is_slurry()) continue;
    if (node.config.particle_count() > kPlacedAtValidation) continue;
    const engine::ArenaParams& arena = node.config.sim.arena;
    char key[160];
    std::snprintf(key, sizeof key, "%.17g %.17g %d %.17g %llu", arena.R, arena.density, arena.N,
                  node.config.sim.model.d, static_cast<unsigned long long>(arena.seed));
    if (!placed.insert(key).second) continue;
    try {
      engine::initial_state(node.config.sim);
    } catch (const engine::ParameterError& error) {
      throw ConfigError(study_file + ": run " + node.point + " (" + node.branch +
                        "): its agents cannot be placed: " + error.what());
    }
  }
}

}  // namespace

int run_study(const RunStudyOptions& options, std::ostream& out, std::ostream& err, bool terminal) {
  const int jobs =
      options.remote ? options.remote->slots : (options.jobs > 0 ? options.jobs : default_jobs());
  std::unique_ptr<Study> study;
  RunGraph graph;
  // Everything about the input is checked before the database is opened or created.
  try {
    check_database_path(options.db_path);
    if (options.overrides.empty()) {
      study = load_study(options.study_file);
    } else {
      nlohmann::json document = read_json_file(options.study_file);
      apply_overrides(document, options.overrides);
      study = parse_study(document, options.study_file + " (with --set)");
    }
    const std::vector<std::string> external = study->external_run_ids();
    std::unique_ptr<Store> reader;
    if (!external.empty()) {
      if (!std::filesystem::exists(options.db_path))
        throw ConfigError(options.study_file + ": /base: starts from run " + external.front() +
                          " of database " + options.db_path + ", which does not exist");
      reader = std::make_unique<Store>(options.db_path, Store::Access::read_only);
    }
    graph = study->expand([&](const std::string& run_id) -> std::optional<RunConfig> {
      return reader ? reader->done_run_config(run_id) : std::nullopt;
    });
    double most = 0;  // agent-steps of every run at its cap, the dynamic ones' bound too
    for (const RunNode& node : graph.nodes())
      if (!node.external) most += run_cost(node.config).max_particle_steps();
    for (const RunConfig& config : study->dynamic_estimate(graph).configs)
      most += run_cost(config).max_particle_steps();
    check_study_cost(most, options.study_file);
    check_placements(graph, options.study_file);
  } catch (const ConfigError& error) {
    err << "error: " << error.what() << "\n";
    return 2;
  } catch (const StoreError& error) {
    err << "error: " << error.what() << "\n";
    return 2;
  }

  if (options.dry_run) {
    if (options.dot)
      out << run_graph_dot(study->definition().name, graph);
    else
      print_dry_run(*study, graph, jobs, options.remote != nullptr, out, options.db_path);
    return 0;
  }
  // The command that resumes this one: same file, database and overrides.
  const std::string resume_command = "sweep run " + options.study_file + " --db " +
                                     options.db_path + overrides_as_options(options.overrides);

  try {
    // The lock first: a second writer is refused before it migrates or writes anything.
    const std::filesystem::path folder = std::filesystem::path(options.db_path).parent_path();
    std::error_code folder_error;
    if (!folder.empty()) std::filesystem::create_directories(folder, folder_error);
    if (folder_error)
      throw StoreError(options.db_path + ": cannot create the folder " + folder.string() + ": " +
                       folder_error.message());
    WriterLock lock(options.db_path);
    Store store(options.db_path, Store::Access::read_write);
    const StudyDefinition& def = study->definition();
    store.register_study(def, graph);
    const std::size_t static_nodes = graph.size();
    study->restore(graph, store.probes(def.name));
    if (graph.size() > static_nodes) {
      std::vector<std::size_t> restored;
      for (std::size_t i = static_nodes; i < graph.size(); ++i) restored.push_back(i);
      store.add_runs(def, graph, restored);
    }

    std::stop_source stop;  // Ctrl-C and SIGTERM request it; nothing else does
    StopSignalHandlers handlers(stop);
    std::unique_ptr<ProgressDisplay> display = make_progress_display(out, terminal);
    const Study::DynamicEstimate dynamic_runs = study->dynamic_estimate(graph);
    const bool dynamic = dynamic_runs.runs > 0;
    display->message(
        "study " + def.name + " (" + def.kind + "): " + std::to_string(graph.run_count()) +
        " runs" + (dynamic ? " and the " + dynamic_runs.noun + " their outcomes call for" : "") +
        ", " + (options.remote ? options.remote->description : "--jobs " + std::to_string(jobs)) +
        ", database " + options.db_path);
    EngineRunExecutor executor(store, options.checkpoint_interval_s);
    StoreLedger ledger(store);
    const std::unique_ptr<Dispatcher> dispatcher =
        options.remote ? options.remote->connect(store, stop)
                       : std::make_unique<ThreadPoolDispatcher>(jobs, executor);
    Scheduler scheduler(*study, graph, ledger, *dispatcher,
                        SchedulerOptions{jobs, options.retry_failed, options.threads_per_run},
                        display.get());
    const SchedulerReport report = scheduler.run(stop.get_token());

    if (report.store_fault.empty()) store.finish_writing();
    for (const std::string& line : study->report()) display->message(line);
    display->message(std::to_string(report.executed) + " runs executed, " +
                     std::to_string(report.already_done) + " were already done, " +
                     std::to_string(report.failed) + " failed, " + std::to_string(report.blocked) +
                     " blocked");
    for (const std::string& failure : report.failures) err << "failed: " << failure << "\n";
    if (!report.store_fault.empty()) {
      err << "error: the database failed during the run, so no more runs were started: "
          << report.store_fault << "\n(database " << options.db_path
          << "; runs in flight were stopped and checkpointed where the database allowed; "
             "fix the cause, then `"
          << resume_command << "` resumes)\n";
      return kExitStoreFault;
    }
    if (report.stopped) {
      err << "stopped: " << report.interrupted << " runs checkpointed; `" << resume_command
          << "` resumes\n";
      return kExitStopped;
    }
    return report.failed + report.blocked > 0 ? 1 : 0;
  } catch (const StoreError& error) {
    err << "error: " << error.what() << "\n";
    return 2;
  } catch (const ConfigError& error) {
    err << "error: " << error.what() << "\n";
    return 2;
  }
}

}  // namespace sweep::orchestrator
