// Critical points over seeds and rules, and times to order (docs/database.md "Ensembles").
// The jump rule's points are the critical_points view's own rows; the half-height rule
// (critical_point_rule.hpp) is defined here once, in SQL, and mirrored by
// half_height_crossing() for refinement.

#include "store_ensemble_views.hpp"

#include <sstream>

#include "sweep/orchestrator/studies/critical_point_rule.hpp"

namespace sweep::orchestrator::store_detail {
namespace {

std::string number(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

// One row per branch (study, R/d, seed, direction) and rule that has a point: Cv_crit, its
// error (jump: half the bracket; half_height: from the Vavg errors), the pair (Cv_below,
// Cv_above, width; V_, err_ before and after in visit order), the half-height rule's
// plateau and level.
std::string transition_points_view() {
  std::string jump_rows;
  for (const char* direction : {"forward", "backward"}) {
    const std::string d = direction;
    if (!jump_rows.empty()) jump_rows += "\nUNION ALL\n";
    jump_rows +=
        "SELECT study, R_over_d, seed, '" + d + "' AS direction, 'jump' AS rule, Cv_crit_" + d +
        " AS Cv_crit, " + d + "_width / 2 AS Cv_crit_err, " + d + "_Cv_below AS Cv_below, " + d +
        "_Cv_above AS Cv_above, " + d + "_width AS width, " + d + "_V_before AS V_before, " + d +
        "_V_after AS V_after, " + d + "_err_before AS err_before, " + d +
        "_err_after AS err_after, NULL AS plateau, NULL AS plateau_err, NULL AS level "
        "FROM critical_points WHERE Cv_crit_" +
        d + " IS NOT NULL";
  }
  const std::string min_jump = number(kCriticalMinJump);
  const std::string z2 = number(kCriticalMinSignificance * kCriticalMinSignificance);
  return R"sql(
CREATE VIEW transition_points AS
WITH h AS (
  SELECT study, R_over_d, seed, direction, Cv, Vavg, COALESCE(Vavg_err, 0) AS err,
         ROW_NUMBER() OVER (PARTITION BY study, R_over_d, seed, direction
                            ORDER BY CASE direction WHEN 'backward' THEN -Cv ELSE Cv END) AS step
  FROM hysteresis
  WHERE Cv IS NOT NULL AND Vavg IS NOT NULL),
top AS (
  SELECT study, R_over_d, seed, direction, Vavg AS plateau, err AS plateau_err,
         ROW_NUMBER() OVER (PARTITION BY study, R_over_d, seed, direction
                            ORDER BY Vavg DESC, step) AS rank
  FROM h),
bottom AS (
  SELECT study, R_over_d, seed, direction, Vavg AS low, err AS low_err,
         ROW_NUMBER() OVER (PARTITION BY study, R_over_d, seed, direction
                            ORDER BY Vavg, step) AS rank
  FROM h),
branch AS (
  SELECT t.study, t.R_over_d, t.seed, t.direction, t.plateau, t.plateau_err,
         t.plateau / 2 AS level
  FROM top t JOIN bottom b USING (study, R_over_d, seed, direction)
  WHERE t.rank = 1 AND b.rank = 1
    AND t.plateau - b.low >= )sql" +
         min_jump + R"sql(
    AND (t.plateau - b.low) * (t.plateau - b.low) >= )sql" +
         z2 + R"sql( * (t.plateau_err * t.plateau_err + b.low_err * b.low_err)),
pairs AS (
  SELECT study, R_over_d, seed, direction, step,
         LAG(Cv) OVER visit AS Cv_before, Cv AS Cv_after,
         LAG(Vavg) OVER visit AS V_before, Vavg AS V_after,
         LAG(err) OVER visit AS err_before, err AS err_after
  FROM h
  WINDOW visit AS (PARTITION BY study, R_over_d, seed, direction ORDER BY step)),
crossing AS (
  SELECT p.*, b.plateau, b.plateau_err, b.level,
         (b.level - p.V_before) / (p.V_after - p.V_before) AS x,
         ROW_NUMBER() OVER (PARTITION BY p.study, p.R_over_d, p.seed, p.direction
                            ORDER BY p.step) AS rank
  FROM pairs p JOIN branch b USING (study, R_over_d, seed, direction)
  WHERE p.Cv_before IS NOT NULL
    AND CASE p.direction
          WHEN 'backward' THEN p.V_before >= b.level AND p.V_after < b.level
          ELSE p.V_before < b.level AND p.V_after >= b.level END)
)sql" + jump_rows +
         R"sql(
UNION ALL
SELECT study, R_over_d, seed, direction, 'half_height' AS rule,
       Cv_before + x * (Cv_after - Cv_before) AS Cv_crit,
       ABS(Cv_after - Cv_before) / ABS(V_after - V_before)
         * sqrt((1 - x) * (1 - x) * err_before * err_before + x * x * err_after * err_after
                + plateau_err * plateau_err / 4) AS Cv_crit_err,
       MIN(Cv_before, Cv_after) AS Cv_below, MAX(Cv_before, Cv_after) AS Cv_above,
       ABS(Cv_after - Cv_before) AS width, V_before, V_after, err_before, err_after,
       plateau, plateau_err, level
FROM crossing
WHERE rank = 1
ORDER BY study, R_over_d, seed, direction DESC, rule;
)sql";
}

// Mean, standard deviation (n - 1), standard error, min and max of `x` over the rows of
// `source` grouped by `keys`, as the columns <name>, <name>_sd, <name>_se, <name>_min,
// <name>_max, with n the count of non-NULL x; a two-pass variance.
std::string seed_statistics(const std::string& x, const std::string& name) {
  return "AVG(" + x + ") AS " + name + ", sqrt(SUM((" + x + " - m_" + name + ") * (" + x + " - m_" +
         name + ")) / (COUNT(" + x + ") - 1)) AS " + name + "_sd, sqrt(SUM((" + x + " - m_" + name +
         ") * (" + x + " - m_" + name + ")) / (COUNT(" + x + ") - 1) / COUNT(" + x + ")) AS " +
         name + "_se, MIN(" + x + ") AS " + name + "_min, MAX(" + x + ") AS " + name + "_max";
}

// Per study, R/d, direction and rule, over the seeds of the hysteresis view: how many
// seeds have the branch (seeds) and how many a point by the rule (seeds_with_point), and
// Cv_crit's mean, sd, standard error (NULL below 2 points), min and max over them.
std::string critical_point_ensembles_view() {
  return R"sql(
CREATE VIEW critical_point_ensembles AS
WITH branches AS (
  SELECT DISTINCT study, R_over_d, seed, direction FROM hysteresis),
rules(rule) AS (VALUES ('jump'), ('half_height')),
points AS (
  SELECT b.study, b.R_over_d, b.seed, b.direction, r.rule, t.Cv_crit, t.Cv_crit_err,
         AVG(t.Cv_crit) OVER (PARTITION BY b.study, b.R_over_d, b.direction, r.rule) AS m_Cv_crit
  FROM branches b CROSS JOIN rules r
  LEFT JOIN transition_points t ON t.study = b.study AND t.R_over_d = b.R_over_d
       AND t.seed = b.seed AND t.direction = b.direction AND t.rule = r.rule)
SELECT study, R_over_d, direction, rule, COUNT(*) AS seeds, COUNT(Cv_crit) AS seeds_with_point,
       )sql" +
         seed_statistics("Cv_crit", "Cv_crit") + R"sql(,
       AVG(Cv_crit_err) AS Cv_crit_err_mean
FROM points
GROUP BY study, R_over_d, direction, rule
ORDER BY study, R_over_d, CASE direction WHEN 'forward' THEN 0 ELSE 1 END, rule;
)sql";
}

// Per study, R/d and rule, over the seeds with both points: the loop width (forward minus
// backward Cv_crit of the same seed) and the size's mean critical point ((forward +
// backward) / 2), each with mean, sd, standard error, min and max.
std::string loop_widths_view() {
  return R"sql(
CREATE VIEW loop_widths AS
WITH seeds AS (
  SELECT f.study, f.R_over_d, f.seed, f.rule, f.Cv_crit - b.Cv_crit AS width,
         (f.Cv_crit + b.Cv_crit) / 2 AS Cv_crit_mean
  FROM transition_points f
  JOIN transition_points b ON b.study = f.study AND b.R_over_d = f.R_over_d
       AND b.seed = f.seed AND b.rule = f.rule AND b.direction = 'backward'
  WHERE f.direction = 'forward'),
s AS (
  SELECT *, AVG(width) OVER g AS m_width, AVG(Cv_crit_mean) OVER g AS m_Cv_crit_mean
  FROM seeds WINDOW g AS (PARTITION BY study, R_over_d, rule))
SELECT study, R_over_d, rule, COUNT(*) AS seeds, )sql" +
         seed_statistics("width", "width") + ",\n       " +
         seed_statistics("Cv_crit_mean", "Cv_crit_mean") + R"sql(
FROM s
GROUP BY study, R_over_d, rule
ORDER BY study, R_over_d, rule;
)sql";
}

// Per study, R/d, direction and Cv of the hysteresis view, over seeds: a first passage
// into the branch's state (forward: ordered, i.e. rotary or rotary-core; backward: not
// ordered) from the other one. `runs` counts the runs that started in the other state
// (their parent's phase; a fresh start is disordered), `changed` those of them that ended
// in the branch's state with a change of V the branch's way (transition); the mean time of
// the change among those with sd, standard error, min and max; how long they were watched
// (mean of measure_end_s: a run that had not changed when it ended is censored there) and
// how many have a short window. A run that started in the branch's state (a forward run
// above the jump, from a rotating parent) has nothing to pass into: its change of V is a
// relaxation, not counted, but `changed_other_way` counts it when it left that state.
std::string ordering_times_view() {
  return R"sql(
CREATE VIEW ordering_times AS
WITH branch_runs AS (
  SELECT h.study, h.R_over_d, h.direction, h.Cv, h.seed, h.measure_end_s, h.short_window,
         h.transition, h.transition_time_s,
         COALESCE(p.phase IN ('rotary', 'rotary-core'), 0) <> (h.direction <> 'backward')
           AS from_other,
         (h.phase IN ('rotary', 'rotary-core')) = (h.direction <> 'backward') AS in_branch_state,
         CASE h.direction WHEN 'backward' THEN 'disorders' ELSE 'orders' END AS branch_way
  FROM hysteresis h
  JOIN runs r ON r.run_id = h.run_id
  LEFT JOIN results p ON p.run_id = r.parent_run_id
  WHERE h.Cv IS NOT NULL),
passages AS (
  SELECT study, R_over_d, direction, Cv, seed, from_other,
         CASE WHEN from_other THEN measure_end_s END AS measure_end_s,
         CASE WHEN from_other THEN short_window END AS short_window,
         CASE WHEN from_other AND in_branch_state AND transition = branch_way
              THEN transition_time_s END AS time_s,
         NOT from_other AND NOT in_branch_state AS other_way
  FROM branch_runs),
t AS (
  SELECT *, AVG(time_s) OVER (PARTITION BY study, R_over_d, direction, Cv) AS m_time_s
  FROM passages)
SELECT study, R_over_d, direction, Cv, SUM(from_other) AS runs, COUNT(time_s) AS changed,
       SUM(other_way) AS changed_other_way, )sql" +
         seed_statistics("time_s", "time_s") + R"sql(,
       AVG(measure_end_s) AS watched_s, SUM(short_window) AS short_windows
FROM t
GROUP BY study, R_over_d, direction, Cv
ORDER BY study, R_over_d, CASE direction WHEN 'forward' THEN 0 ELSE 1 END,
         CASE direction WHEN 'backward' THEN -Cv ELSE Cv END;
)sql";
}

}  // namespace

std::vector<std::string> ensemble_views() {
  return {transition_points_view(), critical_point_ensembles_view(), loop_widths_view(),
          ordering_times_view()};
}

}  // namespace sweep::orchestrator::store_detail
