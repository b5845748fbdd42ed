#!/usr/bin/env python3
"""bench/grid_ledger.py: what a grid sweep would cost, projected from runs already made.

A grid such as the paper's Fig 10 or Fig 11 (gravity x cohesion, R repetitions) is projected
from the recorded runs of other sweeps with the same hopper and material (boundary searches
over cohesion at the same gravities, such as results/phi_c_of_g): each grid point takes the
mean cost ledger (fill / discharge / tail particle-steps) and wall time of the recorded runs at
its gravity whose cohesion is nearest to its own in log10 (all runs within --window decades of
the nearest; none further than --max-distance), times the repetitions. Runs come from `clogmap status DIR --runs`.

    bench/grid_ledger.py --binary build/clogmap --grid examples/fig10.json --grid examples/fig11.json \
        results/phi_c_of_g results/fig10_restitution

Prints, per gravity and in total, the projected particle-steps split into fill, discharge and
tail, the runs each projection rests on, and the projected CPU time (the runs' own wall times:
as loaded as the machine that ran them was).
"""
import argparse
import json
import math
import subprocess
from collections import defaultdict

LEDGER = ("fill_particle_steps", "discharge_particle_steps", "tail_particle_steps")


def recorded_runs(binary, folder):
    """(gravity_G, cohesion, row) for every run `clogmap status --runs` lists in folder."""
    out = subprocess.run([binary, "status", folder, "--runs"], check=True, capture_output=True, text=True).stdout
    lines = out.splitlines()
    header = lines[0].split("\t")
    spec = json.load(open(f"{folder}/spec.json"))
    runs = []
    for line in lines[1:]:
        row = dict(zip(header, line.split("\t")))
        g = float(row["gravity_G"]) if "gravity_G" in row else float(spec["base"].get("gravity_G", 1.0))
        if "material.cohesion_N_per_m" not in row:
            continue
        if any(row[k] == "-" for k in LEDGER + ("wall_time_s",)):
            continue
        runs.append((g, float(row["material.cohesion_N_per_m"]), row))
    return runs


def project(grid_spec, runs, window, max_distance, skip_missing):
    spec = json.load(open(grid_spec))
    reps = spec.get("repetitions", 1)
    per_g = defaultdict(lambda: {"fill": 0.0, "discharge": 0.0, "tail": 0.0, "cpu_s": 0.0, "points": 0, "basis": 0})
    for g in spec["grid"]["gravity_G"]:
        at_g = [(phi, row) for (rg, phi, row) in runs if math.isclose(rg, g, rel_tol=1e-9)]
        for phi in spec["grid"]["material.cohesion_N_per_m"]:
            distance = [abs(math.log10(p) - math.log10(phi)) for p, _ in at_g]
            nearest = min(distance, default=math.inf)
            if nearest > max_distance and skip_missing:
                per_g[g]["missing"] = per_g[g].get("missing", 0) + 1
                continue
            if nearest > max_distance:
                raise SystemExit(f"grid_ledger: no recorded run within {max_distance} decades of "
                                 f"cohesion {phi} N/m at gravity_G={g} for {grid_spec} (nearest {nearest:.2f})")
            basis = [row for (p, row), d in zip(at_g, distance) if d <= nearest + window]
            entry = per_g[g]
            for key, name in zip(LEDGER, ("fill", "discharge", "tail")):
                entry[name] += reps * sum(float(r[key]) for r in basis) / len(basis)
            entry["cpu_s"] += reps * sum(float(r["wall_time_s"]) for r in basis) / len(basis)
            entry["points"] += 1
            entry["basis"] += len(basis)
    return per_g, reps


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", default="build/clogmap")
    ap.add_argument("--grid", action="append", required=True, help="grid sweep spec (repeatable)")
    ap.add_argument("--window", type=float, default=0.25, help="decades beyond the nearest run's distance [1]")
    ap.add_argument("--max-distance", type=float, default=0.75,
                    help="refuse a grid point whose nearest recorded run is further than this [decades of cohesion]")
    ap.add_argument("--skip-missing", action="store_true",
                    help="leave out (and count) grid points with no run nearby instead of stopping")
    ap.add_argument("folders", nargs="+", help="sweep folders whose recorded runs are the basis")
    a = ap.parse_args()
    runs = [r for folder in a.folders for r in recorded_runs(a.binary, folder)]
    total = defaultdict(float)
    print("grid\tgravity_G\tpoints x reps\tbasis runs\tfill\tdischarge\ttail\tparticle-steps\tCPU h (runs' own wall)")
    for grid in a.grid:
        per_g, reps = project(grid, runs, a.window, a.max_distance, a.skip_missing)
        for g, e in sorted(per_g.items(), reverse=True):
            steps = e["fill"] + e["discharge"] + e["tail"]
            if steps == 0:
                print(f"{grid}\t{g}\t{e.get('missing', 0)} point(s) without a run nearby: not projected")
                continue
            if e.get("missing"):
                print(f"{grid}\t{g}\t{e['missing']} point(s) without a run nearby: left out below")
            print(f"{grid}\t{g}\t{e['points']} x {reps}\t{e['basis']}\t{e['fill'] / steps:.0%}\t"
                  f"{e['discharge'] / steps:.0%}\t{e['tail'] / steps:.0%}\t{steps:.3g}\t{e['cpu_s'] / 3600:.2f}")
            for k in ("fill", "discharge", "tail", "cpu_s"):
                total[k] += e[k]
    steps = total["fill"] + total["discharge"] + total["tail"]
    print(f"total\t\t\t\t{total['fill'] / steps:.0%}\t{total['discharge'] / steps:.0%}\t{total['tail'] / steps:.0%}"
          f"\t{steps:.3g}\t{total['cpu_s'] / 3600:.2f}")


if __name__ == "__main__":
    main()
