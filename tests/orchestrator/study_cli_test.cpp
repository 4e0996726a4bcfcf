// `sweep run`, `sweep status` and `sweep query` end to end, through the built binary: bad
// input leaves no database behind; a finished study re-runs nothing; kill -9 in the middle
// then resume loses nothing and records nothing twice; one writer at a time.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "child_process.hpp"
#include "recorded_runs.hpp"
#include "scratch_dir.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "watch_database.hpp"

namespace sweep::orchestrator {
namespace {

using testing::Finished;
using testing::ScratchDir;
using testing::slurp;
using testing::spawn;
using testing::still_running;
using testing::sweep;
using testing::wait_for;
using testing::wait_for_count;
namespace fs = std::filesystem;

// Room the fault test leaves on the "disk" beyond the database: enough to register the
// study and record a run or two, not the whole study.
constexpr rlim_t kFaultMarginBytes = 64 * 1024;

const char* kStudy = R"({
  "name": "cli", "kind": "hysteresis",
  "description": "tiny loop for the end-to-end tests",
  "model": {"R_over_d": 4, "crowd_interval": 1},
  "run": {"steady_state": false, "equilibration_time": 1, "measurement_time": 1.5},
  "R_over_d": [4, 5],
  "Cv": {"from": 0.5, "to": 2, "step": 0.5}
})";

TEST(StudyCli, BadInputExitsTwoAndCreatesNoDatabase) {
  ScratchDir dir;
  const std::string db = dir.file("results/x.db");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{ not json", "not valid JSON"},
      {R"({"name": "a", "kind": "hysteresis", "R_over_d": [4], "Cv": [1], "Cvv": 2})",
       "/Cvv: unknown key 'Cvv' (did you mean 'Cv'?)"},
      {R"({"name": "a", "kind": "grid"})", "/axes: missing"},
      {R"({"name": "a", "kind": "hysteresis", "R_over_d": [4], "Cv": 1, "model": {"m": "60"}})",
       "/model/m: expected a number"},
      {R"({"name": "a", "kind": "hysteresis", "R_over_d": [4],
          "Cv": {"from": 1, "to": 0.5, "step": 0.1}})",
       "/Cv/step:"},
      {R"({"name": "a", "kind": "sweep"})", "/kind: unknown kind"},
      {R"({"name": "a", "kind": "impulse_bisection", "modes": ["pocket"],
          "probe": {"duration": 1}, "directions": ["forward"]})",
       "/modes/0: unknown impulse mode"},
      {R"({"name": "a", "kind": "grid", "axes": {"kn": [-5]}})", "/axes/kn: kn = -5"},
      {R"({"name": "a", "kind": "grid", "axes": {"Cv": [1]},
          "scenario": {"kind": "drum", "rpm": 2, "fil": 0.5}})",
       "/scenario/fil: unknown key 'fil' (did you mean 'fill'?)"},
      {R"({"name": "a", "kind": "grid", "axes": {"H_over_h": [1, 20]},
          "scenario": {"kind": "incline_dam"}})",
       "/axes/H_over_h: H_over_h = 20: must be in (0, 10]"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string file = dir.write("bad.json", text);
    const Finished f = sweep(dir, {"run", file, "--db", db});
    EXPECT_EQ(f.code, 2) << text;
    EXPECT_NE(f.err.find(file), std::string::npos) << f.err;
    EXPECT_NE(f.err.find(expected), std::string::npos) << f.err;
    EXPECT_FALSE(fs::exists(dir.file("results"))) << "nothing created for: " << text;
  }
  EXPECT_EQ(sweep(dir, {"run", dir.file("absent.json"), "--db", db}).code, 2);
  // A base run from a database that is not there: refused before anything is created.
  const Finished external =
      sweep(dir, {"run", dir.write("ext.json", R"({"name": "e", "kind": "impulse_bisection",
              "directions": ["forward"], "base": {"forward_run": "0123456789abcdef"},
              "probe": {"duration": 2}})"),
                  "--db", db});
  EXPECT_EQ(external.code, 2);
  EXPECT_NE(external.err.find("which does not exist"), std::string::npos) << external.err;
  EXPECT_EQ(sweep(dir, {"run", dir.write("ok.json", kStudy), "--db", db, "--jobs", "0"}).code, 2);
  EXPECT_FALSE(fs::exists(dir.file("results")));
}

// The dry run scales each steady-state run's first-chance cost by how late the finished
// runs in the database met the rule: SUM(steps N) / SUM(est_particle_steps), this study's.
TEST(StudyCli, DryRunLearnsHowLateRunsMeetTheSteadyState) {
  ScratchDir dir;
  const std::string study = dir.write("steady.json", R"({
    "name": "steady", "kind": "hysteresis", "model": {"R_over_d": 4},
    "run": {"steady_state": {"min_time": 2, "window": 2, "max_time": 40}, "sample_interval": 0.25,
            "measurement_time": 1},
    "R_over_d": [4], "Cv": [0.5, 1, 2, 4], "directions": ["forward"]
  })");
  const std::string db = dir.file("sweep.db");
  Finished f = sweep(dir, {"run", study, "--db", db, "--dry-run"});
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_NE(f.out.find("no finished steady-state runs in " + db), std::string::npos) << f.out;
  ASSERT_EQ(sweep(dir, {"run", study, "--db", db}).code, 0);

  double factor = 0;
  {
    Store store(db, Store::Access::read_only);
    factor = std::stod(
        *store.query("SELECT SUM(1.0 * steps * N) / SUM(est_particle_steps) FROM runs").rows[0][0]);
  }
  ASSERT_GT(factor, 1) << "some run met the rule after its first chance";
  f = sweep(dir, {"run", study, "--db", db, "--dry-run"});
  ASSERT_EQ(f.code, 0) << f.err;
  char expected[120];
  std::snprintf(expected, sizeof expected,
                "the 4 finished steady-state runs of study steady took %.2fx", factor);
  EXPECT_NE(f.out.find(expected), std::string::npos) << f.out;
}

// Runs on different second clocks cost different time per agent-step: the dry run times
// each clock at each size, and names the clock of each rate only when there are several.
TEST(StudyCli, DryRunTimesEachSecondClock) {
  ScratchDir dir;
  const std::string both = dir.write("clocks.json", R"({
    "name": "clocks", "kind": "grid", "model": {"R_over_d": 4},
    "run": {"steady_state": false, "equilibration_time": 1, "measurement_time": 1},
    "axes": {"crowd_interval": [1, 20]}
  })");
  Finished f = sweep(dir, {"run", both, "--db", dir.file("sweep.db"), "--dry-run"});
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_NE(f.out.find("(crowd_interval 1), "), std::string::npos) << f.out;
  EXPECT_NE(f.out.find("(crowd_interval 20) agent-steps/s per thread"), std::string::npos) << f.out;
  f = sweep(dir, {"run", dir.write("cli.json", kStudy), "--db", dir.file("sweep.db"), "--dry-run"});
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_EQ(f.out.find("(crowd_interval"), std::string::npos) << f.out;
}

TEST(StudyCli, DryRunRunStatusQueryAndRerun) {
  ScratchDir dir;
  const std::string study = dir.write("cli.json", kStudy);
  const std::string db = dir.file("sweep.db");

  Finished f = sweep(dir, {"run", study, "--db", db, "--dry-run", "--jobs", "2"});
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_NE(f.out.find("16 runs in 2 chains, longest chain 8 runs"), std::string::npos) << f.out;
  EXPECT_NE(f.out.find("agent-steps/s per thread"), std::string::npos) << f.out;
  EXPECT_NE(f.out.find("estimate with --jobs 2"), std::string::npos) << f.out;
  EXPECT_FALSE(fs::exists(db)) << "a dry run writes nothing";

  f = sweep(dir, {"run", study, "--db", db, "--jobs", "2"});
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_NE(f.out.find("16 runs executed, 0 were already done"), std::string::npos) << f.out;

  f = sweep(dir, {"status", "--db", db});
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_NE(f.out.find("cli (hysteresis): 16/16 done"), std::string::npos) << f.out;
  EXPECT_EQ(sweep(dir, {"status", "--db", db, "nope"}).code, 2);

  f = sweep(dir, {"query", "--db", db, "SELECT direction, Cv FROM hysteresis WHERE R_over_d = 4"});
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_NE(f.out.find("(8 rows)"), std::string::npos) << f.out;
  f = sweep(dir, {"query", "--db", db, "--csv", "SELECT COUNT(*) AS n FROM results"});
  EXPECT_EQ(f.out, "n\n16\n");
  f = sweep(dir, {"query", "--db", db, "DELETE FROM results"});
  EXPECT_EQ(f.code, 2);
  EXPECT_NE(f.err.find("readonly"), std::string::npos) << f.err;
  EXPECT_EQ(sweep(dir, {"query", "--db", db, "--csv", "SELECT COUNT(*) FROM results"}).out,
            "COUNT(*)\n16\n");
  EXPECT_EQ(sweep(dir, {"query", "--db", dir.file("none.db"), "SELECT 1"}).code, 2);
  EXPECT_FALSE(fs::exists(dir.file("none.db")));

  f = sweep(dir, {"run", study, "--db", db, "--jobs", "2"});
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_NE(f.out.find("0 runs executed, 16 were already done"), std::string::npos) << f.out;

  const std::string corrupt = dir.write("corrupt.db", std::string(4096, 'z'));
  f = sweep(dir, {"run", study, "--db", corrupt});
  EXPECT_EQ(f.code, 2);
  EXPECT_NE(f.err.find("not a database"), std::string::npos) << f.err;
}

TEST(StudyCli, FailedRunsGiveExitCodeOne) {
  ScratchDir dir;
  const std::string study = dir.write("boom.json", R"({
    "name": "boom", "kind": "grid", "model": {"R_over_d": 4},
    "run": {"steady_state": false, "equilibration_time": 1, "measurement_time": 1},
    "axes": {"v0": [0.1, 1000]}})");
  const Finished f = sweep(dir, {"run", study, "--db", dir.file("s.db"), "--jobs", "2"});
  EXPECT_EQ(f.code, 1) << f.out << f.err;
  EXPECT_NE(f.err.find("failed: "), std::string::npos) << f.err;
  EXPECT_NE(sweep(dir, {"status", "--db", dir.file("s.db")}).out.find("1 failed"),
            std::string::npos);
}

using testing::done_runs;

// kStudy with runs long enough (~0.3 s each on a fast core) that a checkpoint is always
// caught in flight: with kStudy's own runs a quiet machine ended the study in 0.6 s before
// any checkpoint was seen.
const char* kLongerStudy = R"({
  "name": "cli", "kind": "hysteresis",
  "model": {"R_over_d": 4, "crowd_interval": 1},
  "run": {"steady_state": false, "equilibration_time": 2, "measurement_time": 6},
  "R_over_d": [4, 5],
  "Cv": {"from": 0.5, "to": 2, "step": 0.5}
})";

TEST(StudyCli, KillNineThenResumeLosesNothingAndRecordsNothingTwice) {
  ScratchDir dir;
  const std::string study = dir.write("cli.json", kLongerStudy);
  const std::string db = dir.file("sweep.db");
  const pid_t pid =
      spawn(dir, {"run", study, "--db", db, "--jobs", "2", "--checkpoint-interval", "0.05"});

  // Read while it writes, until some runs are done and others are checkpointed in flight;
  // then a second `sweep run` on the same database is refused.
  const bool ready = testing::wait_for_count(
      pid, db,
      "SELECT (SELECT COUNT(*) FROM results) >= 3 AND (SELECT COUNT(*) FROM checkpoints) >= 1", 1,
      std::chrono::milliseconds(5));
  if (ready) {
    ScratchDir other;
    const Finished second = sweep(other, {"run", study, "--db", db});
    EXPECT_EQ(second.code, 2);
    EXPECT_NE(second.err.find("another `sweep run`"), std::string::npos) << second.err;
  }
  ASSERT_TRUE(ready) << "the study finished before it could be killed";
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);

  std::map<std::string, std::string> before = done_runs(db);
  {
    Store store(db, Store::Access::read_only);
    EXPECT_EQ(store.integrity_check(), "ok");
  }
  ASSERT_LT(before.size(), 16u);

  const Finished resumed = sweep(dir, {"run", study, "--db", db, "--jobs", "2"});
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find(std::to_string(before.size()) + " were already done"),
            std::string::npos)
      << resumed.out;

  const std::map<std::string, std::string> after = done_runs(db);
  EXPECT_EQ(after.size(), 16u);
  for (const auto& [id, finished_and_V] : before)
    EXPECT_EQ(after.at(id), finished_and_V) << "run " << id << " was recorded again";
  {
    Store store(db, Store::Access::read_only);
    EXPECT_EQ(store.integrity_check(), "ok");
    const auto scalar = [&](const std::string& sql) { return *store.query(sql).rows[0][0]; };
    EXPECT_EQ(scalar("SELECT COUNT(*) FROM results"), "16");
    EXPECT_EQ(scalar("SELECT COUNT(DISTINCT run_id) FROM samples"), "16");
    EXPECT_EQ(scalar("SELECT COUNT(*) FROM checkpoints"), "0");
    EXPECT_EQ(scalar("SELECT COUNT(*) FROM runs WHERE status <> 'done'"), "0");
  }

  // Resumed runs end exactly as in a study never interrupted.
  const std::string clean_db = dir.file("clean.db");
  ASSERT_EQ(sweep(dir, {"run", study, "--db", clean_db, "--jobs", "2"}).code, 0);
  const std::map<std::string, std::string> clean = done_runs(clean_db);
  ASSERT_EQ(clean.size(), 16u);
  for (const auto& [id, finished_and_V] : after) {
    const auto V = [](const std::string& s) { return s.substr(s.find(' ') + 1); };
    EXPECT_EQ(V(clean.at(id)), V(finished_and_V)) << id;
  }
}

TEST(StudyCli, AStoreFaultFailsLoudlyWithTheDatabaseAndSqlitesErrorNotAsAStop) {
  ScratchDir dir;
  const std::string db = dir.file("sweep.db");
  // A first session creates the database; the second runs a larger study on a "disk" that
  // is full a little past what the database holds now.
  const std::string first = dir.write("first.json", R"({
    "name": "first", "kind": "hysteresis", "model": {"R_over_d": 4},
    "run": {"steady_state": false, "equilibration_time": 0.5, "measurement_time": 0.5},
    "R_over_d": [4], "Cv": [0.5], "directions": ["forward"]
  })");
  ASSERT_EQ(sweep(dir, {"run", first, "--db", db}).code, 0);
  const std::string study = dir.write("cli.json", kStudy);
  const rlim_t limit = static_cast<rlim_t>(fs::file_size(db)) + kFaultMarginBytes;
  const Finished faulted =
      wait_for(dir, spawn(dir, {"run", study, "--db", db, "--jobs", "1"}, limit));
  EXPECT_EQ(faulted.code, 2) << faulted.err;
  EXPECT_NE(faulted.err.find(db), std::string::npos) << faulted.err;
  EXPECT_NE(faulted.err.find("disk I/O error"), std::string::npos) << faulted.err;  // SQLite
  EXPECT_EQ(faulted.err.find("stopped:"), std::string::npos) << faulted.err;
  // The database is left consistent: a session with room finishes the study.
  const Finished resumed = sweep(dir, {"run", study, "--db", db, "--jobs", "2"});
  EXPECT_EQ(resumed.code, 0) << resumed.err;
}

TEST(StudyCli, SigtermCheckpointsInFlightRunsAndResumes) {
  ScratchDir dir;
  const std::string study = dir.write("cli.json", kStudy);
  const std::string db = dir.file("sweep.db");
  // Checkpoints only on the signal: the interval is far longer than the study.
  const pid_t pid =
      spawn(dir, {"run", study, "--db", db, "--jobs", "2", "--checkpoint-interval", "3600"});
  ASSERT_TRUE(
      wait_for_count(pid, db, "SELECT COUNT(*) FROM results", 2, std::chrono::milliseconds(5)));
  kill(pid, SIGTERM);
  const Finished stopped = wait_for(dir, pid);
  EXPECT_EQ(stopped.code, 130) << stopped.err;
  EXPECT_NE(stopped.err.find("resumes"), std::string::npos) << stopped.err;
  {
    Store store(db, Store::Access::read_only);
    EXPECT_GE(std::stoi(*store.query("SELECT COUNT(*) FROM checkpoints").rows[0][0]), 1);
    EXPECT_EQ(*store.query("SELECT COUNT(*) FROM runs WHERE status = 'running'").rows[0][0], "0");
  }
  const Finished resumed = sweep(dir, {"run", study, "--db", db, "--jobs", "2"});
  EXPECT_EQ(resumed.code, 0) << resumed.err;
  Store store(db, Store::Access::read_only);
  EXPECT_EQ(*store.query("SELECT COUNT(*) FROM results").rows[0][0], "16");
  EXPECT_EQ(*store.query("SELECT COUNT(*) FROM checkpoints").rows[0][0], "0");
}

// `sweep bench --json` prints one object whose particle_steps_per_s is the figure of the
// system asked for (a smoke test of the benchmark's interface, not a timing).
TEST(BenchCli, JsonNamesTheSystemAndItsThroughput) {
  ScratchDir dir;
  const Finished f =
      sweep(dir, {"bench", "--N", "300", "--steps", "20", "--warmup", "20", "--json"});
  ASSERT_EQ(f.code, 0) << f.err;
  const nlohmann::json j = nlohmann::json::parse(f.out);
  EXPECT_NEAR(j.at("N").get<double>(), 300, 15);  // the arena holds about N at density 4
  EXPECT_EQ(j.at("threads"), 1);
  EXPECT_EQ(j.at("steps"), 20);
  EXPECT_GT(j.at("particle_steps_per_s").get<double>(), 0);
  EXPECT_GT(j.at("neighbours_per_agent").get<double>(), 10);  // a dense crowd, h = 5 d
  EXPECT_EQ(j.at("crowd_interval"), engine::SimulationParams{}.crowd_interval);
  EXPECT_GT(j.at("exact_particle_steps_per_s").get<double>(), 0);
  EXPECT_EQ(sweep(dir, {"bench", "--threads", "0"}).code, 2) << "threads must be positive";
  EXPECT_EQ(sweep(dir, {"bench", "--crowd-interval", "0"}).code, 2);
}

// `sweep bench --accuracy` in miniature: every case and interval, the dt/2 reference row,
// and k = 1 agreeing with itself at zero divergence.
TEST(BenchCli, AccuracyTableHasEveryIntervalAndTheHalfStepReference) {
  ScratchDir dir;
  const Finished f =
      sweep(dir, {"bench", "--accuracy", "--equilibration", "1", "--window", "10", "--json"});
  ASSERT_EQ(f.code, 0) << f.err;
  const nlohmann::json rows = nlohmann::json::parse(f.out);
  ASSERT_EQ(rows.size(), 27u);  // 3 cases x (8 intervals + k = 1 at dt/2)
  int half_dt = 0;
  for (const nlohmann::json& row : rows) {
    half_dt += row.at("half_dt").get<bool>();
    EXPECT_GE(row.at("Vavg_err").get<double>(), 0);
    if (row.at("crowd_interval") == 1 && !row.at("half_dt").get<bool>()) {
      EXPECT_EQ(row.at("divergence_1s_m"), 0.0) << row.dump();
      EXPECT_TRUE(row.at("agrees_with_exact").get<bool>());
    } else {
      EXPECT_GT(row.at("divergence_1s_m").get<double>(), 0) << row.dump();
    }
  }
  EXPECT_EQ(half_dt, 3);
}

}  // namespace
}  // namespace sweep::orchestrator
