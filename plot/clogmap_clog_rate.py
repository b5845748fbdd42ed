"""The clog rate for any load: from a recirculating grid sweep's /clog_rate (per grid point <s>,
the mean number of grains passing between clogs, and p0, the chance that an arch forms as the
plug opens), the probability that a hopper holding N grains clogs before they have all passed,

    P(clog | N) = p0 + (1 - p0) (1 - exp(-(N - s0) / <s>)),   N >= s0 = arch_grains,

and the cohesion phi_c(N) at which it is one half, for each value of the other grid axes
(gravity). docs/model.md §4 "Recirculation" defines p0 and <s>: p0 counts first avalanches that
clogged before s0 grains, <s> the sizes beyond s0 of the avalanches that reached it, so the flow
part of the load is N - s0 (for N >> s0 the docs' 1 - exp(-N/<s>)).

    /usr/bin/python3 plot/clogmap_clog_rate.py DIR [--out FILE.csv] [--loads 1500,1e5,1e7]
        (the table below as CSV: one row per slice and load; stdout without --out)

    import sys; sys.path.insert(0, "plot")
    from clogmap_results import Results
    from clogmap_clog_rate import load_model
    model = load_model(Results("results/recirculating_grid"))
    for s in model["slices"]:
        print(s["values"], [(c["load"], c["phi_c"], c["phi_c_lo"], c["phi_c_hi"], c["reason"])
                            for c in s["critical"]])

Intervals. P(clog | N) rises with p0 and falls with <s>, so its interval is P at the ends of the
two ingredients' intervals: P_lo = P(p0_lo, <s>_hi), P_hi = P(p0_hi, <s>_lo). For that rectangle
to hold the truth with at least 95 % each ingredient's interval is taken at 97.5 % (Bonferroni:
each side of each misses at most 1.25 %, so each side of P at most 2.5 %), recomputed here from
the counts: Wilson for arches of decided, the likelihood-ratio interval of the censored
exponential (as sweep/clog_rate.cpp computes the file's 95 % ones) for <s>. A parametric
bootstrap was not used: with a few clogs per point the exponential's and binomial's sampling
distributions are far from normal, the bootstrap's percentile interval then undercovers, and it
would need a seed and thousands of draws per point for what the monotone bound gives exactly.

Interpolation. Between neighbouring grid values of phi, ln <s> and p0 are each taken linear in
ln phi (and <s>'s interval ends likewise), and P(clog | N) = 0.5 is solved on that curve by
bisection: exact where <s> = A phi^-b and p0 is constant or linear in ln phi, local otherwise
(no fit across the whole grid, which a curved ln <s> would bias). Where an end has no finite
positive <s> (no clog: <s> unbounded) the rate 1/<s> is interpolated linearly instead. As the
sweep's own P = 0.5 crossings, phi_c is the first rise of P through 0.5 with increasing phi, over
phi > 0 (phi = 0 has no logarithm). Its interval is the first rise of P_hi (the low end) and of
P_lo (the high end): it holds phi_c when both bracketing points' P intervals hold, so at least
90 % by the union bound over the two points (each at least 95 %), more in practice. A crossing
outside the grid is NaN with its reason, never extrapolated.
"""
import argparse
import csv
import math
import sys
from statistics import NormalDist

import numpy as np

from clogmap_results import Missing, Results, wilson

PHI_AXIS = "material.cohesion_N_per_m"
# The loads phi_c(N) is given for by default: the fast preset's hopper (1500 grains), and loads of
# silos far beyond what one simulation discharges.
CRITICAL_LOADS = (1500, 1e5, 1e7)
LEVEL = 0.95  # of P(clog | N)'s interval
# Each ingredient's two-sided interval at 1 - (1 - LEVEL) / 2 (Bonferroni over p0 and <s>).
Z_INGREDIENT = NormalDist().inv_cdf(1 - (1 - LEVEL) / 4)  # 2.2414...
CHI2_INGREDIENT = Z_INGREDIENT ** 2  # the chi-square(1) quantile at 97.5 %: 5.0239...
# The file's own 95 % intervals: sweep/clog_rate.hpp's kChiSquare1At95.
CHI2_95 = 3.841458820694124


def _ratio_root(k, chi2, lo, hi):
    """The root r of 2 k (ln r + 1/r - 1) = chi2 on the side of 1 given by [lo, hi], by bisection
    in ln r, as sweep/clog_rate.cpp's likelihood_ratio_root (so that at CHI2_95 the file's
    mean_size_lo and _hi are reproduced)."""
    low_side = hi <= 1.0
    for _ in range(200):
        mid = math.sqrt(lo * hi)
        excess = 2.0 * k * (math.log(mid) + 1.0 / mid - 1.0) - chi2
        if (excess > 0) == low_side:
            lo = mid
        else:
            hi = mid
    return math.sqrt(lo * hi)


def mean_size_interval(clogs, exposure, chi2=CHI2_INGREDIENT):
    """(<s>, lo, hi) from k clogs and exposure T [grains] of the censored exponential: <s> = T / k
    and the likelihood-ratio interval at threshold chi2. Without a clog <s> and hi are inf (the
    likelihood rises without bound) and lo = 2 T / chi2; without exposure either, lo = 0."""
    k, t = float(clogs), float(exposure)
    if k == 0:
        return math.inf, (2.0 * t / chi2 if t > 0 else 0.0), math.inf
    mean = t / k
    if mean <= 0:  # every avalanche clogged exactly at s0
        return 0.0, 0.0, 0.0
    return mean, mean * _ratio_root(k, chi2, 1e-12, 1.0), mean * _ratio_root(k, chi2, 1.0, 1e12)


def p_clog(load, p0, mean_size, arch_grains):
    """P(clog | N) for a load of N >= s0 grains: p0 + (1 - p0)(1 - exp(-(N - s0)/<s>)); <s> = inf
    gives p0, <s> = 0 gives 1. Broadcasts over arrays."""
    if load < arch_grains:
        raise ValueError(f"P(clog | N): N = {load:g} is below s0 = {arch_grains} grains, where p0 does not "
                         "say how the first avalanche's arches spread")
    p0, mean = np.asarray(p0, float), np.asarray(mean_size, float)
    beyond = float(load - arch_grains)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(mean > 0, beyond / np.where(mean > 0, mean, 1.0), math.inf if beyond > 0 else 0.0)
    flow = -np.expm1(-ratio)
    out = p0 + (1.0 - p0) * flow
    return float(out) if out.ndim == 0 else out


def point_ingredients(table):
    """Per grid point of a Results.clog_rate() table, the arrays p0, p0_lo, p0_hi (Wilson at
    Z_INGREDIENT from arches / decided), mean, mean_lo, mean_hi (<s> and its likelihood-ratio
    interval at CHI2_INGREDIENT from clogs and exposure_grains; inf where unbounded), and
    reason: None, or why the point gives no P(clog | N)."""
    c = table["columns"]
    n = len(c["runs"])
    out = {k: np.full(n, np.nan) for k in ("p0", "p0_lo", "p0_hi", "mean", "mean_lo", "mean_hi")}
    out["reason"] = [None] * n
    for i in range(n):
        runs, decided, arches = int(c["runs"][i]), int(c["decided"][i]), int(c["arches"][i])
        clogs, exposure = int(c["clogs"][i]), float(c["exposure_grains"][i])
        if runs == 0:
            out["reason"][i] = "no recirculating run"
        elif decided == 0:
            out["reason"][i] = "no run decided p0 (every first avalanche ended short of s0 without a clog)"
        elif clogs == 0 and exposure <= 0:
            out["reason"][i] = "no avalanche passed s0 grains: <s> unknown"
        if out["reason"][i] is not None:
            continue
        out["p0"][i] = arches / decided
        out["p0_lo"][i], out["p0_hi"][i] = wilson(arches, decided, Z_INGREDIENT)
        out["mean"][i], out["mean_lo"][i], out["mean_hi"][i] = mean_size_interval(clogs, exposure)
    return out


def load_curve(ingredients, load, arch_grains):
    """P(clog | N) at each point with its interval: {"p", "p_lo", "p_hi"} (NaN where the point's
    reason says why)."""
    i = ingredients
    return {"p": p_clog(load, i["p0"], i["mean"], arch_grains),
            "p_lo": p_clog(load, i["p0_lo"], i["mean_hi"], arch_grains),
            "p_hi": p_clog(load, i["p0_hi"], i["mean_lo"], arch_grains)}


def interpolated(t, p0a, p0b, sa, sb):
    """p0 and <s> at fraction t of the way from one point to the next in ln phi."""
    p0 = p0a + t * (p0b - p0a)
    if 0 < sa < math.inf and 0 < sb < math.inf:
        return p0, math.exp(math.log(sa) + t * (math.log(sb) - math.log(sa)))
    rate = (1 - t) / sa + t / sb if sa > 0 and sb > 0 else math.inf  # 1/inf = 0: no clog
    return p0, (1.0 / rate if rate > 0 else math.inf)


def first_rise(phi, p0, mean, load, arch_grains):
    """(phi where P(clog | N) first rises through 0.5 with increasing phi, None) or (NaN, reason),
    on the curve interpolated between points (sorted by phi > 0, P finite) as the module's
    docstring says."""
    p = p_clog(load, p0, mean, arch_grains)
    above = np.flatnonzero(p >= 0.5)
    if len(above) == 0:
        return math.nan, f"P(clog | N) < 0.5 up to the largest φ of the grid ({phi[-1]:g}): φc(N) is above it"
    j = int(above[0])
    if j == 0:
        return math.nan, f"P(clog | N) >= 0.5 already at the smallest φ > 0 of the grid ({phi[0]:g}): φc(N) is below it"
    a = j - 1
    lo, hi = 0.0, 1.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        q, s = interpolated(mid, p0[a], p0[j], mean[a], mean[j])
        if p_clog(load, q, s, arch_grains) >= 0.5:
            hi = mid
        else:
            lo = mid
    t = 0.5 * (lo + hi)
    return math.exp(math.log(phi[a]) + t * (math.log(phi[j]) - math.log(phi[a]))), None


def critical_cohesion(phi, ingredients, load, arch_grains):
    """phi_c(N) of one slice: {"load", "phi_c", "phi_c_lo", "phi_c_hi", "reason", "lo_reason",
    "hi_reason" (None where the value is given), "notes" (points left out, a second crossing)}
    from the points with phi > 0 and a P(clog | N); phi and the ingredients' arrays in the same
    order."""
    phi = np.asarray(phi, float)
    notes = []
    usable = [k for k in range(len(phi)) if phi[k] > 0 and ingredients["reason"][k] is None]
    if np.any(phi <= 0):
        notes.append("φ = 0 left out (no logarithm)")
    for k in range(len(phi)):
        if phi[k] > 0 and ingredients["reason"][k] is not None:
            notes.append(f"φ = {phi[k]:g} left out: {ingredients['reason'][k]}")
    usable.sort(key=lambda k: phi[k])
    out = {"load": float(load), "phi_c": math.nan, "phi_c_lo": math.nan, "phi_c_hi": math.nan, "notes": notes}
    if len(usable) < 2:
        why = f"fewer than 2 grid points with φ > 0 and a P(clog | N) ({len(usable)})"
        out.update(reason=why, lo_reason=why, hi_reason=why)
        return out
    x = phi[usable]
    pick = {k: np.asarray(ingredients[k], float)[usable] for k in ("p0", "p0_lo", "p0_hi", "mean", "mean_lo", "mean_hi")}
    out["phi_c"], out["reason"] = first_rise(x, pick["p0"], pick["mean"], load, arch_grains)
    # The interval's low end is where the upper curve P_hi = P(p0_hi, <s>_lo) rises through 0.5.
    out["phi_c_lo"], out["lo_reason"] = first_rise(x, pick["p0_hi"], pick["mean_lo"], load, arch_grains)
    out["phi_c_hi"], out["hi_reason"] = first_rise(x, pick["p0_lo"], pick["mean_hi"], load, arch_grains)
    p = p_clog(load, pick["p0"], pick["mean"], arch_grains)
    rise = np.flatnonzero(p >= 0.5)
    if len(rise) and np.any(p[rise[0]:] < 0.5):
        back = x[rise[0] + int(np.flatnonzero(p[rise[0]:] < 0.5)[0])]
        notes.append(f"P(clog | N) falls back below 0.5 at φ = {back:g}: the first rise is taken")
    return out


def load_model(results, loads=CRITICAL_LOADS, phi_axis=PHI_AXIS):
    """The clog-rate model of a recirculating grid sweep (a clogmap_results.Results) over phi,
    one slice per combination of the other grid axes: {"arch_grains", "phi_axis", "level",
    "slices": [{"values": {axis: value} of the other axes, "points": the /clog_rate rows (sorted
    by phi), "phi", the ingredients' arrays (p0, p0_lo, p0_hi, mean, mean_lo, mean_hi, reason;
    see point_ingredients), "critical": [critical_cohesion(...) per load]}]}. Missing without
    /clog_rate or without phi among the grid axes."""
    table = results.clog_rate()
    if phi_axis not in table["axes"]:
        raise Missing(f"needs a grid axis {phi_axis} (the grid's axes: {', '.join(table['axes']) or 'none'})")
    s0 = table["arch_grains"]
    columns = table["columns"]
    ingredients = point_ingredients(table)
    others = [a for a in table["axes"] if a != phi_axis]
    groups = {}
    for row in range(len(columns["runs"])):
        key = tuple(columns[a][row] for a in others)
        groups.setdefault(key, []).append(row)
    slices = []
    for key in sorted(groups):  # the other axes' values in increasing order, as the rows' tuples sort
        rows = sorted(groups[key], key=lambda r: float(columns[phi_axis][r]))
        phi = np.asarray([float(columns[phi_axis][r]) for r in rows])
        picked = {k: np.asarray(v)[rows] if k != "reason" else [v[r] for r in rows] for k, v in ingredients.items()}
        slices.append({"values": dict(zip(others, key)), "points": rows, "phi": phi, **picked,
                       "critical": [critical_cohesion(phi, picked, n, s0) for n in loads]})
    return {"arch_grains": s0, "phi_axis": phi_axis, "level": LEVEL, "slices": slices}


def table_rows(model):
    """The phi_c(N) table: one dict per slice and load, the other axes' values first, then load,
    phi_c, phi_c_lo, phi_c_hi [the phi axis's units] and the reasons (empty where given)."""
    rows = []
    for s in model["slices"]:
        for c in s["critical"]:
            rows.append({**s["values"], "load_grains": c["load"], "phi_c": c["phi_c"], "phi_c_lo": c["phi_c_lo"],
                         "phi_c_hi": c["phi_c_hi"], "reason": c["reason"] or "", "lo_reason": c["lo_reason"] or "",
                         "hi_reason": c["hi_reason"] or "", "notes": "; ".join(c["notes"])})
    return rows


def main(argv):
    parser = argparse.ArgumentParser(description="phi_c(N) of a recirculating grid sweep, as CSV")
    parser.add_argument("dir")
    parser.add_argument("--out", default=None, help="CSV file (default: stdout)")
    parser.add_argument("--loads", default=",".join(f"{n:g}" for n in CRITICAL_LOADS))
    args = parser.parse_args(argv)
    try:
        model = load_model(Results(args.dir), loads=tuple(float(n) for n in args.loads.split(",")))
    except Missing as why:
        print(f"clogmap_clog_rate: {args.dir}: {why}", file=sys.stderr)
        return 2
    rows = table_rows(model)
    out = open(args.out, "w", newline="") if args.out else sys.stdout
    # Missing values as empty fields, numbers in shortest round-trip form, as the sweep's CSVs.
    writer = csv.DictWriter(out, fieldnames=list(rows[0]) if rows else ["load_grains"], lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: ("" if isinstance(v, float) and math.isnan(v) else repr(v) if isinstance(v, float) else v)
                         for k, v in row.items()})
    if args.out:
        out.close()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
