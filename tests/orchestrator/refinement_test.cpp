// Adaptive refinement of chained branches, with a test-double executor whose crowd jumps
// at known Cv: every bracket ends inside its coarse one and no wider than the target, new
// points start from their own side's neighbour, a resumed session repeats nothing, and the
// dry-run bound holds.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "fake_runs.hpp"
#include "scratch_dir.hpp"
#include "study_session.hpp"
#include "sweep/orchestrator/config/text_format.hpp"
#include "sweep/orchestrator/config/value_list.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "sweep/orchestrator/studies/hysteresis_study.hpp"
#include "sweep/orchestrator/studies/study_kinds.hpp"

namespace sweep::orchestrator {
namespace {

using nlohmann::json;
using testing::done_with;
using testing::FakeExecutor;
using testing::ScratchDir;
using testing::session;

const char* kRefinedHysteresis = R"({
  "name": "h", "kind": "hysteresis", "model": {"R_over_d": 4},
  "run": {"steady_state": {"min_time": 2, "window": 2, "max_time": 6}, "measurement_time": 2},
  "R_over_d": [4, 5], "Cv": {"from": 0.5, "to": 4, "step": 0.5}, "refine": {"to": 0.1}
})";

// Where the fake crowd jumps: ordered from this Cv up (forward), stays ordered down to the
// lower one (backward); the loop moves with R/d.
double threshold(const RunNode& node) {
  const double R_over_d = node.config.radius().value() / node.config.sim.model.d;
  return (node.direction == "backward" ? 1.37 : 2.71) + 0.1 * (R_over_d - 4);
}

RunOutcome jumping_crowd(const RunNode& node) {
  return done_with(node.config.sim.model.Cv >= threshold(node) ? 0.8 : 0.05);
}

double number(const std::optional<std::string>& cell) {
  return std::stod(cell.value());
}

TEST(Refinement, LocatesEachJumpToItsTargetInsideTheCoarseBracket) {
  for (int jobs : {1, 4}) {
    ScratchDir dir;
    Store store(dir.file("s.db"), Store::Access::read_write);
    FakeExecutor executor(jumping_crowd);
    std::unique_ptr<Study> study;
    const SchedulerReport report =
        session(json::parse(kRefinedHysteresis), store, executor, jobs, false, &study);
    EXPECT_TRUE(executor.order_violations().empty());
    EXPECT_EQ(report.failed + report.blocked, 0u);
    // 8 coarse points per branch 0.5 apart; 0.1 takes 3 bisections (0.25, 0.125, 0.0625).
    EXPECT_EQ(report.executed, 2u * 2u * (8u + 3u));
    const QueryTable t = store.query(
        "SELECT R_over_d, forward_Cv_below, forward_Cv_above, forward_width, backward_Cv_below, "
        "backward_Cv_above, backward_width FROM critical_points WHERE study = 'h' "
        "ORDER BY R_over_d");
    ASSERT_EQ(t.rows.size(), 2u);
    for (const auto& row : t.rows) {
      const double R_over_d = number(row[0]);
      RunNode probe;
      for (const char* direction : {"forward", "backward"}) {
        const std::size_t c = std::string(direction) == "forward" ? 1 : 4;
        const double jump =
            (std::string(direction) == "forward" ? 2.71 : 1.37) + 0.1 * (R_over_d - 4);
        const double below = number(row[c]), above = number(row[c + 1]);
        EXPECT_LT(below, jump) << direction << " R/d " << R_over_d;
        EXPECT_GE(above, jump) << direction << " R/d " << R_over_d;
        EXPECT_LE(number(row[c + 2]), 0.1) << direction;
        // Inside the coarse bracket (the 0.5 grid point below the jump and the one above).
        EXPECT_GE(below, std::floor(jump / 0.5) * 0.5);
        EXPECT_LE(above, std::floor(jump / 0.5) * 0.5 + 0.5);
      }
    }
    for (const std::string& line : study->report())
      EXPECT_NE(line.find("width 0.0625 after 3 refinement runs"), std::string::npos) << line;
  }
}

TEST(Refinement, NewPointsStartFromTheirOwnSidesNeighbour) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  FakeExecutor executor(jumping_crowd);
  session(json::parse(kRefinedHysteresis), store, executor, 2);
  // Every run's parent on its branch: forward from the next lower Cv already run, backward
  // from the next higher; the hysteresis view lists each branch in Cv order.
  const QueryTable t = store.query(
      "SELECT h.direction, h.Cv, p.Cv, h.R_over_d, h.position FROM hysteresis h "
      "JOIN runs r ON r.run_id = h.run_id JOIN runs p ON p.run_id = r.parent_run_id "
      "WHERE h.study = 'h' AND h.position >= 8");
  ASSERT_EQ(t.rows.size(), 2u * 2u * 3u);
  for (const auto& row : t.rows) {
    const double Cv = number(row[1]), parent_Cv = number(row[2]);
    if (*row[0] == "forward")
      EXPECT_LT(parent_Cv, Cv);
    else
      EXPECT_GT(parent_Cv, Cv);
    // The neighbour: no run of the branch that came before it (coarse points, earlier
    // midpoints: lower positions) lies between the point and its parent.
    const std::string between = *row[0] == "forward" ? "Cv > " + *row[2] + " AND Cv < " + *row[1]
                                                     : "Cv < " + *row[2] + " AND Cv > " + *row[1];
    const QueryTable others = store.query(
        "SELECT COUNT(*) FROM hysteresis h2 WHERE study = 'h' AND direction = '" + *row[0] +
        "' AND R_over_d = " + *row[3] + " AND position < " + *row[4] + " AND " + between);
    EXPECT_EQ(*others.rows[0][0], "0") << *row[0] << " Cv " << Cv;
  }
  const QueryTable order =
      store.query("SELECT direction, Cv FROM hysteresis WHERE study = 'h' AND R_over_d = 4");
  for (std::size_t i = 1; i < order.rows.size(); ++i) {
    if (*order.rows[i][0] != *order.rows[i - 1][0]) continue;
    const double step = number(order.rows[i][1]) - number(order.rows[i - 1][1]);
    if (*order.rows[i][0] == "forward")
      EXPECT_GT(step, 0);
    else
      EXPECT_LT(step, 0);
  }
}

TEST(Refinement, AResumedSessionRepeatsNothingAndFinishes) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  std::stop_source stop;
  int calls = 0;
  FakeExecutor stopping([&](const RunNode& node) {
    // Stop in the middle of the refinement rounds (after 16 + 4 runs).
    if (++calls == 36) stop.request_stop();
    if (stop.stop_requested()) {
      RunOutcome o;
      o.kind = RunOutcome::Kind::interrupted;
      return o;
    }
    return jumping_crowd(node);
  });
  const SchedulerReport first = session(json::parse(kRefinedHysteresis), store, stopping, 1, false,
                                        nullptr, stop.get_token());
  EXPECT_TRUE(first.stopped);
  std::set<std::string> done;
  for (const auto& row : store.query("SELECT run_id FROM results").rows) done.insert(*row[0]);
  EXPECT_EQ(done.size(), 35u);

  FakeExecutor rest(jumping_crowd);
  const SchedulerReport second = session(json::parse(kRefinedHysteresis), store, rest, 1);
  EXPECT_EQ(second.already_done, 35u);
  for (const std::string& id : rest.started()) EXPECT_EQ(done.count(id), 0u) << id;
  EXPECT_EQ(second.executed + second.already_done, 2u * 2u * (8u + 3u));

  // Same runs, same ids as one uninterrupted session.
  ScratchDir other;
  Store fresh(other.file("s.db"), Store::Access::read_write);
  FakeExecutor whole(jumping_crowd);
  session(json::parse(kRefinedHysteresis), fresh, whole, 3);
  std::set<std::string> resumed_ids, whole_ids;
  for (const auto& row : store.query("SELECT run_id FROM results").rows)
    resumed_ids.insert(*row[0]);
  for (const auto& row : fresh.query("SELECT run_id FROM results").rows) whole_ids.insert(*row[0]);
  EXPECT_EQ(resumed_ids, whole_ids);
}

TEST(Refinement, ABranchWithoutAJumpIsNotRefinedAndTheBoundHolds) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  FakeExecutor executor([](const RunNode&) { return done_with(0.05); });
  std::unique_ptr<Study> study;
  const SchedulerReport report =
      session(json::parse(kRefinedHysteresis), store, executor, 2, false, &study);
  EXPECT_EQ(report.executed, 2u * 2u * 8u);
  for (const std::string& line : study->report())
    EXPECT_NE(line.find("no transition"), std::string::npos) << line;
  // The dry run's bound: per branch 3 bisections of its widest gap + 2 for a split jump.
  const Study::DynamicEstimate estimate = study->dynamic_estimate(study->expand({}));
  EXPECT_EQ(estimate.runs, 2u * 2u * 5u);
  EXPECT_EQ(estimate.rounds, 5u);
}

TEST(Refinement, StudyFileErrorsNameTheField) {
  json doc = json::parse(kRefinedHysteresis);
  doc["refine"] = {{"to", 0}};
  EXPECT_THROW(
      {
        try {
          parse_study(doc, "s.json");
        } catch (const ConfigError& e) {
          EXPECT_NE(std::string(e.what()).find("/refine/to"), std::string::npos) << e.what();
          throw;
        }
      },
      ConfigError);
  doc["refine"] = {{"width", 0.1}};
  EXPECT_THROW(parse_study(doc, "s.json"), ConfigError);
  json grid = {{"name", "g"},
               {"kind", "grid"},
               {"model", {{"R_over_d", 4}}},
               {"axes", {{"Cv", {1, 2}}, {"beta", {0.01, 0.02}}}},
               {"refine", {{"to", 0.1}}}};
  try {
    parse_study(grid, "g.json");
    ADD_FAILURE() << "a grid without chain_along took 'refine'";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("chain_along"), std::string::npos) << e.what();
  }
}

// Order that sets in gradually: Vavg ramps from 0.05 to 0.8 over Cv 2.2 .. 2.8 (forward;
// 1.0 .. 1.6 backward), so bisection cannot find one sharp step of width 0.1.
RunOutcome ramping_crowd(const RunNode& node) {
  const double lo = node.direction == "backward" ? 1.0 : 2.2;
  const double x = std::clamp((node.config.sim.model.Cv - lo) / 0.6, 0.0, 1.0);
  return done_with(0.05 + 0.75 * x);
}

// The report's bracket of each branch, "[lo, hi]", and the view's, per (R/d, direction).
std::map<std::string, std::string> view_brackets(Store& store) {
  std::map<std::string, std::string> out;
  const QueryTable t = store.query(
      "SELECT R_over_d, forward_Cv_below, forward_Cv_above, backward_Cv_below, backward_Cv_above "
      "FROM critical_points WHERE study = 'h'");
  for (const auto& row : t.rows) {
    const std::string size = format_value(std::stod(*row[0]));
    if (row[1])
      out["R_over_d=" + size + " forward"] =
          "[" + format_value(std::stod(*row[1])) + ", " + format_value(std::stod(*row[2])) + "]";
    if (row[3])
      out["R_over_d=" + size + " backward"] =
          "[" + format_value(std::stod(*row[3])) + ", " + format_value(std::stod(*row[4])) + "]";
  }
  return out;
}

void expect_report_matches_view(const Study& study, Store& store) {
  const std::map<std::string, std::string> view = view_brackets(store);
  for (const std::string& line : study.report()) {
    const std::size_t in = line.find("transition in ");
    if (in == std::string::npos) continue;
    const std::string key = line.substr(0, line.find(" seed="));
    const std::string bracket = line.substr(in + 14, line.find(']', in) - in - 13);
    ASSERT_TRUE(view.count(key)) << line;
    EXPECT_EQ(view.at(key), bracket) << line;
  }
}

TEST(Refinement, TheReportedBracketIsTheViewsCriticalPoint) {
  for (auto crowd : {jumping_crowd, ramping_crowd}) {
    ScratchDir dir;
    Store store(dir.file("s.db"), Store::Access::read_write);
    FakeExecutor executor(crowd);
    std::unique_ptr<Study> study;
    const SchedulerReport report =
        session(json::parse(kRefinedHysteresis), store, executor, 2, false, &study);
    expect_report_matches_view(*study, store);
    // Within every branch's budget (3 bisections + 2), which the dry run counts.
    EXPECT_LE(report.executed, 2u * 2u * (8u + 5u));
  }
}

TEST(Refinement, AGradualChangeStopsAtTheBudgetAndSaysSo) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  FakeExecutor executor(ramping_crowd);
  std::unique_ptr<Study> study;
  session(json::parse(kRefinedHysteresis), store, executor, 2, false, &study);
  for (const std::string& line : study->report())
    EXPECT_NE(line.find("not reached: its budget of 5 runs is spent"), std::string::npos) << line;
  // The critical point still lies in the ramp.
  const QueryTable t = store.query("SELECT Cv_crit_forward, Cv_crit_backward FROM critical_points");
  for (const auto& row : t.rows) {
    EXPECT_GT(std::stod(*row[0]), 2.2);
    EXPECT_LT(std::stod(*row[0]), 2.8);
    EXPECT_GT(std::stod(*row[1]), 1.0);
    EXPECT_LT(std::stod(*row[1]), 1.6);
  }
}

// "rule": "half_height" bisects the pair in which Vavg crosses half its plateau: on the ramp
// (plateau 0.8, level 0.4) at 2.2 + 0.6 x 0.35 / 0.75 = 2.48 forward, 1.28 backward. The
// bracket reaches the target where the jump rule runs out of budget, and the
// transition_points view's interpolated point is exact on the straight ramp.
TEST(Refinement, TheHalfHeightRuleRefinesAGradualChangeToItsTarget) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  FakeExecutor executor(ramping_crowd);
  std::unique_ptr<Study> study;
  json doc = json::parse(kRefinedHysteresis);
  doc["refine"]["rule"] = "half_height";
  session(doc, store, executor, 2, false, &study);
  for (const std::string& line : study->report())
    EXPECT_EQ(line.find("not reached"), std::string::npos) << line;
  const QueryTable t = store.query(
      "SELECT direction, Cv_crit, Cv_below, Cv_above, width FROM transition_points WHERE study = "
      "'h' AND rule = 'half_height'");
  ASSERT_EQ(t.rows.size(), 4u);
  for (const auto& row : t.rows) {
    const double crossing = *row[0] == "forward" ? 2.48 : 1.28;
    EXPECT_NEAR(number(row[1]), crossing, 1e-9) << *row[0];
    EXPECT_LE(number(row[2]), crossing);
    EXPECT_GE(number(row[3]), crossing);
    EXPECT_LE(number(row[4]), 0.1);
  }
  // Unknown rules, and the rule on a grid, are refused with the field's path.
  for (const char* rule : {"steepest", "half_height"}) {
    json bad = doc;
    bad["refine"]["rule"] = rule;
    if (std::string(rule) == "half_height") {
      bad = {{"name", "g"},
             {"kind", "grid"},
             {"model", {{"R_over_d", 4}}},
             {"axes", {{"beta", {0.01}}, {"Cv", {1, 2}}}},
             {"chain_along", "Cv"},
             {"refine", {{"to", 0.1}, {"rule", "half_height"}}}};
    }
    try {
      parse_study(bad, "s.json");
      ADD_FAILURE() << "refine.rule " << rule << " was accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("/refine/rule"), std::string::npos) << e.what();
    }
  }
}

// A grid chained along Cv: the jump moves with beta (Cv_crit = 100 beta + 0.3); refinement
// brackets it per beta, and the phase_boundary view reports those brackets.
TEST(Refinement, AGridChainedAlongCvTracesThePhaseBoundary) {
  const json grid = json::parse(R"({
    "name": "g", "kind": "grid", "model": {"R_over_d": 4},
    "run": {"steady_state": {"min_time": 2, "window": 2, "max_time": 6}, "measurement_time": 2},
    "axes": {"beta": [0.01, 0.02, 0.03], "Cv": {"from": 0.5, "to": 4.5, "step": 1}},
    "chain_along": "Cv", "chain_direction": "descending", "refine": {"to": 0.1}
  })");
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  FakeExecutor executor([](const RunNode& node) {
    const engine::ModelParams& m = node.config.sim.model;
    return done_with(m.Cv >= 100 * m.beta + 0.3 ? 0.8 : 0.05);
  });
  const SchedulerReport report = session(grid, store, executor, 2);
  EXPECT_TRUE(executor.order_violations().empty());
  // Gaps of 1 take 4 bisections to 0.0625.
  EXPECT_EQ(report.executed, 3u * (5u + 4u));
  const QueryTable t =
      store.query("SELECT beta, Cv_below, Cv_above, width FROM phase_boundary ORDER BY beta");
  ASSERT_EQ(t.rows.size(), 3u);
  for (const auto& row : t.rows) {
    const double jump = 100 * std::stod(*row[0]) + 0.3;
    EXPECT_LT(std::stod(*row[1]), jump) << *row[0];
    EXPECT_GE(std::stod(*row[2]), jump) << *row[0];
    EXPECT_LE(std::stod(*row[3]), 0.1) << *row[0];
  }
  // A descending chain: each refinement run starts from the next higher Cv already run.
  const QueryTable parents = store.query(
      "SELECT r.Cv, p.Cv FROM study_runs s JOIN runs r ON r.run_id = s.run_id "
      "JOIN runs p ON p.run_id = r.parent_run_id WHERE s.study = 'g' AND s.position >= 5");
  ASSERT_EQ(parents.rows.size(), 3u * 4u);
  for (const auto& row : parents.rows) EXPECT_GT(std::stod(*row[1]), std::stod(*row[0]));
}

}  // namespace
}  // namespace sweep::orchestrator
