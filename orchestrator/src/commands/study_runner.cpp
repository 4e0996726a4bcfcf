#include "sweep/orchestrator/config/text_format.hpp"
#include "sweep/orchestrator/commands/study_runner.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <ostream>
#include <stop_token>
#include <thread>

#include "sweep/orchestrator/config/config_overrides.hpp"
#include "sweep/orchestrator/graph/cost_estimate.hpp"
#include "sweep/orchestrator/execution/engine_run_executor.hpp"
#include "sweep/orchestrator/graph/run_graph_dot.hpp"
#include "sweep/orchestrator/execution/scheduler.hpp"
#include "sweep/orchestrator/execution/stop_signal.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "sweep/orchestrator/studies/study_file.hpp"
#include "sweep/orchestrator/studies/study_size.hpp"
#include "sweep/orchestrator/config/value_list.hpp"

namespace sweep::orchestrator {
namespace {

// Readers warn about a damaged database (`sweep run` refuses one) and go on.
void warn_if_damaged(Store& store, const std::string& db_path, std::ostream& err) {
  std::string check = store.quick_check();
  if (check == "ok") return;
  std::replace(check.begin(), check.end(), '\n', ' ');
  err << "warning: " << db_path << " is damaged (quick_check: " << check.substr(0, 300)
      << "); what it reports may be wrong or incomplete; recover it with `sqlite3 " << db_path
      << " .recover | sqlite3 recovered.db`\n";
}

// One `sweep run` writes to a database at a time: an open-file-description lock on a file
// beside it (the kernel drops it when the process dies, even by kill -9).
struct flock whole_file_lock(short type) {
  struct flock lock {};
  lock.l_type = type;
  lock.l_whence = SEEK_SET;
  return lock;
}

// The lock file is named after the resolved database file, so that a symlink or a `./`
// path to the same database meets the same lock.
class WriterLock {
 public:
  explicit WriterLock(const std::string& db_path)
      : path_(resolved_database_path(db_path) + ".lock") {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw StoreError(path_ + ": cannot create the lock file: " + std::strerror(errno));
    struct flock lock = whole_file_lock(F_WRLCK);
    if (::fcntl(fd_, F_OFD_SETLK, &lock) != 0) {
      ::close(fd_);
      throw StoreError(db_path +
                       ": another `sweep run` is writing to this database; wait for "
                       "it, or use another --db");
    }
  }
  ~WriterLock() { ::close(fd_); }
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

// True while some `sweep run` holds the writer lock (tested, never taken).
bool writer_active(const std::string& db_path) {
  const int fd = ::open((resolved_database_path(db_path) + ".lock").c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  struct flock lock = whole_file_lock(F_WRLCK);
  const bool held = ::fcntl(fd, F_OFD_GETLK, &lock) == 0 && lock.l_type != F_UNLCK;
  ::close(fd);
  return held;
}

std::string scientific(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2g", x);
  return text;
}

int default_jobs() {
  const unsigned cores = std::thread::hardware_concurrency();
  return cores > 0 ? static_cast<int>(cores) : 1;
}

// `jobs`: the --jobs of a local run, or the worker slots of an MPI run (remote), which
// run on other machines' CPUs.
void print_dry_run(const Study& study, const RunGraph& graph, int jobs, bool remote,
                   std::ostream& out, const std::string& db_path) {
  const StudyDefinition& def = study.definition();
  out << "study " << def.name << " (" << def.kind << "): " << graph.run_count() << " runs in "
      << graph.chain_count() << " chain" << (graph.chain_count() == 1 ? "" : "s")
      << ", longest chain " << graph.longest_chain() << " runs\n";
  if (!def.description.empty()) out << "  " << def.description << "\n";

  // Branches in order of first appearance.
  struct Branch {
    std::size_t runs = 0;
    double Cv_lo = INFINITY, Cv_hi = -INFINITY;
    std::string start;
    int agents = 0;
  };
  std::vector<std::string> order;
  std::map<std::string, Branch> branches;
  for (const RunNode& node : graph.nodes()) {
    if (node.external) continue;
    auto [it, fresh] = branches.try_emplace(node.branch);
    if (fresh) order.push_back(node.branch);
    Branch& b = it->second;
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
    const Branch& b = branches[order[k]];
    out << "  " << order[k] << ": " << b.runs << " run" << (b.runs == 1 ? "" : "s") << ", Cv "
        << format_value(b.Cv_lo);
    if (b.Cv_hi > b.Cv_lo) out << " .. " << format_value(b.Cv_hi);
    out << ", N = " << b.agents << ", starts " << b.start << "\n";
  }
  if (order.size() > shown) out << "  ... and " << order.size() - shown << " more branches\n";

  // Configs to time, one per system size, and the dynamic runs' configs with the graph's.
  std::vector<const RunConfig*> configs;
  for (const RunNode& node : graph.nodes())
    if (!node.external) configs.push_back(&node.config);
  const Study::DynamicEstimate dynamic = study.dynamic_estimate(graph);
  for (const RunConfig& probe : dynamic.configs) configs.push_back(&probe);
  if (configs.empty()) return;

  // The engine's speed at each system size, with as many runs at once as will run: a run's
  // cost is its agent-steps over the rate measured at its own size.
  const int concurrent =
      std::max(1, std::min(jobs, static_cast<int>(std::thread::hardware_concurrency())));
  std::map<int, const RunConfig*> sizes;
  for (const RunConfig* config : configs) sizes.try_emplace(config->particle_count(), config);
  std::map<int, double> rate;
  try {
    // At most 8 sizes are timed (0.3 s each); the others take the nearest timed size's rate.
    const std::size_t stride = (sizes.size() + 7) / 8;
    std::size_t k = 0;
    for (const auto& [n, config] : sizes)
      if (k++ % stride == 0 || n == sizes.rbegin()->first)
        rate[n] = measure_throughput(*config, concurrent);
  } catch (const std::exception& error) {
    out << "engine throughput unknown: " << error.what() << "\n";
    return;
  }
  const auto seconds_per_step = [&](int n) {
    auto it = rate.lower_bound(n);
    if (it == rate.end()) --it;
    if (it != rate.begin() && it->first != n) {
      const auto below = std::prev(it);
      if (n - below->first < it->first - n) it = below;
    }
    return 1.0 / it->second;
  };

  // Runs that wait for the steady-state rule meet it later than their first chance; the
  // finished ones in this database say how much later (this study's, else any study's).
  double steady_factor = 1;
  std::string steady_note =
      "no finished steady-state runs in " + db_path +
      " to learn from: each run taken as steady at its first chance (a lower bound)";
  if (std::filesystem::exists(db_path)) {
    try {
      Store store(db_path, Store::Access::read_only);
      Store::SteadyStateLateness late = store.steady_state_lateness(def.name);
      std::string whose = "study " + def.name;
      if (late.runs < 3) late = store.steady_state_lateness(), whose = db_path;
      if (late.runs >= 3) {
        steady_factor = std::max(1.0, late.factor);
        char text[64];
        std::snprintf(text, sizeof text, "%.2fx", steady_factor);
        steady_note = "the " + std::to_string(late.runs) + " finished steady-state runs of " +
                      whose + " took " + text +
                      " their first-chance agent-steps; the expected figures use that";
      }
    } catch (const StoreError&) {
    }
  }
  // One run's agent-steps and seconds on one thread, expected and at most.
  struct Cost {
    double steps = 0, steps_most = 0, seconds = 0, seconds_most = 0;
  };
  const auto cost_of = [&](const RunConfig& config) {
    const RunCost cost = run_cost(config);
    const bool steady = !config.slurry() && config.control().wait_for_steady;
    const double per_step = seconds_per_step(config.particle_count());
    return Cost{cost.expected_particle_steps(), cost.max_particle_steps(),
                cost.expected_particle_steps() * (steady ? steady_factor : 1.0) * per_step,
                cost.max_particle_steps() * per_step};
  };

  Cost total;
  const auto add = [&](const Cost& c) {
    total.steps += c.steps, total.steps_most += c.steps_most;
    total.seconds += c.seconds, total.seconds_most += c.seconds_most;
  };
  // Time of the chain ending at each node: chained runs cannot overlap.
  std::vector<double> path(graph.size(), 0), path_most(graph.size(), 0);
  double critical_path = 0, critical_path_most = 0;
  for (std::size_t i = 0; i < graph.size(); ++i) {
    const RunNode& node = graph.node(i);
    if (node.external) continue;
    const Cost c = cost_of(node.config);
    add(c);
    path[i] = c.seconds + (node.parent ? path[*node.parent] : 0);
    path_most[i] = c.seconds_most + (node.parent ? path_most[*node.parent] : 0);
    critical_path = std::max(critical_path, path[i]);
    critical_path_most = std::max(critical_path_most, path_most[i]);
  }
  if (dynamic.runs > 0) {
    out << "  + " << dynamic.runs << " " << dynamic.noun << " " << dynamic.bound << ": "
        << dynamic.explanation << "\n";
    double longest_run = 0, longest_run_most = 0;
    for (const RunConfig& probe : dynamic.configs) {
      const Cost c = cost_of(probe);
      add(c);
      longest_run = std::max(longest_run, c.seconds);
      longest_run_most = std::max(longest_run_most, c.seconds_most);
    }
    // Rounds that wait for one another after a branch's chain lengthen the critical path.
    critical_path += static_cast<double>(dynamic.rounds) * longest_run;
    critical_path_most += static_cast<double>(dynamic.rounds) * longest_run_most;
  }
  out << "cost: " << scientific(total.steps) << " agent-steps at the first chance of every "
      << "steady state (" << scientific(total.steps_most)
      << " if no run meets the rule before its cap)\n";
  out << "engine: ";
  for (auto it = rate.begin(); it != rate.end(); ++it)
    out << (it == rate.begin() ? "" : ", ") << scientific(it->second) << " at N = " << it->first;
  out << " agent-steps/s per thread, " << concurrent << " run" << (concurrent == 1 ? "" : "s")
      << " at a time (measured now)\n";
  out << "steady state: " << steady_note << "\n";
  // Locally, more jobs than CPUs share them: the runs at once are the CPUs.
  const int slots = remote ? jobs : concurrent;
  const double wall = std::max(total.seconds / slots, critical_path);
  const double wall_most = std::max(total.seconds_most / slots, critical_path_most);
  out << "work: " << format_duration(total.seconds) << " on one thread (at most "
      << format_duration(total.seconds_most) << ")\n";
  out << "estimate with "
      << (remote ? std::to_string(jobs) + " worker slots" : "--jobs " + std::to_string(jobs))
      << (!remote && jobs > concurrent ? " on " + std::to_string(concurrent) + " CPUs" : "") << ": "
      << format_duration(wall) << " (at most " << format_duration(wall_most)
      << "; the longest chain alone takes " << format_duration(critical_path) << ")\n";
  if (std::filesystem::exists(db_path)) {
    try {
      Store store(db_path, Store::Access::read_only);
      std::size_t done = 0;
      for (const RunNode& node : graph.nodes())
        if (!node.external && store.status(node.run_id) == RunStatus::done) ++done;
      out << "already done in " << db_path << ": " << done << " of " << graph.run_count()
          << " runs\n";
    } catch (const StoreError&) {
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

int show_status(const std::string& db_path, const std::string& study, std::ostream& out,
                std::ostream& err) {
  try {
    check_database_path(db_path);
    Store store(db_path, Store::Access::read_only);
    const std::vector<StudyProgress> studies = store.progress(study);
    if (studies.empty()) {
      if (!study.empty()) {
        err << "error: no study named '" << study << "' in " << db_path;
        std::string known;
        for (const StudyProgress& p : store.progress())
          known += (known.empty() ? "" : ", ") + p.name;
        err << (known.empty() ? "" : "; known studies: " + known) << "\n";
        return 2;
      }
      out << db_path << ": no studies yet\n";
      return 0;
    }
    warn_if_damaged(store, db_path, err);
    const bool active = writer_active(db_path);
    out << db_path << ": "
        << (active ? "a `sweep run` is writing to it now" : "no `sweep run` active") << "\n";
    for (const StudyProgress& p : studies) {
      const auto count = [&](const char* status) {
        auto it = p.runs_by_status.find(status);
        // Rows left 'running' by a process that is gone are runs waiting to resume.
        if (!active && std::string(status) == "running") return 0L;
        if (!active && std::string(status) == "pending") {
          auto running = p.runs_by_status.find("running");
          return (it == p.runs_by_status.end() ? 0L : it->second) +
                 (running == p.runs_by_status.end() ? 0L : running->second);
        }
        return it == p.runs_by_status.end() ? 0L : it->second;
      };
      out << p.name << " (" << p.kind << "): " << count("done") << "/" << p.total << " done, "
          << count("running") << " running, " << count("pending") << " pending, " << count("failed")
          << " failed, " << count("blocked") << " blocked\n";
      const double total_work = p.done_particle_steps + p.remaining_particle_steps;
      if (total_work > 0) {
        char line[160];
        std::snprintf(line, sizeof line, "  work: %.0f%% of %s agent-steps (estimated)",
                      100 * p.done_particle_steps / total_work, scientific(total_work).c_str());
        out << line;
        if (p.remaining_particle_steps > 0 && p.done_wall_s > 0) {
          // Rate per run from the runs done; as many in parallel as are running now.
          const double rate = p.done_particle_steps / p.done_wall_s;
          const double parallel = std::max(1L, count("running"));
          out << ", ETA " << format_duration(p.remaining_particle_steps / (rate * parallel))
              << (active ? "" : " once resumed (at the rate of one run at a time)");
        }
        out << "\n";
      }
      out << "  updated " << p.updated << "\n";
    }
    return 0;
  } catch (const StoreError& error) {
    err << "error: " << error.what() << "\n";
    return 2;
  }
}

namespace {

std::string csv_field(const std::optional<std::string>& value) {
  if (!value) return "";
  const std::string& v = *value;
  if (v.find_first_of(",\"\n\r") == std::string::npos) return v;
  std::string quoted = "\"";
  for (char c : v) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

}  // namespace

int run_query(const std::string& db_path, const std::string& sql, bool csv, std::ostream& out,
              std::ostream& err, double timeout_s) {
  try {
    check_database_path(db_path);
    Store store(db_path, Store::Access::read_only);
    warn_if_damaged(store, db_path, err);
    store.set_query_timeout(timeout_s);
    using Row = std::vector<std::optional<std::string>>;
    std::size_t rows = 0;
    if (csv) {
      const auto print = [&](const Row& row) {
        for (std::size_t c = 0; c < row.size(); ++c) out << (c ? "," : "") << csv_field(row[c]);
        out << "\n";
      };
      store.query(
          sql,
          [&](const std::vector<std::string>& columns) {
            print(Row(columns.begin(), columns.end()));
          },
          [&](const Row& row) {
            print(row);
            ++rows;
          });
      return 0;
    }
    // Aligned: the column widths from the first rows; later rows stream past (a longer
    // value only shifts its line), so the answer is never held whole in memory.
    constexpr std::size_t kRowsMeasured = 1000;
    Row header;
    std::vector<Row> first;
    std::vector<std::size_t> width;
    bool flushed = false;
    const auto print_row = [&](const Row& row) {
      for (std::size_t c = 0; c < row.size(); ++c) {
        const std::string text = row[c] ? *row[c] : "NULL";
        out << (c ? "  " : "") << text;
        if (c + 1 < row.size() && text.size() < width[c])
          out << std::string(width[c] - text.size(), ' ');
      }
      out << "\n";
    };
    const auto flush = [&] {
      flushed = true;
      for (const Row& row : first)
        for (std::size_t c = 0; c < row.size(); ++c)
          width[c] = std::max(width[c], row[c] ? row[c]->size() : 4);
      print_row(header);
      Row rule;
      for (std::size_t w : width) rule.emplace_back(std::string(w, '-'));
      print_row(rule);
      for (const Row& row : first) print_row(row);
      first.clear();
    };
    store.query(
        sql,
        [&](const std::vector<std::string>& columns) {
          header.assign(columns.begin(), columns.end());
          for (const std::string& name : columns) width.push_back(name.size());
        },
        [&](const Row& row) {
          ++rows;
          if (flushed) return print_row(row);
          first.push_back(row);
          if (first.size() == kRowsMeasured) flush();
        });
    if (!flushed) flush();
    out << "(" << rows << " row" << (rows == 1 ? "" : "s") << ")\n";
    return 0;
  } catch (const StoreError& error) {
    const std::string what = error.what();
    if (what.find("readonly") != std::string::npos ||
        what.find("not authorized") != std::string::npos)
      err << "error: `sweep query` opens the database read-only by design, so that no query "
             "can change a study's results (SQLite: "
          << what
          << "); `sweep run` is the one writer. To experiment, query a copy: sqlite3 COPY.db\n";
    else
      err << "error: " << what << "\n";
    return 2;
  }
}

}  // namespace sweep::orchestrator
