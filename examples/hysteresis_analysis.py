#!/usr/bin/env python3
"""A hysteresis loop with error bars over seeds, and g(r) of a final state, from a sweep
database with the sweep_results package.

    build/sweep run studies/quick-hysteresis.json --set 'seeds=[1, 2, 3]'
    python3 examples/hysteresis_analysis.py --study quick-hysteresis --out loop/

writes into OUT: hysteresis_seeds.csv (per R/d, direction and Cv: the mean of Vavg over the
seeds, its standard error and the number of seeds), g_r.csv (r [m], r/d, g) of one run's
final state, and with matplotlib (apt-get install python3-matplotlib) hysteresis_seeds.FMT
and g_r.FMT. The package is found installed, or beside this script in ../python.
"""

import argparse
import csv
import os
import sys

try:
    import sweep_results as sr
except ImportError:
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
    import sweep_results as sr


def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(header)
        out.writerows(rows)


def pick_run(db, study):
    """The done run of the study with a final state and the largest Vavg (the most ordered)."""
    row = db.connection.execute(
        "SELECT h.run_id FROM hysteresis h JOIN final_states f USING (run_id) "
        "WHERE h.study = ? ORDER BY h.Vavg DESC, h.run_id LIMIT 1", (study,)).fetchone()
    if row is None:
        sys.exit(f"error: study {study!r} has no run with a final state in {db.path}")
    return row[0]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--db", default=None, help="database (default: $SWEEP_DB, else "
                        "results/sweep.db)")
    parser.add_argument("--study", required=True, help="a hysteresis study in the database")
    parser.add_argument("--out", required=True, help="folder for the data and figures")
    parser.add_argument("--run", default=None, help="run id (or its start) for g(r); default: "
                        "the study's most ordered run")
    parser.add_argument("--bins", type=int, default=40, help="bins of g(r)")
    parser.add_argument("--format", choices=("png", "svg", "pdf"), default="png")
    args = parser.parse_args()

    db = sr.open(args.db)
    os.makedirs(args.out, exist_ok=True)
    loop = db.table("hysteresis", "study = ?", (args.study,))
    if len(loop) == 0:
        sys.exit(f"error: no runs of study {args.study!r} in the hysteresis view of {db.path}")
    stats = sr.seed_statistics(loop, ["R_over_d", "direction", "Cv"], "Vavg")
    units = db.units("hysteresis")
    write_csv(os.path.join(args.out, "hysteresis_seeds.csv"),
              ["R_over_d", "direction", "Cv", "Vavg_mean", "Vavg_se", "seeds"],
              zip(stats["R_over_d"], stats["direction"], (repr(float(c)) for c in stats["Cv"]),
                  (repr(float(m)) for m in stats["mean"]), (repr(float(s)) for s in stats["se"]),
                  stats["n"]))

    run = db.resolve_run_id(args.run) if args.run else pick_run(db, args.study)
    state = db.final_state(run)
    d = db.run_parameter(run, "d")
    r, g = sr.radial_distribution(state, bins=args.bins)
    write_csv(os.path.join(args.out, "g_r.csv"), ["r_m", "r_over_d", "g"],
              ((repr(float(x)), repr(float(x / d)), repr(float(y))) for x, y in zip(r, g)))

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (apt-get install python3-matplotlib): wrote the "
              f"data only, into {args.out}")
        return 0

    fig, ax = plt.subplots(figsize=(6, 4.5))
    for rd in sorted(set(stats["R_over_d"])):
        for direction, style in (("forward", "-"), ("backward", "--")):
            pick = [k for k in range(len(stats["Cv"]))
                    if stats["R_over_d"][k] == rd and stats["direction"][k] == direction]
            if not pick:
                continue
            ax.errorbar([stats["Cv"][k] for k in pick], [stats["mean"][k] for k in pick],
                        yerr=[stats["se"][k] for k in pick], linestyle=style, marker="o",
                        capsize=3, label=f"R/d = {rd:g}, {direction}")
    n_seeds = max(stats["n"])
    ax.set_xlabel(f"Cv [{units.get('Cv') or 'Pa s'}]")
    ax.set_ylabel(f"Vavg [{units.get('Vavg') or 'U'}], mean and standard error over "
                  f"{n_seeds} seeds")
    ax.set_title(f"{args.study}: hysteresis loop")
    ax.legend(fontsize="small")
    fig.tight_layout()
    loop_figure = os.path.join(args.out, f"hysteresis_seeds.{args.format}")
    fig.savefig(loop_figure)

    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.plot(r / d, g, marker=".")
    ax.axhline(1.0, color="grey", linewidth=0.8)
    ax.set_xlabel("r / d")
    ax.set_ylabel("g(r)")
    ax.set_title(f"run {run[:8]}: {state.n_agents} agents at t = {state.time:g} s")
    fig.tight_layout()
    gr_figure = os.path.join(args.out, f"g_r.{args.format}")
    fig.savefig(gr_figure)
    print(f"wrote {loop_figure} and {gr_figure} (run {run})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
