#!/usr/bin/python3
"""The law checks of docs/model.md §7.6-7.8, read off finished validation sweeps and seed pairs.

usage: /usr/bin/python3 validate/check.py [RESULTS_DIR]     (default results/validation)

Each sweep check reads one sweep folder's results.h5 (written by `clogmap sweep
validate/specs/X.json --out RESULTS_DIR/X`), prints the measured value beside the law's
expectation with a verdict, and draws one figure RESULTS_DIR/X.png. LAMMPS against clogmap
(§7.8) reads the seed pairs of RESULTS_DIR/lammps_clog/ (validate/lammps_clog.py) and redraws
its figure there. A sweep that is missing or unfinished is reported as
such and its check is skipped. The summary table goes to stdout and RESULTS_DIR/summary.md.
Exit status: 0 when every finished check passes, 1 when one fails.
"""
import math
import os
import sys

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "plot"))
from clogmap_results import COUNTED_STATUSES, Results, wilson  # noqa: E402  (one reader of a results folder)

# The text sizes of the sweep's own figures (plot/clogmap_plot.py), so that both sets read alike.
plt.rcParams.update({"font.size": 9, "axes.titlesize": 9, "figure.titlesize": 10})


def label(sweep):
    """What ran: spec, preset, N, repetitions, model, and from runs.log the wall time and machine."""
    text = (f"clogmap sweep validate/specs/{os.path.basename(sweep.folder)}.json: preset {sweep.base_setting('preset')}, "
            f"N = {sweep.base_setting('particles', 'count')}, {sweep.spec['repetitions']} repetitions, "
            f"model {sweep.model_version}")
    log = sweep.runs_log()
    if log is not None:
        text += f"; {log['wall_s'] / 60:.1f} min wall in {log['calls']} call(s) on {log['machine']}"
        text += f" (runs: {log['run_time']})" if log["run_time"] else ""
    return text


def finish(fig, ax, sweep, out, xlabel, ylabel, title):
    """Axis labels, title, legend, the what-ran footnote, and the file."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8)
    fig.text(0.01, 0.01, label(sweep).replace("; ", "\n", 1), fontsize=6)  # what ran, then where
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    fig.savefig(out, dpi=110)
    plt.close(fig)


def fit_line(x, y):
    """Least squares y = a + b x; returns a, b, stderr of b (needs >= 3 points)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    n = len(x)
    xm, ym = x.mean(), y.mean()
    sxx = ((x - xm) ** 2).sum()
    b = ((x - xm) * (y - ym)).sum() / sxx
    a = ym - b * xm
    ssr = ((y - a - b * x) ** 2).sum()
    stderr = math.sqrt(ssr / (n - 2) / sxx) if n > 2 else float("nan")
    return a, b, stderr


def drained_rates(sweep, axis):
    """(axis value, flow rate [1/s]) of every drained run with a rate."""
    rate = sweep.data["tasks/flow_rate_per_s"]
    keep = (sweep.data["tasks/status"] == "drained") & np.isfinite(rate)
    return sweep.task_axis(axis)[keep], rate[keep]


def check_beverloo_gravity(sweep, out):
    g, w = drained_rates(sweep, "gravity_G")
    rows = []
    if len(set(g)) < 3:
        return [("Beverloo exponent of g", "fewer than 3 gravities with drained runs", "0.50 +/- 0.05", "no data")]
    a, s, se = fit_line(np.log10(g), np.log10(w))
    ok = abs(s - 0.5) <= 0.05
    rows.append(("Beverloo: W ~ g^s, s", f"{s:.3f} +/- {se:.3f} ({len(w)} drained runs, {len(set(g))} gravities)",
                 "0.50 +/- 0.05", "pass" if ok else "FAIL"))
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.loglog(g, w, "o", mfc="none", label="drained runs")
    gg = np.logspace(math.log10(min(g)), math.log10(max(g)), 50)
    ax.loglog(gg, 10 ** a * gg ** s, "-", label=f"fit: s = {s:.3f} +/- {se:.3f}")
    ax.loglog(gg, 10 ** a * gg ** 0.5 * (np.mean(w / g ** 0.5) / 10 ** a), ":", label="s = 1/2")
    finish(fig, ax, sweep, out,
           "g [G = 9.8 m/s²]", "discharge rate W [disks/s]", "Beverloo: rate against gravity (φ = 0)")

    if sweep.exit_times() is not None:
        rows.append(check_collapse(sweep, out.replace(".png", "_collapse.png")))
    else:
        rows.append(("discharge curves collapse in t sqrt(g)", "results.h5 has no per-run exit times",
                     "max |dN/N| <= 0.05", "no data"))
    return rows


def check_collapse(sweep, out):
    """N_out(t)/N against t sqrt(g/G): the largest gap between each gravity's mean curve and 1 G's."""
    g_task = sweep.task_axis("gravity_G")
    n = sweep.base_setting("particles", "count")
    status, exit_times = sweep.data["tasks/status"], sweep.exit_times()
    curves = {}
    for gv in sorted(set(g_task), reverse=True):
        rows = [i for i in np.flatnonzero(g_task == gv) if status[i] == "drained"]
        if not rows:
            continue
        times = [np.sort(exit_times[i][np.isfinite(exit_times[i])]) * math.sqrt(gv) for i in rows]
        curves[gv] = times
    if 1.0 not in curves or len(curves) < 2:
        return ("discharge curves collapse in t sqrt(g)", "needs drained runs at 1 G and another g",
                "max |dN/N| <= 0.05", "no data")
    t_end = min(max(t[-1] for t in ts) for ts in curves.values())
    grid = np.linspace(0, t_end, 400)

    def mean_curve(ts):
        return np.mean([np.searchsorted(t, grid, side="right") / n for t in ts], axis=0)

    ref = mean_curve(curves[1.0])
    gaps = {gv: float(np.max(np.abs(mean_curve(ts) - ref))) for gv, ts in curves.items() if gv != 1.0}
    worst = max(gaps.values())
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for gv, ts in curves.items():
        ax.plot(grid * 1e3, mean_curve(ts), label=f"g = {gv:g} G")
    finish(fig, ax, sweep, out,
           "t sqrt(g/G) [ms]", "N_out / N", f"Discharge curves in t sqrt(g) (φ = 0): largest gap to 1 G {worst:.3f}")
    detail = ", ".join(f"{gv:g} G: {gap:.3f}" for gv, gap in sorted(gaps.items(), reverse=True))
    return ("discharge curves collapse in t sqrt(g)", f"largest |dN/N| to 1 G: {detail}", "<= 0.05",
            "pass" if worst <= 0.05 else "FAIL")


def check_beverloo_orifice(sweep, out, height_sweep=None):
    d_mean = 2 * sweep.mean_radius_m()
    D, w = drained_rates(sweep, "hopper.orifice_m")
    if len(set(D)) < 3:
        return [("W^(2/3) linear in D", "fewer than 3 orifices with drained runs", "R^2 >= 0.99", "no data")]
    a, b, se = fit_line(D, w ** (2 / 3))
    pred = a + b * D
    r2 = 1 - ((w ** (2 / 3) - pred) ** 2).sum() / ((w ** (2 / 3) - (w ** (2 / 3)).mean()) ** 2).sum()
    # Per-orifice means for the residual pattern: R^2 of the means tests the shape, not the scatter.
    Ds = np.array(sorted(set(D)))
    means = np.array([np.mean(w[D == x] ** (2 / 3)) for x in Ds])
    am, bm, _ = fit_line(Ds, means)
    r2m = 1 - ((means - am - bm * Ds) ** 2).sum() / ((means - means.mean()) ** 2).sum()
    k = -am / bm / d_mean
    rows = [("Beverloo: W^(2/3) linear in D", f"R^2 of the per-D means {r2m:.4f} (all runs {r2:.3f}); "
             f"k = D0/<d> = {k:.2f}", "R^2 >= 0.99; k ~ 1-3", "pass" if r2m >= 0.99 else "FAIL")]
    if height_sweep is not None:
        g2, w2 = drained_rates(height_sweep, "gravity_G")
        w_small = w2[g2 == 1.0]
        w_large = w[np.isclose(D, 1.75e-3)]
        n_small = height_sweep.base_setting("particles", "count")
        n_large = sweep.base_setting("particles", "count")
        if len(w_small) >= 2 and len(w_large) >= 2:
            diff = w_large.mean() - w_small.mean()
            err = math.sqrt(w_large.var(ddof=1) / len(w_large) + w_small.var(ddof=1) / len(w_small))
            rows.append(("Beverloo: W independent of fill height",
                         f"N = {n_large}: {w_large.mean():.0f}/s, N = {n_small}: {w_small.mean():.0f}/s, "
                         f"difference {diff:.0f} +/- {err:.0f}", "|difference| <= 2 sigma",
                         "pass" if abs(diff) <= 2 * err else "FAIL"))
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.plot(D * 1e3, w ** (2 / 3), "o", mfc="none", label="drained runs")
    xx = np.linspace(0, Ds.max() * 1.05, 50)
    ax.plot(xx * 1e3, am + bm * xx, "-", label=f"fit of the means: k = D0/<d> = {k:.2f}, R² = {r2m:.4f}")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    finish(fig, ax, sweep, out,
           "orifice D [mm]", "W^(2/3) [(disks/s)^(2/3)]", "Beverloo in 2D: W^(2/3) against D (φ = 0, 1 G)")
    return rows


def chi2_homogeneity(clogged, total):
    """Chi-square statistic of a 2 x k table (clogged / not per group)."""
    clogged, total = np.asarray(clogged, float), np.asarray(total, float)
    p = clogged.sum() / total.sum()
    if p in (0.0, 1.0):
        return 0.0
    expected = np.concatenate([total * p, total * (1 - p)])
    observed = np.concatenate([clogged, total - clogged])
    return float(((observed - expected) ** 2 / expected).sum())


def permutation_p(outcomes, groups, rounds=20000, seed=0):
    """p-value of the chi-square homogeneity statistic by permuting the group labels (exact for
    small counts, where the chi-square distribution is not); deterministic for a given seed."""
    outcomes, groups = np.asarray(outcomes), np.asarray(groups)
    labels = sorted(set(groups))

    def stat(o):
        return chi2_homogeneity([o[groups == g].sum() for g in labels], [(groups == g).sum() for g in labels])

    observed = stat(outcomes)
    rng = np.random.default_rng(seed)
    hits = sum(stat(rng.permutation(outcomes)) >= observed - 1e-12 for _ in range(rounds))
    return observed, (hits + 1) / (rounds + 1)


def check_clog_noncohesive(sweep, out):
    D = sweep.task_axis("hopper.orifice_m")
    g = sweep.task_axis("gravity_G")
    d_mean = 2 * sweep.mean_radius_m()
    status = sweep.data["tasks/status"]
    counted = np.isin(status, COUNTED_STATUSES)
    clogged = (status == "clogged").astype(int)
    rows = []
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for Dv in sorted(set(D)):
        sel = counted & (D == Dv)
        _, p = permutation_p(clogged[sel], g[sel])
        gs = sorted(set(g[sel]), reverse=True)
        probs = [clogged[sel & (g == gv)].mean() for gv in gs]
        ns = [int((sel & (g == gv)).sum()) for gv in gs]
        detail = ", ".join(f"{gv:g} G: {pr:.2f} (n={n})" for gv, pr, n in zip(gs, probs, ns))
        rows.append((f"P(clog) independent of g at D/<d> = {Dv / d_mean:.1f}", detail,
                     "homogeneity p >= 0.05", f"{'pass' if p >= 0.05 else 'FAIL'} (p = {p:.3f})"))
        lo, hi = zip(*[wilson(clogged[sel & (g == gv)].sum(), n) for gv, n in zip(gs, ns)])
        ax.errorbar(gs, probs, yerr=[np.array(probs) - lo, np.array(hi) - probs], marker="o", capsize=3,
                    label=f"D/<d> = {Dv / d_mean:.1f}")
    # Between orifices, at each g: the dependence on D/<d> the law keeps.
    sel = counted
    _, p_d = permutation_p(clogged[sel], D[sel])
    rows.append(("P(clog) depends on D/<d>", "all gravities pooled per orifice", "homogeneity p < 0.05",
                 f"{'pass' if p_d < 0.05 else 'FAIL'} (p = {p_d:.4f})"))
    ax.set_xscale("log")
    ax.set_ylim(-0.02, 1.02)
    finish(fig, ax, sweep, out,
           "g [G = 9.8 m/s²]", "clog probability (95 % Wilson interval)", "Non-cohesive clogging: depends on D/<d>, not on g")
    return rows


def fisher_exact_p(k1, n1, k2, n2):
    """Two-sided Fisher exact test of k1/n1 against k2/n2: the probability, under equal
    proportions and the margins fixed, of a table no more likely than the one observed."""
    k, n = k1 + k2, n1 + n2
    total = math.comb(n, k)
    prob = [math.comb(n1, a) * math.comb(n2, k - a) / total for a in range(max(0, k - n2), min(k, n1) + 1)]
    observed = math.comb(n1, k1) * math.comb(n2, k2) / total
    return min(1.0, sum(q for q in prob if q <= observed * (1 + 1e-9)))


def check_dt_convergence(sweep, out, label="P(clog) unchanged when dt is halved"):
    """docs/model.md §3 and §9: halving dt leaves P(clog) near phi_c unchanged: not different
    (Fisher p >= 0.05) and within 0.2, the margin §9 sets for any change to dt or the protocol.
    With more than two arms (dt, dt/2, dt/4, ...) each halving is judged on its own."""
    dt = sweep.task_axis("dt_s")
    status = sweep.data["tasks/status"]
    counted = np.isin(status, COUNTED_STATUSES)
    clogged = status == "clogged"
    arms = sorted(set(dt), reverse=True)
    k = [int((clogged & (dt == d)).sum()) for d in arms]
    n = [int((counted & (dt == d)).sum()) for d in arms]
    wanted = sweep.spec["repetitions"]
    detail = ", ".join(f"dt = {d:.4g} s: {kk}/{nn} clogged" for d, kk, nn in zip(arms, k, n))
    expected = "Fisher p >= 0.05 and |difference| < 0.2"
    if len(arms) < 2 or min(n) < wanted:
        return [(label, detail + f" (of {wanted} each)", expected, "in progress")]
    rows, title = [], []
    for i in range(len(arms) - 1):
        p = fisher_exact_p(k[i], n[i], k[i + 1], n[i + 1])
        diff = k[i + 1] / n[i + 1] - k[i] / n[i]
        verdict = "pass" if p >= 0.05 and abs(diff) < 0.2 else "FAIL"
        step = "" if len(arms) == 2 else f": {arms[i]:.4g} -> {arms[i + 1]:.4g} s"
        rows.append((label + step, detail + f"; difference {diff:+.2f}", expected,
                     f"{verdict} (p = {p:.3f}, |difference| {abs(diff):.2f})"))
        title.append(f"p = {p:.2f}")
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    for d, kk, nn in zip(arms, k, n):
        lo, hi = wilson(kk, nn)
        ax.errorbar([d], [kk / nn], yerr=[[kk / nn - lo], [hi - kk / nn]], marker="o", capsize=4,
                    label=f"dt = {d:.4g} s: {kk}/{nn}")
    ax.set_xscale("log")
    ax.set_ylim(-0.02, 1.02)
    finish(fig, ax, sweep, out, "dt [s]", "clog probability (95 % Wilson interval)",
           f"dt convergence at phi_c(1 G): Fisher {', '.join(title)}")
    return rows


def exponential_d_star(sizes):
    """Stephens' (1974) modified Kolmogorov statistic for an exponential whose mean is estimated
    from the data: D* = (D - 0.2/n)(sqrt(n) + 0.26 + 0.5/sqrt(n)); 5 % critical value 1.094."""
    x = np.sort(np.asarray(sizes, float))
    n = len(x)
    cdf = 1 - np.exp(-x / x.mean())
    d = max(np.max(np.arange(1, n + 1) / n - cdf), np.max(cdf - np.arange(n) / n))
    return (d - 0.2 / n) * (math.sqrt(n) + 0.26 + 0.5 / math.sqrt(n))


def survival(ax, sizes, style, label):
    x = np.sort(np.asarray(sizes, float))
    ax.semilogy(x, 1 - np.arange(len(x)) / len(x), style, mfc="none", label=label)


def check_avalanche(sweep, out):
    """Avalanches between successive clogs, each clog broken by a tap (unclog_taps): a run's
    first avalanche starts from the settled pile and is left out (see check_avalanche_first)."""
    results = [record["result"] for record in sweep.journal() if "result" in record]
    runs = [r.get("avalanche_sizes") or [] for r in results]
    first = [r[0] for r in runs if r]
    sizes = np.array([s for r in runs for s in r[1:]], float)
    taps = sum(r.get("failed_taps", 0) for r in results)
    n = len(sizes)
    if n < 10:
        return [("avalanche sizes exponential", f"{n} avalanches", "D* < 1.094 (5 %)", "no data")]
    mean, cv, d_star = sizes.mean(), sizes.std(ddof=1) / sizes.mean(), exponential_d_star(sizes)
    rows = [("avalanche sizes between clogs exponential",
             f"n = {n} avalanches after the first of {len(runs)} runs ({taps} failed taps), mean {mean:.1f} disks, "
             f"CV {cv:.2f} (exponential: 1), D* = {d_star:.3f}", "D* < 1.094 (5 %)",
             "pass" if d_star < 1.094 else "FAIL")]
    fig, ax = plt.subplots(figsize=(6, 4.5))
    survival(ax, sizes, "o", f"between clogs ({n})")
    survival(ax, first, "^", f"first after plug removal ({len(first)}, not in the test)")
    xx = np.linspace(0, sizes.max(), 100)
    ax.semilogy(xx, np.exp(-xx / mean), "-", label=f"exponential, mean {mean:.1f}")
    finish(fig, ax, sweep, out,
           "avalanche size s [disks out between two clogs]", "P(size >= s)",
           "Avalanches of a small non-cohesive orifice, arch broken by taps")
    return rows


def check_avalanche_first(sweep, out):
    """The first avalanche after plug removal, one per run: the same exponential test, and
    diagnostics of why it may fail."""
    status = sweep.data["tasks/status"]
    sizes = sweep.data["tasks/avalanche_size"][status == "clogged"]
    sizes = np.sort(sizes[np.isfinite(sizes)])
    n = len(sizes)
    drained = int((status == "drained").sum())
    if n < 10:
        return [("first avalanche exponential", f"{n} clogged runs", "D* < 1.094 (5 %)", "no data")]
    mean, cv, d_star = sizes.mean(), sizes.std(ddof=1) / sizes.mean(), exponential_d_star(sizes)
    # Not the law's protocol (that is check_avalanche's), so a contrast rather than a verdict.
    rows = [("first avalanche after plug removal exponential?", f"n = {n} clogged runs ({drained} drained), "
             f"mean {mean:.1f} disks, CV {cv:.2f} (exponential: 1), D* = {d_star:.3f}", "D* < 1.094 (5 %)",
             "contrast: " + ("exponential" if d_star < 1.094 else "not exponential"))]
    # Diagnostics, not verdicts: a first avalanche from a freshly filled pile may arch during
    # the start-up, before a steady flow exists. A two-population fit (maximum likelihood,
    # a grid over the fraction and the two means) against one exponential says whether the
    # sizes are such a mixture; the excess sizes above kTailFrom say whether the runs that got
    # flowing follow the exponential law. kTailFrom was read off this suite's sizes (the gap
    # between the start-up cluster and the tail), so the tail row is exploratory.
    kTailFrom = 15
    best = None
    for f in np.linspace(0.05, 0.95, 91):
        for m1 in np.geomspace(0.5, mean, 60):
            for m2 in np.geomspace(mean, 10 * mean, 60):
                ll = np.sum(np.log(f / m1 * np.exp(-sizes / m1) + (1 - f) / m2 * np.exp(-sizes / m2)))
                if best is None or ll > best[0]:
                    best = (ll, f, m1, m2)
    ll_one = np.sum(-np.log(mean) - sizes / mean)
    lr = 2 * (best[0] - ll_one)
    rows.append(("first avalanche: two populations?", f"ML mixture: {best[1]:.0%} with mean {best[2]:.1f}, "
                 f"{1 - best[1]:.0%} with mean {best[3]:.1f}; likelihood ratio vs one exponential {lr:.1f} "
                 f"(2 parameters more)", "one exponential: ratio < 6 (~5 %)", "diagnostic"))
    tail = sizes[sizes >= kTailFrom] - kTailFrom
    if len(tail) >= 10:
        rows.append((f"first avalanche >= {kTailFrom}: s - {kTailFrom} exponential",
                     f"n = {len(tail)}, mean {tail.mean():.1f}, D* = {exponential_d_star(tail):.3f}",
                     "D* < 1.094 (5 %)",
                     "exploratory: " + ("consistent" if exponential_d_star(tail) < 1.094 else "not exponential")))
    fig, ax = plt.subplots(figsize=(6, 4.5))
    survival(ax, sizes, "o", "survival of measured sizes")
    xx = np.linspace(0, sizes.max(), 100)
    ax.semilogy(xx, np.exp(-xx / mean), "-", label=f"exponential, mean {mean:.1f}")
    ax.semilogy(xx, best[1] * np.exp(-xx / best[2]) + (1 - best[1]) * np.exp(-xx / best[3]), "--",
                label=f"two populations: {best[1]:.0%} mean {best[2]:.1f}, {1 - best[1]:.0%} mean {best[3]:.1f}")
    finish(fig, ax, sweep, out,
           "avalanche size s [disks out before the first clog]", "P(size >= s)",
           "First avalanche after plug removal, small non-cohesive orifice")
    return rows


def check_lammps_clog(folder):
    """docs/model.md §7.8: from the same filled hopper, LAMMPS's own stop rules give clogmap's P(clog)."""
    import lammps_clog  # here, not at the top: it imports this file's statistics
    pairs = lammps_clog.report(folder, echo=False)
    rows = []
    bad_state = [f"{p['phi_N_per_m']:g}/{p['seed']}" for p in pairs if not p["same_state"]]
    if bad_state:
        rows.append(("LAMMPS starts from clogmap's state at plug removal", f"differs for phi/seed {', '.join(bad_state)}",
                     "the same disks to the bit", "FAIL"))
    wanted = len(lammps_clog.SEEDS)
    for phi, row in lammps_clog.per_phi(pairs).items():
        (kc, nc), (kl, nl) = row["clogmap"], row["lammps"]
        detail = (f"clogmap {kc}/{nc}, LAMMPS {kl}/{nl} clogged; seeds that disagree: "
                  f"{', '.join(map(str, row['disagree'])) or 'none'}")
        if row["pairs"] < wanted:
            verdict = "in progress"
        else:
            verdict = f"{'pass' if row['fisher_p'] >= 0.05 else 'FAIL'} (p = {row['fisher_p']:.3f})"
        rows.append((f"LAMMPS's P(clog) = clogmap's at phi = {phi:g} N/m, 1 G",
                     detail + f" ({row['pairs']} of {wanted} pairs)", "Fisher p >= 0.05", verdict))
    return rows


def load(root, name):
    folder = os.path.join(root, name)
    if not os.path.exists(os.path.join(folder, "results.h5")):
        return None
    return Results(folder)


def main(root):
    rows = []
    sweeps = {name: load(root, name)
              for name in ["beverloo_gravity", "beverloo_orifice", "clog_noncohesive", "avalanche", "avalanche_first",
                           "dt_convergence", "dt_convergence_quarter"]}
    checks = [
        ("beverloo_gravity", lambda s: check_beverloo_gravity(s, os.path.join(root, "beverloo_gravity.png"))),
        ("beverloo_orifice", lambda s: check_beverloo_orifice(s, os.path.join(root, "beverloo_orifice.png"),
                                                              sweeps["beverloo_gravity"])),
        ("clog_noncohesive", lambda s: check_clog_noncohesive(s, os.path.join(root, "clog_noncohesive.png"))),
        ("avalanche", lambda s: check_avalanche(s, os.path.join(root, "avalanche.png"))),
        ("avalanche_first", lambda s: check_avalanche_first(s, os.path.join(root, "avalanche_first.png"))),
        ("dt_convergence", lambda s: check_dt_convergence(s, os.path.join(root, "dt_convergence.png"))),
        ("dt_convergence_quarter", lambda s: check_dt_convergence(s, os.path.join(root, "dt_convergence_quarter.png"),
                                                                  "second sample: P(clog) unchanged when dt is halved")),
    ]
    for name, check in checks:
        if sweeps[name] is None:
            rows.append((name, "sweep not finished (no results.h5)", "", "not run"))
        else:
            rows.extend(check(sweeps[name]))
    # Not a sweep: seed pairs run by validate/lammps_clog.py (LAMMPS needed, so never by run.sh).
    lammps_rows = check_lammps_clog(os.path.join(root, "lammps_clog")) if os.path.isdir(
        os.path.join(root, "lammps_clog")) else []
    rows.extend(lammps_rows or [("lammps_clog", "no seed pair finished (validate/lammps_clog.py run)", "", "not run")])
    lines = ["| law | measured | expected | verdict |", "| --- | --- | --- | --- |"]
    lines += [f"| {a} | {b} | {c} | {d} |" for a, b, c, d in rows]
    text = "\n".join(lines) + "\n"
    print(text, end="")
    with open(os.path.join(root, "summary.md"), "w") as f:
        f.write(text)
    return 1 if any(r[3].startswith("FAIL") for r in rows) else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "results/validation"))
