// `sweep status --json` through the built binary on an adaptive study: planned and at-most
// totals from the study's refinement bound, the ETA from the work left at the study's
// measured throughput, and "updated" as the last activity (the runs' finish times), not
// the time the study was registered.

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "scratch_dir.hpp"

namespace sweep::orchestrator {
namespace {

using nlohmann::json;
using testing::Finished;
using testing::ScratchDir;
using testing::sweep;

const char* kAdaptiveStudy = R"({
  "name": "adaptive", "kind": "hysteresis",
  "model": {"R_over_d": 4, "crowd_interval": 1},
  "run": {"steady_state": false, "equilibration_time": 1, "measurement_time": 1},
  "R_over_d": [4, 5],
  "Cv": {"from": 0.5, "to": 2, "step": 0.5},
  "refine": {"to": 0.1}
})";

json status_of(const ScratchDir& dir, const std::string& db) {
  const Finished f = sweep(dir, {"status", "--db", db, "--json"});
  EXPECT_EQ(f.code, 0) << f.err;
  return json::parse(f.out);
}

std::string scalar(const ScratchDir& dir, const std::string& db, const std::string& sql) {
  std::string out = sweep(dir, {"query", "--db", db, "--csv", sql}).out;
  out = out.substr(out.find('\n') + 1);
  return out.substr(0, out.find('\n'));
}

void execute(const std::string& db, const char* sql) {
  sqlite3* handle = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &handle), SQLITE_OK);
  EXPECT_EQ(sqlite3_exec(handle, sql, nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(handle);
}

TEST(StatusJson, AdaptiveStudyTotalsEtaAndLastActivity) {
  ScratchDir dir;
  const std::string study = dir.write("adaptive.json", kAdaptiveStudy);
  const std::string db = dir.file("sweep.db");
  Finished f = sweep(dir, {"run", study, "--db", db, "--jobs", "2"});
  ASSERT_EQ(f.code, 0) << f.err;

  json status = status_of(dir, db);
  EXPECT_EQ(status["writer_active"], false);
  ASSERT_EQ(status["studies"].size(), 1u) << status.dump(2);
  json s = status["studies"][0];
  EXPECT_EQ(s["name"], "adaptive");
  EXPECT_EQ(s["planned"], 16) << s.dump(2);
  EXPECT_EQ(s["dynamic"]["bound"], "at most");
  const long dynamic = s["dynamic"]["runs"];
  EXPECT_GT(dynamic, 0);
  const long registered = s["registered"];
  EXPECT_GE(registered, 16);
  EXPECT_LE(registered, 16 + dynamic);
  EXPECT_EQ(s["at_most"], registered) << "finished: no more runs to come";
  EXPECT_EQ(s["runs"]["done"], registered);
  EXPECT_EQ(s["eta_s"], nullptr) << "nothing left";
  // Last activity: the last run's finish, later than the registration.
  EXPECT_EQ(s["updated"], scalar(dir, db, "SELECT MAX(finished) FROM runs")) << s.dump(2);
  EXPECT_GT(s["updated"].get<std::string>(), s["registered_at"].get<std::string>());

  // Four runs back to pending: the work left is theirs, the ETA that work at the measured
  // throughput (all runs of the study over the time any was in flight).
  execute(db,
          "UPDATE runs SET status = 'pending' WHERE run_id IN (SELECT run_id FROM runs "
          "ORDER BY run_id LIMIT 4)");
  status = status_of(dir, db);
  s = status["studies"][0];
  EXPECT_EQ(s["runs"]["pending"], 4);
  EXPECT_EQ(s["runs"]["done"], registered - 4);
  EXPECT_EQ(s["at_most"], 16 + dynamic) << "runs left: the refinement's bound again";
  const double left = s["work"]["left_agent_steps"];
  const double expected_left = std::stod(
      scalar(dir, db, "SELECT SUM(est_particle_steps) FROM runs WHERE status = 'pending'"));
  EXPECT_NEAR(left, expected_left, 1e-6 * expected_left);
  const double rate = s["throughput_agent_steps_per_s"];
  ASSERT_GT(rate, 0);
  EXPECT_NEAR(s["eta_s"].get<double>(), left / rate, 1e-9 * left / rate);
  EXPECT_GE(s["eta_at_most_s"].get<double>(), s["eta_s"].get<double>());
  EXPECT_GE(s["work"]["left_at_most_agent_steps"].get<double>(), left);
  EXPECT_EQ(s["work"]["left_expected_agent_steps"].get<double>(), left)
      << "a refinement's runs are a bound, not an expectation: the ETA leaves them out";

  f = sweep(dir, {"status", "--db", db});
  EXPECT_NE(f.out.find("(16 planned + at most " + std::to_string(dynamic) +
                       " refinement runs: " + std::to_string(16 + dynamic) + " in all)"),
            std::string::npos)
      << f.out;
  EXPECT_NE(f.out.find("4 pending"), std::string::npos) << f.out;
  EXPECT_NE(f.out.find("ETA "), std::string::npos) << f.out;
}

const char* kBisection = R"({
  "name": "bisection", "kind": "impulse_bisection", "model": {"R_over_d": 5},
  "run": {"steady_state": {"min_time": 2, "window": 2, "max_time": 6}, "measurement_time": 2},
  "Cv": 0.5, "directions": ["forward"], "modes": ["dispersed", "centre"], "u": [3],
  "probe": {"duration": 2, "measure": 2, "ordered_V": 0.3},
  "fraction": {"low": 0, "high": 1, "tolerance": 0.3}
})";

// A bisection's probes are what the study expects to run: the ETA counts those not made yet.
TEST(StatusJson, BisectionEtaCountsTheProbesStillExpected) {
  ScratchDir dir;
  const std::string study = dir.write("bisection.json", kBisection);
  const std::string db = dir.file("sweep.db");
  ASSERT_EQ(sweep(dir, {"run", study, "--db", db, "--jobs", "2"}).code, 0);
  json s = status_of(dir, db)["studies"][0];
  ASSERT_EQ(s["dynamic"]["bound"], "expected") << s.dump(2);
  const long planned = s["planned"], expected = s["dynamic"]["runs"];
  ASSERT_EQ(planned, 1);  // the base
  ASSERT_GE(expected, 4);
  ASSERT_GE(s["registered"].get<long>(), 5) << "two searches of >= 2 probes each";

  // As in the middle of the study: one probe pending and all but two of the others not made.
  execute(db,
          "DELETE FROM study_runs WHERE run_id IN (SELECT run_id FROM probes ORDER BY run_id "
          "LIMIT -1 OFFSET 2)");
  execute(db,
          "UPDATE runs SET status = 'pending' WHERE run_id = (SELECT run_id FROM probes ORDER BY "
          "run_id LIMIT 1)");
  s = status_of(dir, db)["studies"][0];
  ASSERT_EQ(s["registered"], 3) << s.dump(2);
  ASSERT_EQ(s["runs"]["pending"], 1);
  const json& w = s["work"];
  const double left = w["left_agent_steps"], expected_left = w["left_expected_agent_steps"];
  EXPECT_GT(left, 0);
  // The pending probe and the expected - 2 still to come, each at one probe's cost.
  EXPECT_NEAR(expected_left, left * (expected - 2 + 1), 1e-6 * expected_left) << s.dump(2);
  EXPECT_EQ(w["left_at_most_agent_steps"].get<double>(), expected_left);
  const double rate = s["throughput_agent_steps_per_s"];
  EXPECT_NEAR(s["eta_s"].get<double>(), expected_left / rate, 1e-9 * expected_left / rate);
  const Finished f = sweep(dir, {"status", "--db", db});
  EXPECT_EQ(f.out.find("at most"), std::string::npos) << "no bound beyond the expectation\n"
                                                      << f.out;
}

}  // namespace
}  // namespace sweep::orchestrator
