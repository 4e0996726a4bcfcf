-- The numbers docs/results.md reports for the full-size grids (studies/beta-grid.json,
-- kn-grid.json, mass-grid.json: R/d 29.4, one seed, chains along Cv from disorder), from
-- their database:
--   sqlite3 -readonly -header -column DB < results/reference/grids.sql

-- Wall time of each study: the span from its first run's start to its last one's end, and
-- the runs' own wall times; coarse points are positions 0-9 of a chain, the rest refinement.
SELECT s.study, COUNT(*) AS runs, SUM(r.status = 'done') AS done,
       SUM(s.position >= 10) AS refinement_runs, SUM(r.converged = 0) AS not_steady,
       ROUND(SUM(r.wall_s) / 60, 1) AS run_minutes,
       ROUND(MAX(julianday(r.finished)) * 1440 - MIN(julianday(r.started)) * 1440, 1) AS span_minutes
FROM runs r JOIN study_runs s ON s.run_id = r.run_id
WHERE s.study IN ('beta-grid', 'kn-grid', 'mass-grid') GROUP BY s.study ORDER BY s.study;

-- Each chain's jump (the phase_boundary view: the largest step of Vavg along Cv that passes
-- the jump rule), its bracket and the Vavg on either side.
SELECT study, beta, kn, m, ROUND(Cv_crit, 3) AS Cv_crit, ROUND(Cv_below, 3) AS Cv_below,
       ROUND(Cv_above, 3) AS Cv_above, ROUND(width / 2, 3) AS half_width,
       ROUND(V_below, 3) AS V_below, ROUND(V_above, 3) AS V_above
FROM phase_boundary WHERE study IN ('beta-grid', 'kn-grid', 'mass-grid')
ORDER BY study, beta, kn, m;

-- The spread of Cv_crit across the swept axis, beside the largest bracket half-width (the
-- invariance test for kn and m; the seed spread of the same jump at R/d 29.4 is 0.25).
SELECT study, COUNT(*) AS chains, ROUND(MIN(Cv_crit), 3) AS min_Cv_crit,
       ROUND(MAX(Cv_crit), 3) AS max_Cv_crit, ROUND(MAX(Cv_crit) - MIN(Cv_crit), 3) AS spread,
       ROUND(MAX(width) / 2, 3) AS largest_half_width
FROM phase_boundary WHERE study IN ('beta-grid', 'kn-grid', 'mass-grid') GROUP BY study;

-- Runs that did not meet the steady-state rule by max_time (the runaway at low Cv and high
-- beta): where they are and how fast the agents went.
SELECT p.study, p.beta, p.kn, p.m, ROUND(p.Cv, 3) AS Cv, ROUND(p.Vavg, 3) AS Vavg,
       ROUND(p.speed, 2) AS speed, p.phase
FROM phase_map p WHERE p.study IN ('beta-grid', 'kn-grid', 'mass-grid') AND p.converged = 0
ORDER BY p.study, p.beta, p.kn, p.m, p.Cv;

-- Every point of every chain: Cv, Vavg +- err, Binder G, the speed and the phase.
SELECT study, beta, kn, m, ROUND(Cv, 3) AS Cv, ROUND(Vavg, 3) AS Vavg, ROUND(Vavg_err, 3) AS err,
       ROUND(G, 3) AS G, ROUND(speed, 3) AS speed, phase, converged
FROM phase_map WHERE study IN ('beta-grid', 'kn-grid', 'mass-grid')
ORDER BY study, beta, kn, m, Cv;
