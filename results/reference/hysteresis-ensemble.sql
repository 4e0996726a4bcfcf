-- The numbers docs/results.md reports for studies/hysteresis.json with seeds 1-4 at the
-- thesis' sizes (R/d 29.4, 37.3, 41.1, 53), from its database:
--   sqlite3 -readonly -header -column DB < results/reference/hysteresis-ensemble.sql

-- Runs per size and how long they ran (their own wall times, summed; the database's span
-- includes the time between sessions).
SELECT r.R_over_d, COUNT(*) AS runs, SUM(r.status = 'done') AS done, COUNT(DISTINCT r.seed) AS seeds,
       SUM(r.converged = 0) AS not_steady, ROUND(SUM(r.wall_s) / 3600, 2) AS run_hours
FROM runs r JOIN study_runs s ON s.run_id = r.run_id
WHERE s.study = 'hysteresis' GROUP BY r.R_over_d ORDER BY r.R_over_d;

-- Each seed's critical point per size, direction and rule (jump: the largest step of Vavg;
-- half_height: where Vavg crosses half its branch's rotary plateau), with the bracket.
SELECT R_over_d, seed, direction, rule, ROUND(Cv_crit, 3) AS Cv_crit,
       ROUND(Cv_crit_err, 3) AS err, ROUND(Cv_below, 3) AS Cv_below, ROUND(Cv_above, 3) AS Cv_above,
       ROUND(V_before, 3) AS V_before, ROUND(V_after, 3) AS V_after
FROM transition_points WHERE study = 'hysteresis'
ORDER BY R_over_d, direction DESC, rule, seed;

-- Over the seeds: mean, SD, SE, min .. max and how many seeds have the point.
SELECT R_over_d, direction, rule, seeds, seeds_with_point, ROUND(Cv_crit, 3) AS mean,
       ROUND(Cv_crit_sd, 3) AS sd, ROUND(Cv_crit_se, 3) AS se, ROUND(Cv_crit_min, 3) AS min,
       ROUND(Cv_crit_max, 3) AS max
FROM critical_point_ensembles WHERE study = 'hysteresis'
ORDER BY R_over_d, direction DESC, rule;

-- The loop's width (forward minus backward) per seed, over the seeds.
SELECT R_over_d, rule, seeds, ROUND(width, 3) AS width, ROUND(width_se, 3) AS width_se,
       ROUND(width_min, 3) AS width_min, ROUND(width_max, 3) AS width_max
FROM loop_widths WHERE study = 'hysteresis' ORDER BY R_over_d, rule;

-- Time to order (forward) and to disorder (backward): of the runs that started in the other
-- state (forward: from a disordered parent or a fresh start), how many changed, and among
-- those the first time the running Vavg crossed half way to its final value, over the seeds;
-- with how long they were watched (the others are censored there) and how many windows were
-- short for their autocorrelation.
SELECT R_over_d, direction, ROUND(Cv, 3) AS Cv, runs, changed, ROUND(time_s, 1) AS time_s,
       ROUND(time_s_se, 1) AS time_s_se, ROUND(time_s_min, 1) AS min_s, ROUND(time_s_max, 1) AS max_s,
       ROUND(watched_s) AS watched_s, short_windows
FROM ordering_times WHERE study = 'hysteresis' AND changed > 0
ORDER BY R_over_d, direction DESC, Cv;
