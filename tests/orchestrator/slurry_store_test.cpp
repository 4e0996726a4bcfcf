// Slurry runs in the store: registration with their scenario, one transaction per finished
// run (slurry_results, profiles, samples, final state), the views drum_regimes and
// dam_froude, and the summary a resumed study reads back; and a real tiny drum run through
// the executor and scheduler, stopped and resumed from its checkpoint.

#include <gtest/gtest.h>

#include <thread>

#include "scratch_dir.hpp"
#include "stop_and_resume.hpp"
#include "sweep/orchestrator/execution/engine_run_executor.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "sweep/orchestrator/studies/study_kinds.hpp"

namespace sweep::orchestrator {
namespace {

using nlohmann::json;
using testing::ScratchDir;

std::string scalar(Store& store, const std::string& sql) {
  const QueryTable t = store.query(sql);
  return t.rows.empty() || !t.rows[0][0] ? "NULL" : *t.rows[0][0];
}

DrumResult fake_drum(engine::DrumRegime regime, double Fr) {
  engine::SlurryResult r;
  r.scenario = "drum";
  r.omega = 0.24;
  r.Fr = Fr;
  r.grains = 3;
  r.regime = regime;
  r.drum_metrics = {0.95, 0.01, 0.4, 0.6, 0.8};
  r.depth.depth = {0.005, 0.015, 0.025};
  r.depth.velocity = {0.04, 0.01, -0.01};
  r.depth.count = {5, 6, 0};
  r.depth.surface_velocity = 0.04;
  r.depth.fluidized_depth = 0.02;
  r.depth.surface_velocity_err = 0.002;
  r.depth.fluidized_depth_err = 0.003;
  r.depth.blocks = 10;
  r.depth.delta_blocks = 9;
  r.converged = true;
  r.steady_time = 1.5;
  r.measure_start = 1.5;
  r.measure_end = 1.5 + 2 * M_PI / r.omega;  // one turn
  for (int i = 0; i < 4; ++i) {
    engine::SlurrySample s;
    s.t = 0.05 * i;
    s.drum = r.drum_metrics;
    s.kinetic_energy = 1e-4 * i;
    r.series.push_back(s);
  }
  r.steps = 500;
  r.final_state.r = {{0, -0.01}, {0.01, -0.01}, {-0.01, -0.02}, {0, 0.05}};
  r.final_state.v.assign(4, engine::Vec2::Zero());
  r.final_state.a.assign(4, engine::Vec2::Zero());
  r.final_state.n_agents = 3;
  r.final_state.time = 2;
  return {r};
}

InclineDamResult fake_dam(double froude, bool dead_zone) {
  engine::SlurryResult r;
  r.scenario = "incline_dam";
  r.Fr = froude;
  r.grains = 2;
  r.surface.x = {0.1, 0.3, 0.5};
  r.surface.height = {0.02, 0.025, 0.04};
  r.surface.incoming_height = 0.02;
  r.surface.incoming_speed = 0.9;
  r.surface.froude = froude;
  r.surface.nfs = {1, 1.25, 2};
  r.surface.L_star = {0, 0.5, 1};
  r.surface.speed = {0.9, 0.5, 0.01};
  r.surface.local_froude = {2.4, 1.1, 0.02};
  r.surface.dead_zone = dead_zone;
  r.surface.dead_zone_length = dead_zone ? 0.1 : 0;
  r.final_state.r = {{0.1, 0.01}, {0.2, 0.01}, {0, 0}};
  r.final_state.v.assign(3, engine::Vec2::Zero());
  r.final_state.a.assign(3, engine::Vec2::Zero());
  r.final_state.n_agents = 2;
  return {r};
}

TEST(SlurryStore, DrumRunsRoundTripAndFillTheRegimeView) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  const auto study = parse_study(json::parse(R"({
    "name": "drums", "kind": "grid",
    "scenario": {"kind": "drum", "D": 0.1, "fill": 0.5, "rpm": 2.3},
    "run": {"min_turns": 0.25},
    "axes": {"Cv": [0.02, 0.2], "Fr": [0.01, 1]}
  })"),
                                 "drums.json");
  const RunGraph graph = study->expand({});
  store.register_study(study->definition(), graph);
  ASSERT_EQ(scalar(store, "SELECT COUNT(*) FROM slurry_runs"), "4");
  const std::string id = graph.node(1).run_id;  // Cv 0.02, Fr 1
  EXPECT_EQ(scalar(store,
                   "SELECT scenario || ' ' || D || ' ' || fill || ' ' || Fr "
                   "FROM slurry_runs WHERE run_id = '" +
                       id + "'"),
            "drum 0.1 0.5 1.0");
  EXPECT_EQ(scalar(store, "SELECT R || ' ' || Cv FROM runs WHERE run_id = '" + id + "'"),
            "0.05 0.02");
  EXPECT_EQ(scalar(store, "SELECT density IS NULL FROM runs WHERE run_id = '" + id + "'"), "1");
  EXPECT_GT(std::stod(scalar(store, "SELECT rpm FROM slurry_runs WHERE run_id = '" + id + "'")), 50)
      << "rpm resolved from Fr = 1 for a 0.1 m drum";

  store.mark_running(id, 2);
  store.save_checkpoint(id, {1, 2}, 0.5, 0.1);
  store.record(FinishedRun{graph.node(1), 3.5, 2, OutputOptions{}, true},
               fake_drum(engine::DrumRegime::centrifuging, 1));
  EXPECT_EQ(store.status(id), RunStatus::done);
  EXPECT_FALSE(store.checkpoint(id));
  EXPECT_EQ(store.summary(id)->phase, "centrifuging") << "a resumed study sees it done";
  EXPECT_EQ(scalar(store,
                   "SELECT regime || ' ' || V_s || ' ' || fluidized_depth || ' ' || "
                   "grains FROM slurry_results"),
            "centrifuging 0.04 0.02 3");
  EXPECT_EQ(scalar(store, "SELECT froude IS NULL AND dead_zone IS NULL FROM slurry_results"), "1");
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM depth_profiles"), "3");
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM slurry_samples WHERE front IS NULL"), "4");
  EXPECT_EQ(scalar(store, "SELECT N || ' ' || steps || ' ' || wall_s FROM runs WHERE run_id = '" +
                              id + "'"),
            "3 500 3.5");
  EXPECT_EQ(store.final_state(id)->r,
            fake_drum(engine::DrumRegime::rolling, 0).slurry.final_state.r);
  const QueryTable view = store.query("SELECT Cv, round(Fr, 6), regime, run_id FROM drum_regimes");
  ASSERT_EQ(view.rows.size(), 1u);
  EXPECT_EQ(*view.rows[0][2], "centrifuging");
  EXPECT_EQ(*view.rows[0][3], id);
  // The measurement with its errors, and whether and when the bed was steady.
  EXPECT_EQ(scalar(store,
                   "SELECT V_s || ' ' || V_s_err || ' ' || fluidized_depth || ' ' || "
                   "fluidized_depth_err || ' ' || blocks || ' ' || delta_blocks || ' ' || "
                   "converged || ' ' || round(turns_measured, 9) FROM drum_measures"),
            "0.04 0.002 0.02 0.003 10 9 1 1.0");
  EXPECT_EQ(scalar(store, "SELECT converged || ' ' || steady_time_s FROM runs WHERE run_id = '" +
                              id + "'"),
            "1 1.5");
  EXPECT_EQ(scalar(store,
                   "SELECT seeds || ' ' || delta || ' ' || (delta_spread IS NULL) || ' ' || "
                   "wall_spacing || ' ' || regimes FROM drum_depth_summary"),
            "1 0.02 1 0.005 centrifuging");
  EXPECT_EQ(scalar(store, "SELECT delta_thesis IS NULL FROM drum_depth_summary"), "1");

  // Twice is refused, not duplicated; without profiles and samples only the results.
  EXPECT_THROW(store.record(FinishedRun{graph.node(1), 1, 1, OutputOptions{}, true},
                            fake_drum(engine::DrumRegime::rolling, 1)),
               StoreError);
  OutputOptions lean;
  lean.profiles = lean.samples = false;
  store.record(FinishedRun{graph.node(0), 1, 1, lean, false},
               fake_drum(engine::DrumRegime::rolling, 0.01));
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM depth_profiles"), "3");
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM final_states"), "1");
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM drum_regimes"), "2");
  EXPECT_EQ(store.integrity_check(), "ok");
}

// The drum's depth-profile summary over seeds: mean and sample spread of delta.
TEST(SlurryStore, DepthSummaryGivesMeanAndSpreadOverSeeds) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  const auto study = parse_study(json::parse(R"({
    "name": "liao", "kind": "grid",
    "scenario": {"kind": "drum", "rpm": 2.3},
    "seeds": [1, 2, 3],
    "axes": {"Cv": [0.02]}
  })"),
                                 "liao.json");
  const RunGraph graph = study->expand({});
  store.register_study(study->definition(), graph);
  ASSERT_EQ(graph.size(), 3u);
  const double deltas[] = {0.02, 0.03, 0.025};
  for (std::size_t k = 0; k < 3; ++k) {
    DrumResult r =
        fake_drum(k == 1 ? engine::DrumRegime::slipping : engine::DrumRegime::rolling, 0);
    r.slurry.depth.fluidized_depth = deltas[k];
    r.slurry.drum_metrics.wall_follow = 0.8 + 0.05 * static_cast<double>(k);
    store.record(FinishedRun{graph.node(k), 1, 1, OutputOptions{}, false}, r);
  }
  EXPECT_EQ(scalar(store,
                   "SELECT seeds || ' ' || round(delta, 9) || ' ' || round(delta_spread, 9) || ' ' "
                   "|| round(wall_follow, 9) || ' ' || round(wall_follow_spread, 9) || ' ' || "
                   "steady_runs || ' ' || regimes FROM drum_depth_summary WHERE study = 'liao'"),
            "3 0.025 0.005 0.85 0.05 3 rolling,slipping");
  // Liao's drum (D = 0.2 m at 2.3 rpm): the thesis' delta beside the model's.
  EXPECT_EQ(scalar(store, "SELECT delta_thesis FROM drum_depth_summary WHERE study = 'liao'"),
            "0.027");
}

TEST(SlurryStore, DamRunsFillTheFroudeViewAndFreeSurfaces) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  const auto study = parse_study(json::parse(R"({
    "name": "dam", "kind": "grid",
    "scenario": {"kind": "incline_dam", "flow_height": 0.02, "release_length": 0.3,
                 "run_length": 0.3, "runout_length": 0.1},
    "run": {"equilibration_time": 1, "measurement_time": 1},
    "axes": {"H_over_h": [0.75, 2.5], "Cv": [0.05, 0.2]}
  })"),
                                 "dam.json");
  const RunGraph graph = study->expand({});
  store.register_study(study->definition(), graph);
  const std::string id = graph.node(0).run_id;  // H/h 0.75, Cv 0.05
  EXPECT_EQ(
      scalar(store, "SELECT R IS NULL AND R_over_d IS NULL FROM runs WHERE run_id = '" + id + "'"),
      "1");
  EXPECT_EQ(scalar(store,
                   "SELECT H_over_h || ' ' || dam_height || ' ' || dam_position FROM "
                   "slurry_runs WHERE run_id = '" +
                       id + "'"),
            "0.75 0.015 0.6");
  store.record(FinishedRun{graph.node(0), 1, 1, OutputOptions{}, true}, fake_dam(2.5, false));
  store.record(FinishedRun{graph.node(1), 1, 1, OutputOptions{}, true}, fake_dam(0.8, true));
  EXPECT_EQ(store.summary(id)->phase, "incline_dam");
  const QueryTable view =
      store.query("SELECT Cv, H_over_h, Fr, dead_zone FROM dam_froude ORDER BY H_over_h");
  ASSERT_EQ(view.rows.size(), 2u);
  EXPECT_EQ(*view.rows[0][2], "2.5");
  EXPECT_EQ(*view.rows[1][1], "2.5");
  EXPECT_EQ(*view.rows[1][3], "1");
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM free_surface_profiles WHERE run_id = '" + id + "'"),
            "3");
  EXPECT_EQ(scalar(store,
                   "SELECT speed || ' ' || local_froude FROM free_surface_profiles WHERE "
                   "run_id = '" +
                       id + "' AND bin = 1"),
            "0.5 1.1");
  EXPECT_EQ(scalar(store, "SELECT regime IS NULL FROM slurry_results WHERE run_id = '" + id + "'"),
            "1");
}

TEST(SlurryRuns, StopAndResumeFromTheCheckpointIsExactAndTheSchedulerRecordsIt) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  auto study = parse_study(json::parse(R"({
    "name": "tiny-drum", "kind": "grid",
    "scenario": {"kind": "drum", "D": 0.06, "fill": 0.4, "Fr": 0.3},
    "run": {"steady_state": false, "min_turns": 0.1, "samples_per_turn": 20},
    "axes": {"Cv": [0.02, 2]}
  })"),
                           "tiny-drum.json");
  RunGraph graph = study->expand({});
  store.register_study(study->definition(), graph);
  EngineRunExecutor executor(store, 0.0);  // checkpoint after every sample

  RunActivity whole_activity;
  const RunOutcome whole = executor.execute({graph.node(0), ""}, whole_activity, {});
  ASSERT_EQ(whole.kind, RunOutcome::Kind::done) << whole.error;
  ASSERT_TRUE(std::holds_alternative<DrumResult>(whole.result));
  const auto slurry = [](const RunOutcome& o) { return std::get<DrumResult>(o.result).slurry; };
  EXPECT_TRUE(store.checkpoint(graph.node(0).run_id)) << "checkpoints are written while it runs";

  RunNode copy = graph.node(0);
  copy.run_id = "0000000000000001";
  const RunOutcome resumed =
      testing::stop_midway_and_resume(executor, store, copy, /*change_threads=*/true);
  ASSERT_EQ(resumed.kind, RunOutcome::Kind::done) << resumed.error;
  EXPECT_EQ(slurry(resumed).steps, slurry(whole).steps);
  EXPECT_EQ(slurry(resumed).final_state, slurry(whole).final_state);
  EXPECT_EQ(slurry(resumed).depth.velocity, slurry(whole).depth.velocity);
  EXPECT_EQ(slurry(resumed).drum_metrics.wall_follow, slurry(whole).drum_metrics.wall_follow);

  // The scheduler records both runs; a second session executes nothing.
  Scheduler scheduler(*study, graph, store, executor, SchedulerOptions{2, false});
  const SchedulerReport report = scheduler.run();
  EXPECT_EQ(report.executed, 2u);
  EXPECT_EQ(report.failed, 0u);
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM drum_regimes WHERE study = 'tiny-drum'"), "2");
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM checkpoints WHERE run_id = '" +
                              graph.node(0).run_id + "'"),
            "0")
      << "a recorded run drops its checkpoint";
  Scheduler again(*study, graph, store, executor, SchedulerOptions{2, false});
  const SchedulerReport second = again.run();
  EXPECT_EQ(second.executed, 0u);
  EXPECT_EQ(second.already_done, 2u);
}

}  // namespace
}  // namespace sweep::orchestrator
