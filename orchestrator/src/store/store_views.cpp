// The views over the tables: drum regimes, dam Froude numbers, hysteresis loops, their
// critical points (the one definition of them: figures read this view), phase maps and impulse
// thresholds. They hold no data, so every read-write open drops and creates them: a database always
// has today's definitions.

#include "store_views.hpp"

#include <sstream>

#include "store_ensemble_views.hpp"
#include "store_impl.hpp"
#include "sweep/orchestrator/studies/critical_point_rule.hpp"

namespace sweep::orchestrator::store_detail {
namespace {

// critical_point_rule.hpp's test on the pair (V_<a>, err_<a>) -> (V_<b>, err_<b>), as SQL.
std::string jump_rule_sql(const std::string& a, const std::string& b) {
  const std::string jump = "(V_" + b + " - V_" + a + ")";
  std::ostringstream rule;
  rule.precision(17);
  rule << "ABS" << jump << " >= " << kCriticalMinJump << " AND " << jump << " * " << jump
       << " >= " << kCriticalMinSignificance * kCriticalMinSignificance << " * (err_" << a
       << " * err_" << a << " + err_" << b << " * err_" << b << ")";
  return rule.str();
}

// The critical points of each branch of the `hysteresis` view (critical_point_rule.hpp):
// runs paired with their predecessor in the order the branch visits Cv (up forward, down
// backward), the pair with the largest |dVavg| kept if it passes the rule. Per R/d and seed:
// the forward and backward points, their mean, each bracket (Cv below and above, width)
// and the pair's Vavg and standard errors in visit order.
std::string critical_points_view() {
  const std::string rule = jump_rule_sql("before", "after");
  std::string columns;
  for (const char* direction : {"forward", "backward"}) {
    const std::string d = direction, p = d.substr(0, 1) + ".";
    columns += ",\n       " + p + "Cv_below AS " + d + "_Cv_below, " + p + "Cv_above AS " + d +
               "_Cv_above, " + p + "Cv_above - " + p + "Cv_below AS " + d + "_width,\n       " + p +
               "V_before AS " + d + "_V_before, " + p + "V_after AS " + d + "_V_after, " + p +
               "err_before AS " + d + "_err_before, " + p + "err_after AS " + d + "_err_after";
  }
  return R"sql(
CREATE VIEW critical_points AS
WITH h AS (
  SELECT study, R_over_d, seed, direction, Cv, Vavg, COALESCE(Vavg_err, 0) AS err
  FROM hysteresis
  WHERE Cv IS NOT NULL AND Vavg IS NOT NULL),
pairs AS (
  SELECT study, R_over_d, seed, direction,
         LAG(Cv) OVER visit AS Cv_before, Cv AS Cv_after,
         LAG(Vavg) OVER visit AS V_before, Vavg AS V_after,
         LAG(err) OVER visit AS err_before, err AS err_after,
         ROW_NUMBER() OVER visit AS step
  FROM h
  WINDOW visit AS (PARTITION BY study, R_over_d, seed, direction
                   ORDER BY CASE direction WHEN 'backward' THEN -Cv ELSE Cv END)),
ranked AS (
  SELECT *, ROW_NUMBER() OVER (PARTITION BY study, R_over_d, seed, direction
                               ORDER BY ABS(V_after - V_before) DESC, step) AS rank
  FROM pairs
  WHERE Cv_before IS NOT NULL),
point AS (
  SELECT study, R_over_d, seed, direction, (Cv_before + Cv_after) / 2 AS Cv_crit,
         MIN(Cv_before, Cv_after) AS Cv_below, MAX(Cv_before, Cv_after) AS Cv_above,
         V_before, V_after, err_before, err_after
  FROM ranked
  WHERE rank = 1 AND )sql" +
         rule + R"sql(),
sizes AS (SELECT DISTINCT study, R_over_d, seed FROM h)
SELECT z.study, z.R_over_d, z.seed, f.Cv_crit AS Cv_crit_forward, b.Cv_crit AS Cv_crit_backward,
       (f.Cv_crit + b.Cv_crit) / 2 AS Cv_crit_mean)sql" +
         columns + R"sql(
  , 'jump' AS rule
FROM sizes z
LEFT JOIN point f ON f.study = z.study AND f.R_over_d = z.R_over_d AND f.seed = z.seed
                 AND f.direction = 'forward'
LEFT JOIN point b ON b.study = z.study AND b.R_over_d = z.R_over_d AND b.seed = z.seed
                 AND b.direction = 'backward'
ORDER BY z.study, z.R_over_d, z.seed;
)sql";
}

// Per grid study and point of the other axes (R/d, m, kn, beta, seed): where along Cv the
// state changes, by the same rule as critical_points (Cv ascending; a chain in either
// direction visits the same neighbouring pairs).
std::string phase_boundary_view() {
  const std::string rule = jump_rule_sql("below", "above");
  return R"sql(
CREATE VIEW phase_boundary AS
WITH g AS (
  SELECT study, R_over_d, m, kn, beta, seed, Cv, Vavg, COALESCE(Vavg_err, 0) AS err
  FROM phase_map
  WHERE Cv IS NOT NULL AND Vavg IS NOT NULL),
pairs AS (
  SELECT study, R_over_d, m, kn, beta, seed,
         LAG(Cv) OVER along AS Cv_below, Cv AS Cv_above,
         LAG(Vavg) OVER along AS V_below, Vavg AS V_above,
         LAG(err) OVER along AS err_below, err AS err_above,
         ROW_NUMBER() OVER along AS step
  FROM g
  WINDOW along AS (PARTITION BY study, R_over_d, m, kn, beta, seed ORDER BY Cv)),
ranked AS (
  SELECT *, ROW_NUMBER() OVER (PARTITION BY study, R_over_d, m, kn, beta, seed
                               ORDER BY ABS(V_above - V_below) DESC, step) AS rank
  FROM pairs
  WHERE Cv_below IS NOT NULL)
SELECT study, R_over_d, m, kn, beta, seed, (Cv_below + Cv_above) / 2 AS Cv_crit,
       Cv_below, Cv_above, Cv_above - Cv_below AS width, V_below, V_above, err_below, err_above
FROM ranked
WHERE rank = 1 AND )sql" +
         rule + R"sql(
ORDER BY study, R_over_d, m, kn, beta, seed;
)sql";
}

constexpr const char* kViews = R"sql(
CREATE VIEW drum_regimes AS
SELECT sr.study, r.Cv, s.Fr, s.rpm, s.omega, s.D, s.fill, r.d, r.seed, res.regime,
       res.wall_follow, res.airborne, res.coverage, res.bed_angle, res.surface_speed,
       res.V_s, res.fluidized_depth, res.grains, r.run_id
FROM study_runs sr
JOIN runs r ON r.run_id = sr.run_id
JOIN slurry_runs s ON s.run_id = r.run_id AND s.scenario = 'drum'
JOIN slurry_results res ON res.run_id = r.run_id
ORDER BY sr.study, s.D, s.fill, r.Cv, s.Fr, r.seed;

CREATE VIEW dam_froude AS
SELECT sr.study, r.Cv, s.H_over_h, s.angle_deg, s.flow_height, s.dam_height, r.seed,
       res.froude AS Fr, res.incoming_height, res.incoming_speed, res.dead_zone,
       res.dead_zone_length, res.grains, r.run_id,
       COALESCE(json_extract(s.scenario_json, '$.feed_length'), 0) AS feed_length
FROM study_runs sr
JOIN runs r ON r.run_id = sr.run_id
JOIN slurry_runs s ON s.run_id = r.run_id AND s.scenario = 'incline_dam'
JOIN slurry_results res ON res.run_id = r.run_id
ORDER BY sr.study, r.Cv, s.H_over_h, r.seed;

CREATE VIEW hysteresis AS
SELECT sr.study, r.R_over_d, r.seed, sr.direction, sr.position, r.Cv,
       res.Vavg, res.Vavg_err, res.G, res.speed, res.rotation_sense, res.phase,
       r.converged, r.run_id, res.G_err, res.Vavg_err_tau, res.tau_V_s, res.window_over_tau,
       res.short_window, res.transition, res.transition_time_s, res.measure_end_s
FROM study_runs sr
JOIN studies s ON s.name = sr.study AND s.kind = 'hysteresis'
JOIN runs r ON r.run_id = sr.run_id
JOIN results res ON res.run_id = r.run_id
ORDER BY sr.study, r.R_over_d, r.seed,
         CASE sr.direction WHEN 'forward' THEN 0 ELSE 1 END,
         CASE sr.direction WHEN 'backward' THEN -r.Cv ELSE r.Cv END;

CREATE VIEW phase_map AS
SELECT sr.study, r.Cv, r.beta, r.kn, r.m, r.R_over_d, r.seed,
       res.Vavg, res.Vavg_err, res.G, res.speed, res.rotation_sense, res.phase,
       r.converged, r.run_id
FROM study_runs sr
JOIN studies s ON s.name = sr.study AND s.kind = 'grid'
JOIN runs r ON r.run_id = sr.run_id
JOIN results res ON res.run_id = r.run_id
ORDER BY sr.study, r.R_over_d, r.m, r.kn, r.beta, r.Cv, r.seed;

CREATE VIEW impulse_thresholds AS
WITH p AS (
  SELECT p.study, p.search, p.direction, p.mode, p.r0_over_R, p.x0_over_R, p.y0_over_R,
         p.u, r.seed, p.fraction, p.transitioned
  FROM probes p
  JOIN study_runs sr ON sr.study = p.study AND sr.run_id = p.run_id
  JOIN runs r ON r.run_id = p.run_id
  WHERE p.transitioned IS NOT NULL),
s AS (
  SELECT study, search, direction, mode, r0_over_R, x0_over_R, y0_over_R, u, seed,
         COUNT(*) AS probes,
         MIN(CASE WHEN transitioned THEN fraction END) AS f_high
  FROM p GROUP BY study, search),
b AS (
  SELECT s.*,
         (SELECT MAX(fraction) FROM p WHERE p.study = s.study AND p.search = s.search
            AND NOT p.transitioned AND (s.f_high IS NULL OR p.fraction < s.f_high)) AS f_low
  FROM s)
SELECT study, direction, mode, r0_over_R, x0_over_R, y0_over_R, u, seed,
       f_low, f_high, (f_low + f_high) / 2 AS f_crit, probes, search
FROM b
ORDER BY study, direction, mode, u, seed;
)sql";

// ---- Slurry: a drum's depth-profile summary over seeds --------------------------------
// One row per study and drum (all its parameters but the seed): how many seeds, the mean
// and spread (sample standard deviation, NULL for one seed) of delta, V_s, wall_follow and
// the bed angle, the mean of the runs' own errors of delta, how many runs were steady, and
// the regimes seen; beside delta, the thesis' for Liao's drum (D = 0.2 m at 2.3 rpm: 27 mm).
constexpr const char* kSlurrySummaryViews = R"sql(
CREATE VIEW drum_depth_summary AS
WITH m AS (
  SELECT sr.study, r.Cv, s.Fr, s.rpm, s.D, s.fill, s.wall_spacing,
         json_extract(r.config_json, '$.model.friction') AS friction,
         json_extract(r.config_json, '$.model.restitution') AS restitution,
         r.seed, res.regime, res.wall_follow, res.bed_angle, dm.V_s, dm.fluidized_depth,
         dm.fluidized_depth_err, dm.converged, dm.turns_measured
  FROM study_runs sr
  JOIN runs r ON r.run_id = sr.run_id
  JOIN slurry_runs s ON s.run_id = r.run_id AND s.scenario = 'drum'
  JOIN slurry_results res ON res.run_id = r.run_id
  JOIN drum_measures dm ON dm.run_id = r.run_id)
SELECT study, Cv, Fr, rpm, D, fill, wall_spacing, friction, restitution,
       COUNT(*) AS seeds,
       AVG(fluidized_depth) AS delta,
       CASE WHEN COUNT(*) > 1 THEN SQRT(MAX(0, (SUM(fluidized_depth * fluidized_depth)
         - SUM(fluidized_depth) * SUM(fluidized_depth) / COUNT(*)) / (COUNT(*) - 1))) END
         AS delta_spread,
       AVG(fluidized_depth_err) AS delta_err_mean,
       CASE WHEN ABS(D - 0.2) < 1e-9 AND ABS(rpm - 2.3) < 1e-9 THEN 0.027 END AS delta_thesis,
       AVG(V_s) AS V_s,
       CASE WHEN COUNT(*) > 1 THEN SQRT(MAX(0, (SUM(V_s * V_s) - SUM(V_s) * SUM(V_s) / COUNT(*))
         / (COUNT(*) - 1))) END AS V_s_spread,
       AVG(wall_follow) AS wall_follow,
       CASE WHEN COUNT(*) > 1 THEN SQRT(MAX(0, (SUM(wall_follow * wall_follow)
         - SUM(wall_follow) * SUM(wall_follow) / COUNT(*)) / (COUNT(*) - 1))) END
         AS wall_follow_spread,
       AVG(bed_angle) AS bed_angle,
       SUM(converged) AS steady_runs,
       MIN(turns_measured) AS turns_measured,
       GROUP_CONCAT(DISTINCT regime) AS regimes
FROM m
GROUP BY study, Cv, Fr, rpm, D, fill, wall_spacing, friction, restitution
ORDER BY study, D, fill, wall_spacing, friction, Cv, Fr;
)sql";

}  // namespace

void create_views(SqliteConnection& db) {
  for (const char* view :
       {"drum_regimes", "dam_froude", "hysteresis", "critical_points", "phase_map",
        "phase_boundary", "impulse_thresholds", "transition_points", "critical_point_ensembles",
        "loop_widths", "ordering_times", "drum_depth_summary"})
    db.execute(std::string("DROP VIEW IF EXISTS ") + view);
  db.execute(kViews);
  db.execute(kSlurrySummaryViews);
  db.execute(critical_points_view());
  db.execute(phase_boundary_view());
  for (const std::string& view : ensemble_views()) db.execute(view);
}

}  // namespace sweep::orchestrator::store_detail
