#!/usr/bin/env python3
"""bench/fill_statistics.py: is a cheaper fill statistically the same settled state?

Two steps. `run` runs one clogmap binary over seeds x gravities x cohesions of a small hopper
(fast preset) and keeps, per run, the settled state at plug removal (packing fraction,
touching disk-disk contacts per disk from the plug-removal snapshot, the Bond numbers in the
neck) and, where the discharge is run, its outcome (status, flow rate), with the fill's cost in
particle-steps. `compare` prints two such folders side by side: per (g, phi) the means with
standard errors and z = (B - A) / sqrt(se_A^2 + se_B^2) (|z| < 2: no difference at ~95 %),
clog counts with a two-proportion z, and the fill's particle-steps ratio. `compare --equivalence`
judges B against A by the margins of docs/model.md §9 instead: two one-sided Welch t tests per
observable (equivalent when the 90 % interval of the difference lies within the margin, p < 0.05),
and for the clog counts the difference and a Fisher exact test (p > 0.05, |difference| < 0.2).

    bench/fill_statistics.py run --binary OLD --out A [--count 400] [--throat-length-m 0.002]
        [--seeds 16] [--gravity 1,0.05] [--phi 0,0.01] [--fill-only-gravity 0.05] [--jobs 2]
        [--set key=value ...]
    bench/fill_statistics.py compare A B [--equivalence]

Runs at a gravity listed in --fill-only-gravity stop right after plug removal
(max_time_s = 1e-7 s: one observer check), so they cost the fill alone and say nothing about
the discharge. The fill's particle-steps come from the result's `fill_particle_steps` where the
binary writes it, else from the result's particle-steps minus the discharge's (N present per
step, from the exit times).
"""
import argparse
import json
import math
import os
import subprocess
from concurrent.futures import ThreadPoolExecutor

import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "validate"))
from check import fisher_exact_p  # noqa: E402

# docs/model.md §9: (label, key, margin, relative). A relative margin is a fraction of A's mean.
EQUIVALENCE_MARGINS = [("packing fraction", "packing", 0.005, False),
                       ("contacts per disk", "contacts", 0.02, True),
                       ("mean Bond number at plug removal", "bond_mean", 0.03, True),
                       ("flow rate [1/s] (phi = 0)", "flow_rate_per_s", 0.03, True)]


def student_t_cdf(x, dof):
    """P(T <= x) for Student's t with `dof` degrees of freedom (Simpson's rule on the density)."""
    c = math.exp(math.lgamma((dof + 1) / 2) - math.lgamma(dof / 2)) / math.sqrt(dof * math.pi)
    t = np.linspace(0.0, abs(x), 4001)
    f = c * (1 + t * t / dof) ** (-(dof + 1) / 2)
    h = t[1] - t[0]
    half = float(h / 3 * (f[0] + f[-1] + 4 * f[1:-1:2].sum() + 2 * f[2:-1:2].sum())) if x != 0 else 0.0
    return 0.5 + math.copysign(half, x)


def tost(va, vb, margin):
    """Two one-sided Welch t tests of |mean(vb) - mean(va)| < margin: (difference, its 90 % interval, p)."""
    na, nb = len(va), len(vb)
    ma, mb = sum(va) / na, sum(vb) / nb
    wa = sum((x - ma) ** 2 for x in va) / (na - 1) / na
    wb = sum((x - mb) ** 2 for x in vb) / (nb - 1) / nb
    se = math.sqrt(wa + wb)
    dof = (wa + wb) ** 2 / (wa * wa / (na - 1) + wb * wb / (nb - 1))
    diff = mb - ma
    p = max(1 - student_t_cdf((diff + margin) / se, dof), student_t_cdf((diff - margin) / se, dof))
    lo_q = 0.0
    lo, hi = -20.0, 0.0  # the 5 % quantile of t(dof), by bisection
    for _ in range(60):
        lo_q = 0.5 * (lo + hi)
        (lo, hi) = (lo_q, hi) if student_t_cdf(lo_q, dof) < 0.05 else (lo, lo_q)
    return diff, (diff + lo_q * se, diff - lo_q * se), p


def contacts_per_disk(dump_path):
    """Touching disk-disk pairs x 2 / disks, from a LAMMPS text dump (id type radius x y z ...)."""
    with open(dump_path) as f:
        lines = f.read().splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")) + 1
    cols = lines[start - 1].split()[2:]
    data = np.array([[float(v) for v in l.split()] for l in lines[start:] if l.strip()])
    r, x, y = data[:, cols.index("radius")], data[:, cols.index("x")], data[:, cols.index("y")]
    dx = x[:, None] - x[None, :]
    dy = y[:, None] - y[None, :]
    rs = r[:, None] + r[None, :]
    touching = np.triu(dx * dx + dy * dy < rs * rs, 1)
    return 2.0 * touching.sum() / len(r)


def fill_particle_steps(res):
    if "fill_particle_steps" in res:
        return float(res["fill_particle_steps"])
    n, dt = res["n_particles"], res["dt_s"]
    discharge_steps = res["steps"] - res["fill_steps"]
    gone = sum(max(0.0, res["sim_time_s"] - t) / dt for t in res["exit_times_s"])
    return res["particle_steps"] - (n * discharge_steps - gone)


def run_one(a, g, phi, seed, fill_only):
    name = f"g{g}_phi{phi}_s{seed}"
    out, snaps = os.path.join(a.out, name + ".json"), os.path.join(a.out, name)
    cmd = [a.binary, "run", "--set", f"particles.count={a.count}", "--set", f"hopper.throat_length_m={a.throat_length_m}",
           "--set", f"gravity_G={g}", "--set", f"material.cohesion_N_per_m={phi}"]
    for s in a.set:
        cmd += ["--set", s]
    if fill_only:
        cmd += ["--set", "max_time_s=1e-7"]
    cmd += ["--seed", str(seed), "--out", out, "--snapshot-dir", snaps]
    if not os.path.exists(out):
        if a.existing_only:
            return None
        subprocess.run(cmd, check=True, stderr=subprocess.DEVNULL, stdout=subprocess.DEVNULL)
    with open(out) as f:
        res = json.load(f)
    bond = res["bond_number"]["at_plug_removal"]
    h = bond["histogram"]
    return {"g": g, "phi": phi, "seed": seed, "fill_only": fill_only, "status": res["status"],
            "packing": res["packing_fraction"], "contacts": contacts_per_disk(os.path.join(snaps, "plug_removal.lammpstrj")),
            "bond_mean": bond["mean"], "bond_geomean": bond["geometric_mean"], "bond_counts": h["counts"],
            "bond_samples": bond["samples"], "flow_rate_per_s": res["flow_rate_per_s"],
            "fill_settled": res["fill_settled"], "fill_time_s": res["fill_time_s"],
            "fill_particle_steps": fill_particle_steps(res), "particle_steps": res["particle_steps"],
            "model_version": res.get("model_version")}


def cmd_run(a):
    os.makedirs(a.out, exist_ok=True)
    fill_only_g = [float(v) for v in a.fill_only_gravity.split(",") if v]
    keys = [(float(g), float(phi), s) for s in range(1, a.seeds + 1) for g in a.gravity.split(",")
            for phi in a.phi.split(",")]
    with ThreadPoolExecutor(a.jobs) as pool:
        jobs = [pool.submit(run_one, a, g, phi, s, g in fill_only_g) for g, phi, s in keys]
        rows = [j.result() for j in jobs if j.result() is not None]
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump({"binary": a.binary, "count": a.count, "throat_length_m": a.throat_length_m, "set": a.set,
                   "runs": rows}, f, indent=1)
    print(f"{len(rows)} runs in {a.out}/summary.json")


def mean_se(v):
    v = [x for x in v if x is not None]
    if not v:
        return None, None, 0
    m = sum(v) / len(v)
    se = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1) / len(v)) if len(v) > 1 else float("nan")
    return m, se, len(v)


def cmd_equivalence(A, B):
    groups = sorted({(r["g"], r["phi"]) for r in A["runs"]})
    print(f"{'g [G]':>6} {'phi':>8} {'quantity':<34} {'A':>18} {'B':>18} {'B - A, 90 % interval':>30} "
          f"{'margin':>9} {'TOST p':>7} verdict")
    for g, phi in groups:
        ra = [r for r in A["runs"] if (r["g"], r["phi"]) == (g, phi)]
        rb = [r for r in B["runs"] if (r["g"], r["phi"]) == (g, phi)]
        if len(ra) < 2 or len(rb) < 2:
            continue
        for label, key, margin, relative in EQUIVALENCE_MARGINS:
            if key == "bond_mean" and phi == 0:
                continue
            if key == "flow_rate_per_s" and (phi != 0 or ra[0]["fill_only"]):
                continue
            va = [r[key] for r in ra if r[key] is not None]
            vb = [r[key] for r in rb if r[key] is not None]
            ma, sa, _ = mean_se(va)
            mb, sb, _ = mean_se(vb)
            m = margin * ma if relative else margin
            diff, (lo, hi), p = tost(va, vb, m)
            print(f"{g:>6g} {phi:>8g} {label:<34} {ma:>9.5g} ± {sa:<6.2g} {mb:>9.5g} ± {sb:<6.2g} "
                  f"{f'{diff:+.4g} [{lo:+.4g}, {hi:+.4g}]':>30} {m:>9.3g} {p:>7.3f} "
                  f"{'equivalent' if p < 0.05 else 'NOT shown equivalent'}  (n {len(va)}/{len(vb)})")
        if not ra[0]["fill_only"]:
            ka, kb = sum(r["status"] == "clogged" for r in ra), sum(r["status"] == "clogged" for r in rb)
            diff = kb / len(rb) - ka / len(ra)
            p = fisher_exact_p(ka, len(ra), kb, len(rb))
            ok = p > 0.05 and abs(diff) < 0.2
            print(f"{g:>6g} {phi:>8g} {'P(clog)':<34} {f'{ka}/{len(ra)}':>18} {f'{kb}/{len(rb)}':>18} {diff:>+30.3f} "
                  f"{0.2:>9.3g} {'':>7} Fisher p = {p:.3f}: {'passes' if ok else 'FAILS'}")
        fa, fb = mean_se([r["fill_particle_steps"] for r in ra])[0], mean_se([r["fill_particle_steps"] for r in rb])[0]
        print(f"{g:>6g} {phi:>8g} {'fill particle-steps, A / B':<34} {fa:>18.3g} {fb:>18.3g} {fa / fb:>30.2f}")


def cmd_compare(a):
    A = json.load(open(os.path.join(a.a, "summary.json")))
    B = json.load(open(os.path.join(a.b, "summary.json")))
    if a.equivalence:
        print(f"A = {a.a} ({A['binary']}), B = {a.b} ({B['binary']}); N = {A['count']}, "
              f"throat {A['throat_length_m'] * 1e3:g} mm; margins of docs/model.md §9")
        cmd_equivalence(A, B)
        return
    print(f"A = {a.a} ({A['binary']}), B = {a.b} ({B['binary']}); N = {A['count']}, throat {A['throat_length_m'] * 1e3:g} mm")
    groups = sorted({(r["g"], r["phi"]) for r in A["runs"]})
    print(f"{'g [G]':>6} {'phi':>6} {'quantity':<24} {'A':>20} {'B':>20} {'z':>6}")
    for g, phi in groups:
        ra = [r for r in A["runs"] if (r["g"], r["phi"]) == (g, phi)]
        rb = [r for r in B["runs"] if (r["g"], r["phi"]) == (g, phi)]
        if not ra or not rb:
            continue
        print(f"{g:>6g} {phi:>6g} {'runs (seeds)':<24} {len(ra):>20} {len(rb):>20}")
        quantities = [("packing fraction", "packing"), ("contacts per disk", "contacts")]
        if phi > 0:
            quantities.append(("ln Bo (per-run geo mean)", None))
        if not ra[0]["fill_only"]:
            quantities.append(("flow rate [1/s]", "flow_rate_per_s"))
        for label, key in quantities:
            if key is None:
                va = [math.log(r["bond_geomean"]) for r in ra if r["bond_geomean"]]
                vb = [math.log(r["bond_geomean"]) for r in rb if r["bond_geomean"]]
            else:
                va, vb = [r[key] for r in ra], [r[key] for r in rb]
            ma, sa, na = mean_se(va)
            mb, sb, nb = mean_se(vb)
            if ma is None or mb is None:
                print(f"{g:>6g} {phi:>6g} {label:<24} {'-':>20} {'-':>20}")
                continue
            z = (mb - ma) / math.sqrt(sa * sa + sb * sb) if sa and sb else float("nan")
            print(f"{g:>6g} {phi:>6g} {label:<24} {ma:>11.4g} ± {sa:<6.2g} {mb:>11.4g} ± {sb:<6.2g} {z:>6.2f}"
                  + (f"  (n {na}/{nb})" if (na, nb) != (len(ra), len(rb)) else ""))
        if phi > 0:  # pooled Bond histograms at plug removal: chi-square over bins with counts
            ca = np.sum([r["bond_counts"] for r in ra], axis=0).astype(float)
            cb = np.sum([r["bond_counts"] for r in rb], axis=0).astype(float)
            keep = (ca + cb) >= 10
            ta, tb = ca[keep].sum(), cb[keep].sum()
            expected_a = (ca[keep] + cb[keep]) * ta / (ta + tb)
            expected_b = (ca[keep] + cb[keep]) * tb / (ta + tb)
            chi2 = float(np.sum((ca[keep] - expected_a) ** 2 / expected_a + (cb[keep] - expected_b) ** 2 / expected_b))
            print(f"{g:>6g} {phi:>6g} {'Bo histogram chi2/dof':<24} {chi2:>11.1f} / {int(keep.sum()) - 1:<6d}"
                  "  (pooled neck samples; runs are not independent samples of disks, so read as a guide)")
        if not ra[0]["fill_only"]:
            ka, kb = sum(r["status"] == "clogged" for r in ra), sum(r["status"] == "clogged" for r in rb)
            p = (ka + kb) / (len(ra) + len(rb))
            se = math.sqrt(p * (1 - p) * (1 / len(ra) + 1 / len(rb))) if 0 < p < 1 else 0
            z = (kb / len(rb) - ka / len(ra)) / se if se else 0.0
            print(f"{g:>6g} {phi:>6g} {'clogged':<24} {f'{ka}/{len(ra)}':>20} {f'{kb}/{len(rb)}':>20} {z:>6.2f}")
        fa, fb = mean_se([r["fill_particle_steps"] for r in ra])[0], mean_se([r["fill_particle_steps"] for r in rb])[0]
        unsettled = sum(not r["fill_settled"] for r in ra), sum(not r["fill_settled"] for r in rb)
        print(f"{g:>6g} {phi:>6g} {'fill particle-steps':<24} {fa:>20.3g} {fb:>20.3g}   A/B = {fa / fb:.2f}"
              + (f"  (fills at their time cap: {unsettled[0]} / {unsettled[1]})" if any(unsettled) else ""))


def main():
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("--binary", default="build/clogmap")
    r.add_argument("--out", required=True)
    r.add_argument("--count", type=int, default=400)
    r.add_argument("--throat-length-m", type=float, default=0.002)
    r.add_argument("--seeds", type=int, default=16)
    r.add_argument("--gravity", default="1,0.05")
    r.add_argument("--phi", default="0,0.01")
    r.add_argument("--fill-only-gravity", default="0.05")
    r.add_argument("--jobs", type=int, default=2)
    r.add_argument("--set", action="append", default=[])
    r.add_argument("--existing-only", action="store_true", help="summarise the runs already in --out, start none")
    c = sub.add_parser("compare")
    c.add_argument("a")
    c.add_argument("b")
    c.add_argument("--equivalence", action="store_true", help="two one-sided tests against the margins of docs/model.md §9")
    a = ap.parse_args()
    cmd_run(a) if a.cmd == "run" else cmd_compare(a)


if __name__ == "__main__":
    main()
