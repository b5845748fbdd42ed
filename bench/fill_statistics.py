#!/usr/bin/env python3
"""bench/fill_statistics.py (issue 4 item 3): does the cheap fill change the packing?

Runs the same small hopper (fast preset, phi = 0, 1 G) over 16 seeds for several fill batch
sizes (fill.batch_fraction) and prints, per batch size, the mean and standard error of the
settled packing fraction and of the discharge rate, with the fill's cost (steps and
particle-steps). Two batch sizes agree when their means differ by less than ~2 combined
standard errors.

    bench/fill_statistics.py [--binary build/clogmap] [--count 400] [--throat-length-m 0.002]
                             [--seeds 16] [--batches 0.02,0.1,0.3] [--jobs 2]
"""
import argparse
import json
import math
import os
import subprocess
import tempfile
from concurrent.futures import ThreadPoolExecutor


def run_one(binary, count, throat, batch, seed, workdir):
    out = os.path.join(workdir, f"b{batch}_s{seed}.json")
    subprocess.run([binary, "run", "--set", f"particles.count={count}", "--set", f"hopper.throat_length_m={throat}",
                    "--set", f"fill.batch_fraction={batch}", "--seed", str(seed), "--out", out],
                   check=True, stderr=subprocess.DEVNULL)
    with open(out) as f:
        return json.load(f)


def mean_se(values):
    n = len(values)
    m = sum(values) / n
    var = sum((v - m) ** 2 for v in values) / (n - 1) if n > 1 else 0.0
    return m, math.sqrt(var / n)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--binary", default="build/clogmap")
    ap.add_argument("--count", type=int, default=400)
    ap.add_argument("--throat-length-m", type=float, default=0.002)
    ap.add_argument("--seeds", type=int, default=16)
    ap.add_argument("--batches", default="0.02,0.1,0.3")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    batches = [float(b) for b in a.batches.split(",")]
    with tempfile.TemporaryDirectory() as workdir, ThreadPoolExecutor(a.jobs) as pool:
        jobs = {(b, s): pool.submit(run_one, a.binary, a.count, a.throat_length_m, b, s, workdir)
                for b in batches for s in range(1, a.seeds + 1)}
        results = {key: job.result() for key, job in jobs.items()}
    print(f"N = {a.count}, {a.seeds} seeds per batch size, fast preset, phi = 0, 1 G, "
          f"throat {a.throat_length_m * 1e3:g} mm")
    print(f"{'batch_fraction':>14} {'packing':>16} {'rate [1/s]':>18} {'fill steps':>12}")
    for b in batches:
        runs = [results[(b, s)] for s in range(1, a.seeds + 1)]
        pack = mean_se([r["packing_fraction"] for r in runs])
        rate = mean_se([r["flow_rate_per_s"] for r in runs if r["flow_rate_per_s"] is not None])
        fill_steps = sum(r["fill_steps"] for r in runs) / len(runs)
        unsettled = sum(not r["fill_settled"] for r in runs)
        print(f"{b:>14} {pack[0]:>8.4f} ± {pack[1]:.4f} {rate[0]:>9.0f} ± {rate[1]:>5.0f} {fill_steps:>12.0f}"
              + (f"   ({unsettled} fills hit the time cap)" if unsettled else ""))


if __name__ == "__main__":
    main()
