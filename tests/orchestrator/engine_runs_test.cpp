// The orchestrator on the real engine, tiny systems: a run stopped and resumed from its
// stored checkpoint ends exactly as an uninterrupted one; a chained run starts from its
// parent's final state; an impulse bisection converges.

#include <gtest/gtest.h>

#include <stop_token>
#include <thread>

#include "scratch_dir.hpp"
#include "stop_and_resume.hpp"
#include "sweep/orchestrator/execution/engine_run_executor.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "sweep/orchestrator/studies/study_kinds.hpp"

namespace sweep::orchestrator {
namespace {

const engine::RunResult& crowd(const RunOutcome& outcome) {
  return std::get<engine::RunResult>(outcome.result);
}

using nlohmann::json;
using testing::ScratchDir;

const char* kTinyHysteresis = R"({
  "name": "tiny", "kind": "hysteresis", "model": {"R_over_d": 4},
  "run": {"steady_state": false, "equilibration_time": 2, "measurement_time": 2},
  "R_over_d": [4], "Cv": [0.5, 1.5], "directions": ["forward"]
})";

TEST(EngineRuns, StopAndResumeFromTheCheckpointIsExact) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  const auto study = parse_study(json::parse(kTinyHysteresis), "tiny.json");
  const RunGraph graph = study->expand({});
  store.register_study(study->definition(), graph);
  EngineRunExecutor executor(store, 0.0);  // checkpoint after every sample

  RunActivity uninterrupted_activity;
  const RunOutcome uninterrupted =
      executor.execute({graph.node(0), ""}, uninterrupted_activity, {});
  ASSERT_EQ(uninterrupted.kind, RunOutcome::Kind::done) << uninterrupted.error;
  EXPECT_TRUE(store.checkpoint(graph.node(0).run_id)) << "checkpoints are written while it runs";
  store.record(FinishedRun{graph.node(0), 1, 1, OutputOptions{}, true}, uninterrupted.result);

  // The same run again under another id: stop it half way, then resume it.
  RunNode copy = graph.node(0);
  copy.run_id = "0000000000000001";
  const RunOutcome resumed = testing::stop_midway_and_resume(executor, store, copy);
  ASSERT_EQ(resumed.kind, RunOutcome::Kind::done) << resumed.error;
  EXPECT_EQ(crowd(resumed).Vavg, crowd(uninterrupted).Vavg);
  EXPECT_EQ(crowd(resumed).G, crowd(uninterrupted).G);
  EXPECT_EQ(crowd(resumed).steps, crowd(uninterrupted).steps);
  EXPECT_EQ(crowd(resumed).final_state, crowd(uninterrupted).final_state);

  // A checkpoint the engine cannot read (say, of an older format): the run starts over.
  RunNode unreadable = graph.node(0);
  unreadable.run_id = "0000000000000003";
  store.save_checkpoint(unreadable.run_id, {1, 2, 3, 4}, 1.0, 1.0);
  RunActivity unreadable_activity;
  const RunOutcome restarted = executor.execute({unreadable, ""}, unreadable_activity, {});
  ASSERT_EQ(restarted.kind, RunOutcome::Kind::done) << restarted.error;
  EXPECT_EQ(crowd(restarted).Vavg, crowd(uninterrupted).Vavg);

  // A chained run starts from the parent's final state (clock reset, same particles).
  RunActivity child_activity;
  const RunOutcome child =
      executor.execute({graph.node(1), graph.node(0).run_id}, child_activity, {});
  ASSERT_EQ(child.kind, RunOutcome::Kind::done) << child.error;
  EXPECT_NEAR(crowd(child).final_state.time, crowd(uninterrupted).final_state.time, 0.01);
  EXPECT_EQ(crowd(child).final_state.n_agents, crowd(uninterrupted).final_state.n_agents);

  // A missing parent state is a failed run with a reason, not a crash.
  RunNode orphan = graph.node(1);
  orphan.run_id = "0000000000000002";
  RunActivity orphan_activity;
  const RunOutcome failed = executor.execute({orphan, "ffffffffffffffff"}, orphan_activity, {});
  EXPECT_EQ(failed.kind, RunOutcome::Kind::failed);
  EXPECT_NE(failed.error.find("ffffffffffffffff"), std::string::npos);
}

// The engine uses at most one thread per 1000 particles: a tiny chain given the idle cores
// says so in its outcome, and the database records the threads it used.
TEST(EngineRuns, ATinyRunRecordsTheThreadsTheEngineUsed) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  const auto study = parse_study(json::parse(kTinyHysteresis), "tiny.json");
  RunGraph graph = study->expand({});
  store.register_study(study->definition(), graph);
  EngineRunExecutor executor(store);
  RunActivity activity;
  activity.threads = 4;
  const RunOutcome outcome = executor.execute({graph.node(0), ""}, activity, {});
  ASSERT_EQ(outcome.kind, RunOutcome::Kind::done) << outcome.error;
  EXPECT_EQ(outcome.threads, 1);

  Scheduler scheduler(*study, graph, store, executor, SchedulerOptions{4, false});
  EXPECT_EQ(scheduler.run().failed, 0u);
  const QueryTable t = store.query("SELECT DISTINCT threads FROM runs WHERE status = 'done'");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(*t.rows[0][0], "1") << "one chain on 4 workers was given 4 threads, used 1";
}

TEST(EngineRuns, AResumedRunCountsTheWallTimeOfEarlierSessions) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  const auto study = parse_study(json::parse(kTinyHysteresis), "tiny.json");
  const RunGraph graph = study->expand({});
  store.register_study(study->definition(), graph);
  EngineRunExecutor executor(store, 3600);
  const RunNode& node = graph.node(0);
  std::stop_source stop;
  stop.request_stop();  // checkpoints after the first sample and returns
  RunActivity first;
  ASSERT_EQ(executor.execute({node, ""}, first, stop.get_token()).kind,
            RunOutcome::Kind::interrupted);
  std::optional<InFlightCheckpoint> saved = store.checkpoint(node.run_id);
  ASSERT_TRUE(saved);
  // As if the earlier sessions had taken 1000 s of wall time.
  store.save_checkpoint(node.run_id, saved->blob, 0.1, 1000);
  RunActivity resumed;
  const RunOutcome done = executor.execute({node, ""}, resumed, {});
  ASSERT_EQ(done.kind, RunOutcome::Kind::done) << done.error;
  EXPECT_GE(done.wall_s, 1000);
  EXPECT_LT(done.wall_s, 1000 + 600);
}

TEST(EngineRuns, AChainedStudyWithoutFinalStatesKeepsTheStatesItsRunsStartFrom) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  const auto study = parse_study(json::parse(R"({
    "name": "chain", "kind": "hysteresis", "model": {"R_over_d": 4, "density": 3},
    "run": {"steady_state": false, "equilibration_time": 1, "measurement_time": 1,
            "sample_interval": 0.25, "msd_frames": 8},
    "R_over_d": [4], "Cv": [0.5, 2, 6], "output": {"final_states": false}
  })"),
                                 "chain.json");
  RunGraph graph = study->expand({});
  store.register_study(study->definition(), graph);
  std::size_t parents = 0;
  for (std::size_t i = 0; i < graph.size(); ++i)
    if (!graph.children(i).empty() || graph.node(i).state_needed) ++parents;
  ASSERT_GE(parents, 4u) << "a chained study: forward and backward branches";
  EngineRunExecutor executor(store);
  Scheduler scheduler(*study, graph, store, executor, SchedulerOptions{2, false});
  const SchedulerReport report = scheduler.run();
  EXPECT_EQ(report.failed, 0u) << (report.failures.empty() ? "" : report.failures.front());
  EXPECT_EQ(report.blocked, 0u);
  EXPECT_EQ(report.executed, graph.run_count());
  // Only the states other runs start from are kept: "final_states": false drops the rest.
  const QueryTable kept = store.query("SELECT COUNT(*) FROM final_states");
  EXPECT_EQ(*kept.rows[0][0], std::to_string(parents));
}

TEST(EngineRuns, ImpulseBisectionConvergesOnATinySystem) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  auto study = parse_study(json::parse(R"({
    "name": "imp", "kind": "impulse_bisection", "model": {"R_over_d": 5},
    "run": {"steady_state": {"min_time": 2, "window": 2, "max_time": 6}, "measurement_time": 2},
    "Cv": 0.5, "directions": ["forward"], "modes": ["dispersed"], "u": [3],
    "probe": {"duration": 2, "measure": 2, "ordered_V": 0.3},
    "fraction": {"low": 0, "high": 1, "tolerance": 0.15}
  })"),
                           "imp.json");
  RunGraph graph = study->expand({});
  store.register_study(study->definition(), graph);
  EngineRunExecutor executor(store);
  Scheduler scheduler(*study, graph, store, executor, SchedulerOptions{2, false});
  const SchedulerReport report = scheduler.run();
  EXPECT_EQ(report.failed, 0u);
  ASSERT_GT(graph.size(), 3u) << "probes were added as outcomes came in";

  const QueryTable t = store.query("SELECT f_low, f_high, probes FROM impulse_thresholds");
  ASSERT_EQ(t.rows.size(), 1u);
  // Right after a kick of all agents at 3U the crowd turns as one (V ~ f u at first), so
  // averaged over the 2 s after the kick the ends of the bracket come out no and yes.
  ASSERT_TRUE(t.rows[0][0] && t.rows[0][1]) << "a kick of all agents at 3U orders the crowd";
  EXPECT_LE(std::stod(*t.rows[0][1]) - std::stod(*t.rows[0][0]), 0.15 + 1e-12);
  const QueryTable ends = store.query(
      "SELECT fraction, transitioned FROM probes WHERE fraction IN (0, 1) ORDER BY fraction");
  ASSERT_EQ(ends.rows.size(), 2u);
  EXPECT_EQ(*ends.rows[0][1], "0");
  EXPECT_EQ(*ends.rows[1][1], "1");
  EXPECT_NE(study->report().at(0).find("f_crit = "), std::string::npos);
}

}  // namespace
}  // namespace sweep::orchestrator
