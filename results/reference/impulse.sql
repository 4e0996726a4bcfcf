-- The numbers docs/results.md reports for the full-size impulse study (studies/impulse.json,
-- R/d 45.1 at Cv 3.7), from its database:
--   sqlite3 -readonly -header -column DB < results/reference/impulse.sql

-- Wall time: the span from the first run's start to the last one's end, and the runs' own.
SELECT COUNT(*) AS runs, SUM(r.status = 'done') AS done, SUM(r.start = 'impulse') AS probes,
       ROUND(SUM(r.wall_s) / 60, 1) AS run_minutes,
       ROUND(MAX(julianday(r.finished)) * 1440 - MIN(julianday(r.started)) * 1440, 1) AS span_minutes
FROM runs r JOIN study_runs s ON s.run_id = r.run_id WHERE s.study = 'impulse';

-- The bases: the forward one disordered, the backward one (prepared at Cv 12) rotating.
SELECT r.run_id, r.direction, r.Cv, ROUND(r.steady_time_s) AS steady_s, ROUND(x.Vavg, 3) AS Vavg,
       ROUND(x.Vavg_err, 3) AS Vavg_err, ROUND(x.G, 3) AS G, x.phase
FROM runs r JOIN results x ON x.run_id = r.run_id JOIN study_runs s ON s.run_id = r.run_id
WHERE s.study = 'impulse' AND r.start != 'impulse' ORDER BY r.direction, r.Cv;

-- Their V over the measurement window, 10 s centred means (the study's own check): the
-- forward base's largest, the backward base's smallest, against ordered_V = 0.2.
WITH w AS (
  SELECT r.direction, a.t_s, AVG(b.V) AS V10
  FROM runs r JOIN study_runs s ON s.run_id = r.run_id
  JOIN samples a ON a.run_id = r.run_id JOIN samples b ON b.run_id = r.run_id
  WHERE s.study = 'impulse' AND r.start != 'impulse' AND r.Cv = 3.7
    AND a.t_s > r.steady_time_s + 5 AND a.t_s < r.sim_time_s - 5
    AND b.t_s > r.steady_time_s AND ABS(b.t_s - a.t_s) <= 5
  GROUP BY r.direction, a.t_s)
SELECT direction, ROUND(MIN(V10), 3) AS min_V10, ROUND(MAX(V10), 3) AS max_V10 FROM w GROUP BY direction;

-- The critical fraction per direction, mode and u: the bracket [f_low, f_high] and its middle.
SELECT direction, mode, r0_over_R, x0_over_R, u, f_low, f_high, ROUND(f_crit, 4) AS f_crit,
       ROUND((f_high - f_low) / 2, 4) AS half_width, probes
FROM impulse_thresholds WHERE study = 'impulse' ORDER BY direction DESC, mode, u;

-- Every probe: its fraction, the V it ended with (last 50 s) and whether the state changed.
SELECT direction, mode, u, fraction, ROUND(Vavg, 3) AS Vavg, transitioned
FROM probes WHERE study = 'impulse' ORDER BY direction DESC, mode, u, fraction;
