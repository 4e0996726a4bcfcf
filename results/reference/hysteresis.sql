-- The numbers the README reports for studies/hysteresis.json, from its database:
--   sqlite3 -readonly -header -column DB < results/reference/hysteresis.sql

-- Wall time: the runs' own wall times, summed (two workers share the machine), and the span
-- from the first run's start to the last one's end (a run resumed in a later session keeps
-- its last start).
SELECT COUNT(*) AS runs, SUM(status = 'done') AS done,
       ROUND(SUM(wall_s) / 60, 1) AS run_minutes,
       ROUND(MAX(julianday(finished)) * 1440 - MIN(julianday(started)) * 1440, 1) AS span_minutes
FROM runs r JOIN study_runs s ON s.run_id = r.run_id AND s.study = 'hysteresis';

-- Runs per branch: coarse (position < 10) and refinement.
SELECT R_over_d, direction, SUM(position < 10) AS coarse, SUM(position >= 10) AS refined
FROM hysteresis WHERE study = 'hysteresis' GROUP BY R_over_d, direction ORDER BY R_over_d, direction DESC;

-- Critical points with their brackets, and the loop width.
SELECT R_over_d, Cv_crit_forward AS fwd, forward_Cv_below AS fwd_below, forward_Cv_above AS fwd_above,
       Cv_crit_backward AS bwd, backward_Cv_below AS bwd_below, backward_Cv_above AS bwd_above,
       Cv_crit_mean AS mean, ROUND(Cv_crit_forward - Cv_crit_backward, 4) AS loop_width
FROM critical_points WHERE study = 'hysteresis' ORDER BY R_over_d;

-- Binder cumulant and Vavg either side of each jump (mean over the branch's runs).
SELECT h.R_over_d, h.direction, h.phase, COUNT(*) AS runs, ROUND(AVG(h.G), 3) AS G,
       ROUND(MIN(h.G), 3) AS G_min, ROUND(AVG(h.Vavg), 3) AS Vavg
FROM hysteresis h WHERE h.study = 'hysteresis'
GROUP BY h.R_over_d, h.direction, h.phase ORDER BY h.R_over_d, h.direction DESC, h.phase;

-- Radial profiles of the rotary runs: where the panic factor is lowest, and how low.
WITH rotary AS (
  SELECT h.R_over_d, h.Cv, h.run_id FROM hysteresis h
  WHERE h.study = 'hysteresis' AND h.direction = 'forward' AND h.phase = 'rotary'),
lowest AS (
  SELECT r.R_over_d, r.Cv, p.r_over_R, p.panic,
         ROW_NUMBER() OVER (PARTITION BY r.run_id ORDER BY p.panic) AS k
  FROM rotary r JOIN profiles p ON p.run_id = r.run_id WHERE p.panic IS NOT NULL)
SELECT R_over_d, COUNT(*) AS rotary_runs, ROUND(AVG(panic), 3) AS panic_min_mean,
       ROUND(MIN(r_over_R), 3) AS at_r_over_R_from, ROUND(MAX(r_over_R), 3) AS at_r_over_R_to,
       ROUND(AVG(r_over_R), 3) AS at_r_over_R_mean
FROM lowest WHERE k = 1 GROUP BY R_over_d ORDER BY R_over_d;
