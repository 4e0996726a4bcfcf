// The scheduler with a test-double executor: dependency order under any --jobs, failures
// block only their dependants, re-running executes nothing, thread allotment, and the
// bisection study driving dynamic runs (with a stop and a resume in the middle).

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <random>
#include <stop_token>
#include <thread>

#include "fake_runs.hpp"
#include "scratch_dir.hpp"
#include "study_session.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "sweep/orchestrator/studies/study_kinds.hpp"

namespace sweep::orchestrator {
namespace {

using nlohmann::json;
using testing::done_with;
using testing::FakeExecutor;
using testing::ScratchDir;
using testing::session;

const char* kHysteresis = R"({
  "name": "h", "kind": "hysteresis", "model": {"R_over_d": 4},
  "run": {"steady_state": {"min_time": 2, "window": 2, "max_time": 6}, "measurement_time": 2},
  "R_over_d": [4, 5, 6], "Cv": {"from": 0.5, "to": 3, "step": 0.5}
})";

std::string scalar(Store& store, const std::string& sql) {
  const QueryTable t = store.query(sql);
  return t.rows.empty() || !t.rows[0][0] ? "NULL" : *t.rows[0][0];
}

TEST(Scheduler, KeepsDependenciesUnderAnyJobs) {
  for (int jobs = 1; jobs <= 8; ++jobs) {
    ScratchDir dir;
    Store store(dir.file("s.db"), Store::Access::read_write);
    std::mt19937 random(jobs);
    std::mutex random_mutex;
    FakeExecutor executor([&](const RunNode&) {
      int sleep_us;
      {
        std::lock_guard lock(random_mutex);
        sleep_us = std::uniform_int_distribution<int>(0, 3000)(random);
      }
      std::this_thread::sleep_for(std::chrono::microseconds(sleep_us));
      return done_with(0.1);
    });
    const SchedulerReport report = session(json::parse(kHysteresis), store, executor, jobs);
    EXPECT_EQ(report.total, 36u);
    EXPECT_EQ(report.executed, 36u) << jobs;
    EXPECT_EQ(report.failed + report.blocked, 0u);
    EXPECT_TRUE(executor.order_violations().empty()) << "jobs " << jobs;
    EXPECT_LE(executor.max_running(), jobs);
    EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM results"), "36");
  }
}

TEST(Scheduler, TheLongestChainStartsFirst) {
  // Three sizes, each a forward-then-backward chain; the largest arena's chain costs most.
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  FakeExecutor executor([](const RunNode&) { return done_with(0.1); });
  session(json::parse(kHysteresis), store, executor, 1);
  const std::vector<std::string> started = executor.started();
  ASSERT_FALSE(started.empty());
  EXPECT_EQ(scalar(store, "SELECT R_over_d FROM runs WHERE run_id = '" + started.front() + "'"),
            "6.0");
}

TEST(Scheduler, RerunningAFinishedStudyExecutesNothing) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  FakeExecutor first([](const RunNode&) { return done_with(0.1); });
  session(json::parse(kHysteresis), store, first, 3);
  FakeExecutor second([](const RunNode&) { return done_with(0.1); });
  const SchedulerReport report = session(json::parse(kHysteresis), store, second, 3);
  EXPECT_TRUE(second.started().empty());
  EXPECT_EQ(report.already_done, 36u);
  EXPECT_EQ(report.executed, 0u);
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM results"), "36");
}

TEST(Scheduler, AFailureBlocksItsDependantsAndTheRestGoesOn) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  const auto fails = [](const RunNode& node) {
    return node.direction == "forward" && node.config.sim.arena.R == 2.0 &&
           node.config.sim.model.Cv == 2.0;
  };
  FakeExecutor executor([&](const RunNode& node) {
    if (fails(node)) {
      RunOutcome o;
      o.kind = RunOutcome::Kind::failed;
      o.error = "blew up (test)";
      return o;
    }
    return done_with(0.1);
  });
  SchedulerReport report = session(json::parse(kHysteresis), store, executor, 4);
  // R/d = 4 forward: Cv 0.5 .. 1.5 done, 2.0 failed, 2.5, 3.0 and the 6 backward blocked.
  EXPECT_EQ(report.failed, 1u);
  EXPECT_EQ(report.blocked, 8u);
  EXPECT_EQ(report.executed, 36u - 9u);
  ASSERT_EQ(report.failures.size(), 1u);
  EXPECT_NE(report.failures[0].find("blew up (test)"), std::string::npos);
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM runs WHERE status = 'blocked'"), "8");
  EXPECT_EQ(scalar(store, "SELECT error FROM runs WHERE status = 'failed'"), "blew up (test)");

  // Without --retry-failed a new session leaves them; with it, they run.
  FakeExecutor again([](const RunNode&) { return done_with(0.1); });
  report = session(json::parse(kHysteresis), store, again, 4);
  EXPECT_TRUE(again.started().empty());
  EXPECT_EQ(report.failed, 1u);
  EXPECT_EQ(report.blocked, 8u);
  report = session(json::parse(kHysteresis), store, again, 4, true);
  EXPECT_EQ(again.started().size(), 9u);
  EXPECT_EQ(report.failed + report.blocked, 0u);
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM runs WHERE status = 'done'"), "36");
}

TEST(Scheduler, FewReadyRunsGetSeveralThreads) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  json one_chain = json::parse(kHysteresis);
  one_chain["R_over_d"] = {4};
  one_chain["directions"] = {"forward"};
  FakeExecutor executor([](const RunNode&) { return done_with(0.1); });
  session(one_chain, store, executor, 4);
  for (int threads : executor.threads_seen()) EXPECT_EQ(threads, 4);

  Store other(dir.file("t.db"), Store::Access::read_write);
  FakeExecutor wide([](const RunNode&) { return done_with(0.1); }, std::chrono::milliseconds(5));
  session(json::parse(R"({"name": "g", "kind": "grid", "model": {"R_over_d": 4},
                          "axes": {"Cv": [0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4]}})"),
          other, wide, 4);
  const std::vector<int> seen = wide.threads_seen();
  ASSERT_EQ(seen.size(), 8u);
  EXPECT_EQ(seen[0], 1);  // 8 ready runs on 4 workers: one thread each
}

// Watches the threads a run is given while it runs: the second grid run (Cv = 1) lasts
// until it is lent the thread the first one (Cv = 0.5) freed, or 10 s.
class ThreadWatchingExecutor : public RunExecutor {
 public:
  RunOutcome execute(const RunTask& task, RunActivity& activity, std::stop_token) override {
    if (task.node.config.sim.model.Cv > 0.75) {
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      while (activity.threads.load() < 2 && std::chrono::steady_clock::now() < until)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      most_threads_long_run = activity.threads.load();
    }
    return done_with(0.1);
  }
  std::atomic<int> most_threads_long_run{0};
};

TEST(Scheduler, IdleThreadsAreLentToTheRunsInFlight) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  ThreadWatchingExecutor executor;
  session(json::parse(R"({"name": "g", "kind": "grid", "model": {"R_over_d": 4},
                          "axes": {"Cv": [0.5, 1]}})"),
          store, executor, 2);
  // Both start with one thread each; when the short one ends, the long one gets its thread.
  EXPECT_EQ(executor.most_threads_long_run.load(), 2);
}

// What an MPI worker rank needs: every run gets exactly threads_per_run threads, so at most
// jobs / threads_per_run runs are in flight, however few or many runs are ready.
TEST(Scheduler, FixedThreadsPerRunAreNeitherSharedOutNorTakenBack) {
  const auto fixed_session = [](const json& document, Store& store, RunExecutor& executor) {
    std::unique_ptr<Study> study = parse_study(document, "s.json");
    RunGraph graph = study->expand({});
    store.register_study(study->definition(), graph);
    SchedulerOptions options{4, false};
    options.threads_per_run = 2;
    return Scheduler(*study, graph, store, executor, options).run();
  };
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  json one_chain = json::parse(kHysteresis);
  one_chain["R_over_d"] = {4};
  one_chain["directions"] = {"forward"};
  FakeExecutor executor([](const RunNode&) { return done_with(0.1); });
  EXPECT_EQ(fixed_session(one_chain, store, executor).executed, 6u);
  for (int threads : executor.threads_seen()) EXPECT_EQ(threads, 2);  // not the 4 free

  Store other(dir.file("t.db"), Store::Access::read_write);
  FakeExecutor wide([](const RunNode&) { return done_with(0.1); }, std::chrono::milliseconds(5));
  EXPECT_EQ(fixed_session(json::parse(R"({"name": "g", "kind": "grid", "model": {"R_over_d": 4},
                                          "axes": {"Cv": [0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4]}})"),
                          other, wide)
                .executed,
            8u);
  for (int threads : wide.threads_seen()) EXPECT_EQ(threads, 2);  // not 1 each on 4 runs
  EXPECT_LE(wide.max_running(), 2);
}

TEST(Scheduler, StopRequestInterruptsAndANewSessionFinishes) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  std::atomic<int> calls{0};
  std::stop_source stop;  // what Ctrl-C requests
  FakeExecutor stopping([&](const RunNode&) {
    if (++calls == 5) stop.request_stop();
    if (stop.stop_requested()) {
      RunOutcome o;
      o.kind = RunOutcome::Kind::interrupted;
      return o;
    }
    return done_with(0.1);
  });
  SchedulerReport report =
      session(json::parse(kHysteresis), store, stopping, 2, false, nullptr, stop.get_token());
  EXPECT_TRUE(report.stopped);
  EXPECT_GE(report.interrupted, 1u);
  EXPECT_LT(report.executed, 36u);
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM runs WHERE status = 'running'"), "0");

  FakeExecutor rest([](const RunNode&) { return done_with(0.1); });
  report = session(json::parse(kHysteresis), store, rest, 2);
  EXPECT_EQ(report.already_done + report.executed, 36u);
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM results"), "36");
}

// A store that fails the way SQLite does when the disk goes away: the first finished run
// cannot be recorded.
class FailingLedger : public StoreLedger {
 public:
  using StoreLedger::StoreLedger;
  void mark_running(const std::string& run_id, int threads) override {
    ++started;
    StoreLedger::mark_running(run_id, threads);
  }
  void record(const FinishedRun&, const AnyRunResult&) override {
    throw StoreError(name() + ": cannot record run results: disk I/O error");
  }
  int started = 0;
};

// Runs until asked to stop (then checkpoints, as the engine executor does), except the
// first run, which is done at once.
class UntilStoppedExecutor : public RunExecutor {
 public:
  RunOutcome execute(const RunTask&, RunActivity&, std::stop_token stop) override {
    if (++calls_ == 1) return testing::done_with(0.1);
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!stop.stop_requested() && std::chrono::steady_clock::now() < give_up)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    RunOutcome o;
    o.kind = RunOutcome::Kind::interrupted;
    if (stop.stop_requested()) ++stopped;
    return o;
  }
  std::atomic<int> stopped{0};

 private:
  std::atomic<int> calls_{0};
};

TEST(Scheduler, AStoreFaultIsReportedAsAFailureNotAsAStop) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  std::unique_ptr<Study> study = parse_study(json::parse(kHysteresis), "s.json");
  RunGraph graph = study->expand({});
  store.register_study(study->definition(), graph);
  FailingLedger ledger(store);
  UntilStoppedExecutor executor;
  ThreadPoolDispatcher pool(3, executor);
  Scheduler scheduler(*study, graph, ledger, pool, SchedulerOptions{3, false});
  std::stop_source signal;  // never requested: nobody pressed Ctrl-C
  const auto started = std::chrono::steady_clock::now();
  const SchedulerReport report = scheduler.run(signal.get_token());
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(10))
      << "the runs in flight were not told to stop";

  EXPECT_FALSE(report.stopped) << "a store fault is not a stop request";
  EXPECT_FALSE(signal.stop_requested());
  EXPECT_NE(report.store_fault.find("disk I/O error"), std::string::npos) << report.store_fault;
  EXPECT_NE(report.store_fault.find(dir.file("s.db")), std::string::npos) << report.store_fault;
  EXPECT_EQ(ledger.started, 3) << "no run may start after the fault";
  EXPECT_EQ(executor.stopped, 2) << "the two runs in flight checkpoint and return";
}

const char* kImpulse = R"({
  "name": "i", "kind": "impulse_bisection", "model": {"R_over_d": 5}, "Cv": 1,
  "run": {"steady_state": {"min_time": 2, "window": 2, "max_time": 6}, "measurement_time": 2},
  "base": {"backward_from_Cv": 4},
  "modes": ["dispersed", "centre"], "u": [1, 2],
  "probe": {"duration": 4, "measure": 1},
  "fraction": {"low": 0, "high": 1, "tolerance": 0.02}
})";

// Known critical fractions per search: forward 0.3 / u, backward 0.45 (centre: + 0.1).
double threshold(const RunNode& node) {
  const double t = node.direction == "forward" ? 0.3 / node.impulse->u : 0.45;
  return node.impulse->mode == engine::ImpulseMode::centre ? t + 0.1 : t;
}

RunOutcome impulse_double(const RunNode& node) {
  if (!node.impulse) {
    // Bases: forward disordered; backward (and its preparation) rotating counter-clockwise.
    return node.direction == "forward" ? done_with(0.05) : done_with(0.6, +1);
  }
  const bool kicked_over = node.impulse->fraction >= threshold(node);
  if (node.direction == "forward") return kicked_over ? done_with(0.6, -1) : done_with(0.05);
  return kicked_over ? done_with(0.05, -1) : done_with(0.6, +1);
}

void expect_thresholds_found(Store& store) {
  const QueryTable t =
      store.query("SELECT direction, mode, u, f_low, f_high, f_crit FROM impulse_thresholds");
  ASSERT_EQ(t.rows.size(), 8u);
  for (const auto& row : t.rows) {
    const double u = std::stod(*row[2]);
    double expected = *row[0] == "forward" ? 0.3 / u : 0.45;
    if (*row[1] == "centre") expected += 0.1;
    ASSERT_TRUE(row[3] && row[4]);
    EXPECT_LT(std::stod(*row[3]), expected) << *row[0] << " " << *row[1] << " u=" << u;
    EXPECT_GE(std::stod(*row[4]), expected);
    EXPECT_LE(std::stod(*row[4]) - std::stod(*row[3]), 0.02 + 1e-12);
  }
}

// Holds probes until `target` of them run at once, then lets every run through: whether
// the scheduler keeps that many probes in flight then does not depend on how the OS happens
// to schedule the worker threads (on a loaded machine a 1 ms probe can finish before the
// next worker even wakes). The timeout only ends a wait the scheduler would never satisfy.
class ProbeGate {
 public:
  explicit ProbeGate(int target) : target_(target) {}
  RunOutcome operator()(const RunNode& node) {
    if (node.impulse) {
      std::unique_lock lock(mutex_);
      if (++waiting_ >= target_) open_ = true;
      if (open_) {
        opened_.notify_all();
      } else {
        opened_.wait_for(lock, std::chrono::seconds(60), [&] { return open_; });
        open_ = true;  // timed out: the assertion on max_running() reports it
      }
    }
    return impulse_double(node);
  }

 private:
  const int target_;
  std::mutex mutex_;
  std::condition_variable opened_;
  int waiting_ = 0;
  bool open_ = false;
};

TEST(Scheduler, BisectionFindsKnownThresholdsWithAnyJobs) {
  for (int jobs : {1, 3, 8}) {
    ScratchDir dir;
    Store store(dir.file("s.db"), Store::Access::read_write);
    // With 8 jobs, more than 4 probes must be in flight at once (k-section below).
    ProbeGate gate(jobs == 8 ? 5 : 1);
    FakeExecutor executor([&](const RunNode& node) { return gate(node); },
                          std::chrono::milliseconds(1));
    std::unique_ptr<Study> study;
    const SchedulerReport report =
        session(json::parse(kImpulse), store, executor, jobs, false, &study);
    EXPECT_TRUE(executor.order_violations().empty());
    EXPECT_EQ(report.failed, 0u);
    EXPECT_GT(report.executed, 3u + 8u * 2u);  // bases + at least the bracket ends
    expect_thresholds_found(store);
    for (const std::string& line : study->report())
      EXPECT_NE(line.find("f_crit = "), std::string::npos) << line;
    // k-section: with more workers, more probes per round (and fewer rounds).
    if (jobs == 8) {
      EXPECT_GT(executor.max_running(), 4);
    }
  }
}

TEST(Scheduler, BisectionResumesFromTheStoredProbes) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  std::atomic<int> calls{0};
  std::stop_source stop;  // what Ctrl-C requests
  FakeExecutor stopping([&](const RunNode& node) {
    if (++calls == 20) stop.request_stop();
    if (stop.stop_requested()) {
      RunOutcome o;
      o.kind = RunOutcome::Kind::interrupted;
      return o;
    }
    return impulse_double(node);
  });
  SchedulerReport first =
      session(json::parse(kImpulse), store, stopping, 2, false, nullptr, stop.get_token());
  EXPECT_TRUE(first.stopped);
  const std::string done_before = scalar(store, "SELECT COUNT(*) FROM results");
  std::set<std::string> done_ids;
  for (const auto& row : store.query("SELECT run_id FROM results").rows) done_ids.insert(*row[0]);

  FakeExecutor rest(impulse_double);
  SchedulerReport second = session(json::parse(kImpulse), store, rest, 2);
  EXPECT_FALSE(second.stopped);
  EXPECT_EQ(std::to_string(second.already_done), done_before);
  // Nothing that was done ran again, nothing ran twice.
  const std::vector<std::string> started = rest.started();
  for (const std::string& id : started) EXPECT_EQ(done_ids.count(id), 0u) << id;
  EXPECT_EQ(std::set<std::string>(started.begin(), started.end()).size(), started.size());
  expect_thresholds_found(store);
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM probes WHERE transitioned IS NULL"), "0");
}

TEST(Scheduler, AnEditedStudyReplacesItsRunsInTheViews) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  FakeExecutor executor(impulse_double);
  session(json::parse(kImpulse), store, executor, 2);
  const int before = std::stoi(scalar(store, "SELECT COUNT(*) FROM probes"));
  json edited = json::parse(kImpulse);
  edited["probe"]["duration"] = 5;  // new probes (new run_ids), same searches
  session(edited, store, executor, 2);
  const int current = std::stoi(
      scalar(store, "SELECT COUNT(*) FROM probes p JOIN study_runs s ON s.run_id = p.run_id"));
  EXPECT_EQ(std::stoi(scalar(store, "SELECT COUNT(*) FROM probes")), before + current);
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM impulse_thresholds"), "8");
  EXPECT_EQ(std::stoi(scalar(store, "SELECT SUM(probes) FROM impulse_thresholds")), current)
      << "the old file's probes are not mixed into the new searches";
  expect_thresholds_found(store);
}

TEST(Scheduler, ImpulseFromAFinishedRunOfAnotherStudy) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  FakeExecutor loop([](const RunNode&) { return done_with(0.05); });
  session(json::parse(kHysteresis), store, loop, 2);
  const std::string base = scalar(
      store, "SELECT run_id FROM runs WHERE direction = 'forward' AND R_over_d = 5 AND Cv = 1");

  json document = json::parse(kImpulse);
  document["directions"] = {"forward"};
  document["modes"] = {"dispersed"};
  document["u"] = {1};
  document["base"] = {{"forward_run", base}};
  const ExternalRunLookup lookup = [&](const std::string& id) { return store.done_run_config(id); };
  std::unique_ptr<Study> study = parse_study(document, "i.json");
  EXPECT_EQ(study->external_run_ids(), std::vector<std::string>{base});
  RunGraph graph = study->expand(lookup);
  ASSERT_EQ(graph.size(), 1u);
  EXPECT_TRUE(graph.node(0).external);
  EXPECT_EQ(graph.run_count(), 0u);
  store.register_study(study->definition(), graph);
  FakeExecutor probes(impulse_double);
  Scheduler scheduler(*study, graph, store, probes, SchedulerOptions{2, false});
  const SchedulerReport report = scheduler.run();
  EXPECT_EQ(report.failed, 0u);
  EXPECT_GT(report.executed, 2u);
  EXPECT_EQ(scalar(store, "SELECT COUNT(DISTINCT base_run_id) FROM probes"), "1");
  EXPECT_EQ(scalar(store, "SELECT base_run_id FROM probes LIMIT 1"), base);
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM impulse_thresholds WHERE f_crit IS NOT NULL"), "1");
  EXPECT_EQ(scalar(store,
                   "SELECT MIN(R_over_d) || ' ' || MAX(R_over_d) FROM runs r JOIN probes "
                   "p ON p.run_id = r.run_id"),
            "5.0 5.0")
      << "probes inherit the base run's arena";

  document["base"] = {{"forward_run", "00000000deadbeef"}};
  try {
    parse_study(document, "i.json")->expand(lookup);
    FAIL();
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("i.json: /base/forward_run: run 00000000deadbeef"),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace sweep::orchestrator
