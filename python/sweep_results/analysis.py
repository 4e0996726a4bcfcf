"""Analyses physicists make of a sweep database: means and standard errors over seeds
(replicas), and the pair correlation g(r) of a particle state in a circular arena."""

import math

import numpy as np


def _columns(table):
    """(names, {name: sequence}) of a DataFrame, a structured array or a dict of columns."""
    if hasattr(table, "dtype") and table.dtype.names:
        return list(table.dtype.names), {n: table[n] for n in table.dtype.names}
    if hasattr(table, "columns"):  # pandas
        return list(table.columns), {n: table[n].to_numpy() for n in table.columns}
    return list(table), dict(table)


def seed_statistics(table, by, value="Vavg", seed="seed"):
    """Per group of `by` columns (e.g. R_over_d, direction, Cv), the mean of `value` over the
    seeds, its standard error s / sqrt(n) (s: the sample standard deviation, n - 1 in the
    denominator; NaN for one seed) and the number of seeds n. Rows whose value is NULL are
    left out. Returns a dict of numpy columns: the `by` columns, "mean", "se", "n", "seeds"
    (the seeds of each group, sorted), groups in ascending order of `by`."""
    names, columns = _columns(table)
    by = list(by)
    for name in by + [value, seed]:
        if name not in names:
            raise KeyError(f"no column {name!r} (columns: {', '.join(names)})")
    groups = {}
    for k in range(len(columns[value])):
        x = columns[value][k]
        if x is None or (isinstance(x, float) and math.isnan(x)):
            continue
        key = tuple(columns[b][k] for b in by)
        groups.setdefault(key, []).append((columns[seed][k], float(x)))
    out = {b: [] for b in by}
    out.update(mean=[], se=[], n=[], seeds=[])
    for key in sorted(groups):
        pairs = sorted(groups[key])
        xs = np.array([x for _, x in pairs])
        for b, part in zip(by, key):
            out[b].append(part)
        n = len(xs)
        out["mean"].append(xs.mean())
        out["se"].append(xs.std(ddof=1) / math.sqrt(n) if n > 1 else math.nan)
        out["n"].append(n)
        out["seeds"].append(tuple(s for s, _ in pairs))
    return {name: np.array(v, dtype=object if name == "seeds" else None)
            for name, v in out.items()}


def disk_distance_density(r, radius):
    """Probability density of the distance between two points drawn uniformly in a disk of
    `radius`: (2 r / R^2) (2 / pi) (acos(q) - q sqrt(1 - q^2)), q = r / 2R, 0 beyond 2R."""
    r = np.asarray(r, dtype=float)
    q = np.clip(r / (2 * radius), 0, 1)
    return 2 * r / radius**2 * (2 / math.pi) * (np.arccos(q) - q * np.sqrt(1 - q * q))


def radial_distribution(state, bins=50, r_max=None, radius=None):
    """g(r) of the agents of `state` (walls left out) in a circular arena: the histogram of
    pair distances over what as many agents placed uniformly in a disk would give, so that
    the arena's edge needs no correction. `radius`: the disk the agents' centres fill
    (default: the largest distance of an agent from the centre); `r_max` (default radius)
    [m]. Returns (bin centres [m], g)."""
    r = np.asarray(state.r[: state.n_agents], dtype=float)
    n = len(r)
    if n < 2:
        raise ValueError("g(r) needs at least two agents")
    if radius is None:
        radius = float(np.max(np.hypot(r[:, 0], r[:, 1])))
    if r_max is None:
        r_max = radius
    i, j = np.triu_indices(n, k=1)
    distances = np.hypot(r[i, 0] - r[j, 0], r[i, 1] - r[j, 1])
    counts, edges = np.histogram(distances, bins=bins, range=(0.0, r_max))
    centres = (edges[:-1] + edges[1:]) / 2
    widths = np.diff(edges)
    expected = len(distances) * disk_distance_density(centres, radius) * widths
    with np.errstate(divide="ignore", invalid="ignore"):
        g = np.where(expected > 0, counts / expected, np.nan)
    return centres, g
