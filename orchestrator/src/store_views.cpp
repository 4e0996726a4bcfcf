// The views over the tables: drum regimes, dam Froude numbers, hysteresis loops, their
// critical points, phase maps and impulse thresholds. They hold no data, so every
// read-write open drops and creates them: a database always has today's definitions.

#include "store_impl.hpp"

namespace sweep::orchestrator::store_detail {
namespace {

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
       res.dead_zone_length, res.grains, r.run_id
FROM study_runs sr
JOIN runs r ON r.run_id = sr.run_id
JOIN slurry_runs s ON s.run_id = r.run_id AND s.scenario = 'incline_dam'
JOIN slurry_results res ON res.run_id = r.run_id
ORDER BY sr.study, r.Cv, s.H_over_h, r.seed;

CREATE VIEW hysteresis AS
SELECT sr.study, r.R_over_d, r.seed, sr.direction, sr.position, r.Cv,
       res.Vavg, res.Vavg_err, res.G, res.speed, res.rotation_sense, res.phase,
       r.converged, r.run_id
FROM study_runs sr
JOIN studies s ON s.name = sr.study AND s.kind = 'hysteresis'
JOIN runs r ON r.run_id = sr.run_id
JOIN results res ON res.run_id = r.run_id
ORDER BY sr.study, r.R_over_d, r.seed,
         CASE sr.direction WHEN 'forward' THEN 0 ELSE 1 END, sr.position;

CREATE VIEW critical_points AS
WITH h AS (
  SELECT study, R_over_d, seed, direction, Cv, phase IN ('rotary', 'rotary-core') AS ordered
  FROM hysteresis),
sizes AS (SELECT DISTINCT study, R_over_d, seed FROM h),
fwd AS (
  SELECT z.study, z.R_over_d, z.seed,
         (SELECT MIN(Cv) FROM h WHERE h.study = z.study AND h.R_over_d = z.R_over_d
            AND h.seed = z.seed AND h.direction = 'forward' AND h.ordered) AS above
  FROM sizes z),
fwd2 AS (
  SELECT f.*,
         (SELECT MAX(Cv) FROM h WHERE h.study = f.study AND h.R_over_d = f.R_over_d
            AND h.seed = f.seed AND h.direction = 'forward' AND h.Cv < f.above) AS below
  FROM fwd f),
bwd AS (
  SELECT z.study, z.R_over_d, z.seed,
         (SELECT MAX(Cv) FROM h WHERE h.study = z.study AND h.R_over_d = z.R_over_d
            AND h.seed = z.seed AND h.direction = 'backward' AND NOT h.ordered) AS below
  FROM sizes z),
bwd2 AS (
  SELECT b.*,
         (SELECT MIN(Cv) FROM h WHERE h.study = b.study AND h.R_over_d = b.R_over_d
            AND h.seed = b.seed AND h.direction = 'backward' AND h.Cv > b.below) AS above
  FROM bwd b),
both AS (
  SELECT f.study, f.R_over_d, f.seed,
         (f.below + f.above) / 2 AS Cv_crit_forward,
         (b.below + b.above) / 2 AS Cv_crit_backward,
         f.below AS forward_last_disordered, f.above AS forward_first_ordered,
         b.above AS backward_last_ordered, b.below AS backward_first_disordered
  FROM fwd2 f JOIN bwd2 b USING (study, R_over_d, seed))
SELECT study, R_over_d, seed, Cv_crit_forward, Cv_crit_backward,
       (Cv_crit_forward + Cv_crit_backward) / 2 AS Cv_crit_mean,
       forward_last_disordered, forward_first_ordered,
       backward_last_ordered, backward_first_disordered
FROM both
ORDER BY study, R_over_d, seed;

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

}  // namespace

void create_views(SqliteConnection& db) {
  for (const char* view : {"drum_regimes", "dam_froude", "hysteresis", "critical_points",
                           "phase_map", "impulse_thresholds"})
    db.execute(std::string("DROP VIEW IF EXISTS ") + view);
  db.execute(kViews);
}

}  // namespace sweep::orchestrator::store_detail
