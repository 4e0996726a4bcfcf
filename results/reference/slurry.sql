-- The numbers docs/results.md reports for the full-size slurry studies (drum-liao,
-- drum-regimes, dam), from their database:
--   sqlite3 -readonly -header -column DB < results/reference/slurry.sql

-- Wall time per study: the span from the first run's start to the last one's end.
SELECT s.study, COUNT(*) AS runs, SUM(r.status = 'done') AS done,
       ROUND(SUM(r.wall_s) / 60, 1) AS run_minutes,
       ROUND(MAX(julianday(r.finished)) * 1440 - MIN(julianday(r.started)) * 1440, 1) AS span_minutes
FROM runs r JOIN study_runs s ON s.run_id = r.run_id
WHERE s.study IN ('drum-liao', 'drum-regimes', 'dam', 'drum-delta-cv', 'drum-delta-walls', 'drum-delta-friction')
GROUP BY s.study;

-- Liao's drum per seed: regime, wall follow, bed angle, V_s and delta with their block errors.
SELECT d.seed, d.regime, ROUND(d.wall_follow, 3) AS wall_follow,
       ROUND(d.bed_angle * 180 / 3.141592653589793, 1) AS bed_angle_deg,
       ROUND(m.V_s * 1000) AS V_s_mm_s, ROUND(m.V_s_err * 1000) AS V_s_err,
       ROUND(m.fluidized_depth * 1000, 1) AS delta_mm, ROUND(m.fluidized_depth_err * 1000, 1) AS delta_err,
       m.steady_time_s, ROUND(m.turns_measured, 3) AS turns
FROM drum_regimes d JOIN drum_measures m ON m.run_id = d.run_id
WHERE d.study = 'drum-liao' ORDER BY d.seed;

-- Its mean and spread over seeds, beside the thesis' 27 mm.
SELECT study, seeds, ROUND(delta * 1000, 1) AS delta_mm, ROUND(delta_spread * 1000, 1) AS spread_mm,
       delta_thesis, ROUND(wall_follow, 3) AS wall_follow, ROUND(wall_follow_spread, 3) AS wall_follow_spread,
       regimes
FROM drum_depth_summary WHERE study = 'drum-liao';

-- The regime map: each point's seeds' labels and mean measures.
SELECT Cv, Fr, GROUP_CONCAT(regime, '/') AS regimes, ROUND(AVG(wall_follow), 3) AS wall_follow,
       ROUND(AVG(airborne), 3) AS airborne, ROUND(AVG(coverage), 2) AS coverage,
       ROUND(AVG(bed_angle) * 180 / 3.141592653589793, 1) AS bed_angle_deg,
       ROUND(AVG(fluidized_depth) * 1000, 1) AS delta_mm
FROM drum_regimes WHERE study = 'drum-regimes' GROUP BY Cv, Fr ORDER BY Cv, Fr;

-- The incline: incoming Fr at the gauge against H/h and Cv, the stream there, dead zones.
SELECT Cv, H_over_h, ROUND(Fr, 2) AS Fr, ROUND(incoming_height * 1000, 1) AS h_in_mm,
       ROUND(incoming_speed, 2) AS u_m_s, dead_zone, ROUND(dead_zone_length * 1000) AS dead_zone_mm, grains
FROM dam_froude WHERE study = 'dam' ORDER BY Cv, H_over_h;
SELECT Cv, ROUND(AVG(Fr), 2) AS Fr_mean, ROUND(MIN(Fr), 2) AS Fr_min, ROUND(MAX(Fr), 2) AS Fr_max
FROM dam_froude WHERE study = 'dam' GROUP BY Cv ORDER BY Cv;

-- What carries a wet bed: delta and wall follow over (Cv, wall spacing) and over (Cv, mu).
SELECT study, Cv, wall_spacing, COALESCE(friction, 0) AS mu, seeds, ROUND(delta * 1000, 1) AS delta_mm,
       ROUND(delta_spread * 1000, 1) AS spread_mm, ROUND(wall_follow, 3) AS wall_follow,
       ROUND(wall_follow_spread, 3) AS wall_follow_spread, regimes
FROM drum_depth_summary WHERE study IN ('drum-delta-cv', 'drum-delta-walls', 'drum-delta-friction')
ORDER BY study, Cv, wall_spacing, mu;
