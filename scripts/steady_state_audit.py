#!/usr/bin/env python3
"""When could each run have been declared steady, from its stored samples?

Re-applies the engine's steady-state rule (engine/src/run_protocol.cpp, docs/model.md
"Steady state and measurement window") to the samples a sweep database keeps for every
finished crowd run, exactly as the engine applies it:

- after every sample, once t + half a sample interval >= min_time (t: the sample's time);
- on the last 2 x per_window samples, per_window = lround(window / sample time), the
  sample time being steps_per_sample x dt with steps_per_sample = max(1, lround(
  sample_interval / dt));
- for V, then the mean speed: the two windows' means differ by no more than
  max(abs_tol, z hypot(e1, e2)), e1 and e2 the standard errors of 4 block means of
  len // 4 samples each (the means over all samples of the window).

Sums run in the engine's order, in doubles, so the script's first passing sample is the
engine's (checked: a run where they differ is reported, and --check exits 1). Per run it
reports the first sample at which the rule could be tested, the first at which it
passes, the sample at which the run declared steady, and the steps spent between the
last two (the waste of the rule's evaluation), and what the waiting cost: the steps
between the first chance and the declaration, during which the test failed.

Usage: steady_state_audit.py DATABASE [--study NAME] [--runs] [--check]
Standard library only (sqlite3, json, math): numpy's pairwise sums would differ from the
engine's in the last bits, and the test compares against a threshold.
"""

import argparse
import json
import math
import sqlite3
import sys


def lround(x):
    """C's lround: halves away from zero (Python's round() rounds them to even)."""
    return math.floor(x + 0.5) if x >= 0 else -math.floor(-x + 0.5)


def block_mean(xs, blocks=4):
    """engine::block_mean: the mean of all samples, the error from `blocks` block means."""
    total = 0.0
    for x in xs:
        total += x
    mean = total / len(xs)
    per_block = len(xs) // blocks
    if blocks < 2 or per_block == 0:
        return mean, 0.0
    means = []
    for b in range(blocks):
        m = 0.0
        for k in range(per_block):
            m += xs[b * per_block + k]
        means.append(m / per_block)
    grand = 0.0
    for m in means:
        grand += m
    grand /= blocks
    var = 0.0
    for m in means:
        var += (m - grand) * (m - grand)
    var /= blocks - 1
    return mean, math.sqrt(var / blocks)


def test_fails_on(columns, per_window, rule):
    """engine::steady_state_met on the series so far: None if it passes, else the field
    that failed ('V' is tested before 'speed'), or 'short' with too few samples."""
    n = len(columns[0][1])
    if per_window < 4 or n < 2 * per_window:
        return "short"
    for name, column in columns:
        a = column[n - 2 * per_window : n - per_window]
        b = column[n - per_window : n]
        ma, ea = block_mean(a)
        mb, eb = block_mean(b)
        allowed = max(rule["abs_tol"], rule["z"] * math.hypot(ea, eb))
        if abs(ma - mb) > allowed:
            return name
    return None


def audit_run(db, run_id, config, steady_time, measure_start, steps):
    model, run = config["model"], config["run"]
    rule = run["steady_state"]
    dt = model["dt"]
    steps_per_sample = max(1, lround(run["sample_interval"] / dt))
    sample_time = steps_per_sample * dt
    per_window = lround(rule["window"] / sample_time)
    rows = db.execute(
        "SELECT t_s, V, speed FROM samples WHERE run_id = ? ORDER BY sample", (run_id,)
    ).fetchall()
    V, speed = [], []
    columns = (("V", V), ("speed", speed))
    out = {"first_chance": None, "first_met": None, "fails_V": 0, "fails_speed": 0}
    # The engine's equilibration ends at the first sample at or after measure_start.
    declared = next((k for k, row in enumerate(rows) if row[0] >= measure_start), None)
    for k, (t, v, s) in enumerate(rows):
        V.append(v)
        speed.append(s)
        if t + 0.5 * sample_time < rule["min_time"]:
            continue
        failed = test_fails_on(columns, per_window, rule)
        if failed == "short":
            continue
        if out["first_chance"] is None:
            out["first_chance"] = k
        if failed is None:
            out["first_met"] = k
            break
        out["fails_" + failed] += 1
        if t + 0.5 * sample_time >= rule["max_time"]:
            break
    out.update(
        samples=len(rows),
        declared=declared,
        converged=steady_time is not None and steady_time >= 0,
        steps_per_sample=steps_per_sample,
        steps=steps,
        N=model["N"],
    )
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("database")
    parser.add_argument("--study", help="only this study's runs")
    parser.add_argument("--runs", action="store_true", help="one line per run")
    parser.add_argument(
        "--check", action="store_true", help="exit 1 unless every run agrees with the engine"
    )
    args = parser.parse_args()
    db = sqlite3.connect("file:" + args.database + "?mode=ro", uri=True)
    sql = (
        "SELECT r.run_id, r.config_json, r.R_over_d, r.Cv, r.direction, r.seed, r.steps,"
        " res.steady_time_s, res.measure_start_s FROM runs r JOIN results res USING (run_id)"
        " WHERE r.status = 'done'"
    )
    params = ()
    if args.study:
        sql += " AND r.run_id IN (SELECT run_id FROM study_runs WHERE study = ?)"
        params = (args.study,)
    totals = {}
    disagree = []
    if args.runs:
        print("run_id           R/d   Cv     dir       seed  chance  met  declared  wasted"
              "  wasted/steps  fails(V,speed)")
    for run_id, config_json, rod, cv, direction, seed, steps, steady, start in db.execute(
        sql + " ORDER BY r.R_over_d, r.seed, r.created", params
    ).fetchall():
        config = json.loads(config_json)
        run = config.get("run", {})
        if "scenario" in config or not isinstance(run.get("steady_state"), dict):
            continue  # slurries and fixed equilibration: no crowd rule to audit
        a = audit_run(db, run_id, config, steady, start, steps)
        if a["declared"] is None:
            continue  # samples not stored
        expected = a["declared"] if a["converged"] else None
        if a["first_met"] != expected:
            disagree.append(run_id)
        sps = a["steps_per_sample"]
        wasted = (a["declared"] - a["first_met"]) if a["first_met"] is not None else 0
        waited = a["declared"] - a["first_chance"] if a["first_chance"] is not None else 0
        t = totals.setdefault(
            rod,
            dict(runs=0, steps=0, agent_steps=0, eq_steps=0, waited=0, wasted=0, fails_V=0,
                 fails_speed=0, at_first=0, converged=0),
        )
        t["runs"] += 1
        t["converged"] += a["converged"]
        t["at_first"] += a["converged"] and waited == 0
        t["steps"] += a["steps"]
        t["agent_steps"] += a["steps"] * a["N"]
        t["eq_steps"] += (a["declared"] + 1) * sps
        t["waited"] += waited * sps
        t["wasted"] += wasted * sps
        t["fails_V"] += a["fails_V"]
        t["fails_speed"] += a["fails_speed"]
        if args.runs:
            print(f"{run_id}  {rod:<5g} {cv:<6g} {direction or '-':<9} {seed or 0:<5} "
                  f"{a['first_chance']!s:>6} {a['first_met']!s:>4} {a['declared']:>9} "
                  f"{wasted:>7}  {wasted * sps / max(a['steps'], 1):>11.2%}  "
                  f"{a['fails_V']},{a['fails_speed']}")
    print("R/d    runs  steady  at-first-chance  steps      equilibration  "
          "waiting(test failing)  wasted(test passed, not declared)")
    for rod, t in sorted(totals.items()):
        steps = max(t["steps"], 1)
        print(f"{rod:<6g} {t['runs']:<5} {t['converged']:<7} {t['at_first']:<16} "
              f"{t['steps']:<10.4g} {t['eq_steps'] / steps:>6.1%}         "
              f"{t['waited'] / steps:>6.1%} ({t['fails_V']} tests failed on V, "
              f"{t['fails_speed']} on speed)  {t['wasted']} steps ({t['wasted'] / steps:.2%})")
    if disagree:
        print(f"{len(disagree)} runs where the script's first pass is not the engine's: "
              + ", ".join(disagree[:10]))
    else:
        print("every run's first pass of the script's rule is the sample where it declared steady")
    return 1 if args.check and disagree else 0


if __name__ == "__main__":
    sys.exit(main())
