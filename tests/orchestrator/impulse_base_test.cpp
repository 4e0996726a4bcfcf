// The impulse study checks its bases before searching: the forward base disordered and the
// backward base rotating by the study's own rule (Vavg >= probe.ordered_V), over the whole
// measurement window (the smoothed V, not only its mean). A base in the wrong phase stops
// its direction's searches with a message; no probe runs from it and no threshold is
// reported. The check reads the engine's series in the session that ran the base, and the
// stored samples in a session that resumes.

#include <gtest/gtest.h>

#include <functional>

#include "fake_runs.hpp"
#include "scratch_dir.hpp"
#include "study_session.hpp"
#include "sweep/orchestrator/store/store.hpp"

namespace sweep::orchestrator {
namespace {

using nlohmann::json;
using testing::done_with;
using testing::FakeExecutor;
using testing::ScratchDir;
using testing::session;

const char* kImpulse = R"({
  "name": "i", "kind": "impulse_bisection", "model": {"R_over_d": 5}, "Cv": 1,
  "run": {"steady_state": {"min_time": 2, "window": 2, "max_time": 6}, "measurement_time": 2},
  "base": {"backward_from_Cv": 4},
  "modes": ["dispersed"], "u": [1],
  "probe": {"duration": 4, "measure": 1},
  "fraction": {"low": 0, "high": 1, "tolerance": 0.05}
})";

// A run of 41 samples 1 s apart, measured over (20, 40] s, with V(t) as given.
RunOutcome done_with_series(const std::function<double(double)>& V, int sense = 1) {
  RunOutcome o = done_with(0, sense);
  engine::RunResult& r = std::get<engine::RunResult>(o.result);
  r.series.clear();
  double sum = 0;
  for (int i = 0; i <= 40; ++i) {
    r.series.push_back({static_cast<double>(i), V(i), 0, V(i), 0.8, 0.1});
    if (i > 20) sum += V(i);
  }
  r.measure_start = 20;
  r.measure_end = 40;
  r.Vavg = sum / 20;
  return o;
}

// Probes: forward orders above f = 0.3, backward loses its rotation above f = 0.45.
RunOutcome probe(const RunNode& node) {
  const bool over = node.impulse->fraction >= (node.direction == "forward" ? 0.3 : 0.45);
  if (node.direction == "forward") return over ? done_with(0.6, -1) : done_with(0.05);
  return over ? done_with(0.05, -1) : done_with(0.6, +1);
}

using BaseOutcome = std::function<RunOutcome(const RunNode&)>;

FakeExecutor executor_with(BaseOutcome forward_base, BaseOutcome backward_base) {
  return FakeExecutor([=](const RunNode& node) {
    if (node.impulse) return probe(node);
    if (node.direction == "forward") return forward_base(node);
    // The preparation at backward_from_Cv rotates; the base at Cv is the one checked.
    if (node.config.sim.model.Cv != 1) return done_with(0.7, +1);
    return backward_base(node);
  });
}

RunOutcome steady_disorder(const RunNode&) {
  return done_with_series([](double) { return 0.05; });
}
RunOutcome steady_rotation(const RunNode&) {
  return done_with_series([](double) { return 0.6; });
}
// Mean 0.17 over the window (disordered by the mean), but ordered from t = 35 s.
RunOutcome orders_late(const RunNode&) {
  return done_with_series([](double t) { return t >= 35 ? 0.45 : 0.05; });
}
// Mean 0.37 (rotating by the mean), but its rotation is gone from t = 33 s.
RunOutcome stops_rotating_late(const RunNode&) {
  return done_with_series([](double t) { return t >= 33 ? 0.02 : 0.6; });
}

std::string line_of(const Study& study, const std::string& direction) {
  for (const std::string& line : study.report())
    if (line.rfind(direction, 0) == 0) return line;
  return "";
}

std::string probes_of(Store& store, const std::string& direction) {
  const QueryTable t = store.query(
      "SELECT COUNT(*) FROM probes p JOIN runs r ON r.run_id = p.run_id WHERE r.direction = '" +
      direction + "'");
  return *t.rows.at(0).at(0);
}

std::string thresholds_of(Store& store, const std::string& direction) {
  const QueryTable t = store.query(
      "SELECT COUNT(*) FROM impulse_thresholds WHERE f_crit IS NOT NULL AND direction = '" +
      direction + "'");
  return *t.rows.at(0).at(0);
}

// One session of the study in a fresh database, with the bases' outcomes given.
struct Session {
  ScratchDir dir;
  Store store{dir.file("s.db"), Store::Access::read_write};
  std::unique_ptr<Study> study;
  Session(BaseOutcome forward_base, BaseOutcome backward_base) {
    FakeExecutor executor = executor_with(std::move(forward_base), std::move(backward_base));
    session(json::parse(kImpulse), store, executor, 2, false, &study);
  }
};

// `stopped`'s searches ended with `message` before any probe; the other direction's ran.
void expect_stopped(Session& s, const std::string& stopped, const std::string& message) {
  const std::string other = stopped == "forward" ? "backward" : "forward";
  const std::string line = line_of(*s.study, stopped);
  EXPECT_NE(line.find("skipped: the " + stopped + " base state " + message), std::string::npos)
      << line;
  EXPECT_EQ(probes_of(s.store, stopped), "0");
  EXPECT_EQ(thresholds_of(s.store, stopped), "0") << "no threshold at f = 0 or 1 reported";
  EXPECT_EQ(thresholds_of(s.store, other), "1") << "the other direction is searched";
}

TEST(ImpulseBase, BasesInTheirPhasesOverTheWholeWindowAreSearched) {
  Session s(steady_disorder, steady_rotation);
  EXPECT_NE(line_of(*s.study, "forward").find("f_crit = "), std::string::npos);
  EXPECT_NE(line_of(*s.study, "backward").find("f_crit = "), std::string::npos);
  EXPECT_EQ(thresholds_of(s.store, "forward"), "1");
  EXPECT_EQ(thresholds_of(s.store, "backward"), "1");
}

TEST(ImpulseBase, AnOrderedForwardBaseStopsItsSearches) {
  Session s(steady_rotation, steady_rotation);
  expect_stopped(s, "forward", "is already ordered (Vavg = 0.600");
}

TEST(ImpulseBase, AForwardBaseThatOrdersInsideItsWindowStopsItsSearches) {
  Session s(orders_late, steady_rotation);
  expect_stopped(s, "forward", "orders inside its measurement window (Vavg = 0.170");
  EXPECT_NE(line_of(*s.study, "forward").find(">= ordered_V = 0.2 at t = 35 s"), std::string::npos);
}

TEST(ImpulseBase, ABackwardBaseThatStopsRotatingInsideItsWindowStopsItsSearches) {
  Session s(steady_disorder, stops_rotating_late);
  expect_stopped(s, "backward", "stops rotating inside its measurement window (Vavg = 0.368");
  EXPECT_NE(line_of(*s.study, "backward").find("< ordered_V = 0.2 at t = 35 s"), std::string::npos);
}

TEST(ImpulseBase, AResumedStudyChecksItsStoredBasesTheSameWay) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  FakeExecutor first = executor_with(orders_late, stops_rotating_late);
  std::unique_ptr<Study> study;
  session(json::parse(kImpulse), store, first, 2, false, &study);
  const std::string forward = line_of(*study, "forward"), backward = line_of(*study, "backward");
  ASSERT_NE(forward.find("orders inside"), std::string::npos) << forward;

  // The bases are done: the second session reads their summaries (and samples) back.
  FakeExecutor second = executor_with(steady_disorder, steady_rotation);
  const SchedulerReport report = session(json::parse(kImpulse), store, second, 2, false, &study);
  EXPECT_EQ(report.executed, 0u);
  EXPECT_EQ(line_of(*study, "forward"), forward);
  EXPECT_EQ(line_of(*study, "backward"), backward);
}

}  // namespace
}  // namespace sweep::orchestrator
