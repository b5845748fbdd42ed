#!/usr/bin/env python3
"""Mutation check: does the test suite catch plausible one-line bugs?

Copies the working tree (tracked and untracked, not ignored files) to a scratch folder, builds
it once, then for each mutant below: applies its one-line edit, rebuilds, runs the tests most
likely to catch it (ctest -R), and if they all pass the whole ctest; prints `caught` (with the
first failing test) or `survived`, and restores the line. The working tree is never touched.

    tests/mutate.py                 # every mutant, scratch in the system's temporary folder
    tests/mutate.py --only taps     # mutants whose name contains "taps" (repeatable)
    tests/mutate.py --list

Exit status 1 if any mutant survived (or no longer applies: its line must occur exactly once,
so a mutant goes stale loudly when the code it targets changes). Takes 25-45 minutes on a
2-core machine; not part of CI.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

# name, file, the exact text (occurring once), its replacement, ctest -R regex to try first.
MUTANTS = [
    ("law: total_normal cap drops the dashpot", "engine/contact.hpp",
     ": std::fabs(normal);", ": std::fabs(elastic - pull_off);", "friction cap"),
    ("law: tangential damping doubled", "engine/contact.hpp",
     "const double eta_t = 0.5 * eta_n;", "const double eta_t = eta_n;", "cap|restitution|incline"),
    ("law: DMT pull-off factor halved", "engine/contact.hpp",
     "return 2.0 * std::numbers::pi * law.work_of_adhesion_N_per_m", "return std::numbers::pi * law.work_of_adhesion_N_per_m",
     "pull-off|normal force at rest"),
    ("observer: Bond number's DMT factor halved", "engine/observe.cpp",
     "into.add(3.0 * cohesion_", "into.add(1.5 * cohesion_", "Bond"),
    ("clog rule: half the disks must remain", "engine/discharge.cpp",
     "remaining_above_exit * 20 >= n_", "remaining_above_exit * 2 >= n_", "clogged|tau"),
    ("drain rule: 90 % instead of 95 %", "engine/discharge.cpp",
     "drained_count_((19 * n_particles + 19) / 20)", "drained_count_((18 * n_particles + 19) / 20)", "drained"),
    ("stop rule: tau from 2 inter-exit intervals, not 20", "engine/discharge.cpp",
     "std::max(0.1 * t_drain_s, 20.0 * mean_interval_s)", "std::max(0.1 * t_drain_s, 2.0 * mean_interval_s)", "tau"),
    ("taps: one tap fewer than unclog_taps", "engine/discharge.cpp",
     "if (taps_left_ == 0) return stop(RunStatus::clogged);", "if (taps_left_ <= 1) return stop(RunStatus::clogged);",
     "unclog_taps"),
    ("fill: settle threshold at standard gravity", "engine/fill.cpp",
     "settle_speed_factor * std::sqrt(g_ * mean_d)", "settle_speed_factor * std::sqrt(kStandardGravity * mean_d)",
     "fill|similar"),
    ("fill: a batch's flight time at standard gravity", "engine/fill.cpp",
     "min_flight_ = std::sqrt(2.0 * (band.top_m - band.bottom_m + 2.0 * r_max) / g_);",
     "min_flight_ = std::sqrt(2.0 * (band.top_m - band.bottom_m + 2.0 * r_max) / kStandardGravity);", "similar"),
    ("boundary: the precision rule made absolute", "sweep/boundary_stats.cpp",
     "*out.critical_hi / *out.critical_lo <= 1.0 + settings.relative_precision",
     "*out.critical_hi - *out.critical_lo <= settings.relative_precision", "boundary stats"),
    ("statistics: one-sided 95 % Wilson z", "sweep/aggregate.hpp",
     "kWilsonZ95 = 1.959963984540054;", "kWilsonZ95 = 1.6448536269514722;", "Wilson"),
    ("journal: checksum not checked", "sweep/journal.cpp",
     "if (crc32(body) != stored) return false;", "if (false && crc32(body) != stored) return false;", "journal"),
    ("aggregation: timeouts left out of P(clog)'s runs", "sweep/aggregate.hpp",
     "return drained + clogged + timeout + wall_stuck;", "return drained + clogged + wall_stuck;", "aggregate"),
    ("similarity: auto dt's collision at a fixed 1 m/s", "engine/material.cpp",
     "const double fall = std::sqrt(r / (2.0 * config.hopper.height_m));", "const double fall = std::sqrt(g * r);",
     "similar|scale|time scales"),
    ("similarity: exit checks every 1 us of simulated time", "engine/discharge.cpp",
     "return std::max(1, static_cast<int>(kCheckInterval * free_fall_time(sim, setup) / sim.dt()));",
     "return std::max(1, static_cast<int>(1e-6 / sim.dt()));", "similar|bit for bit"),
    ("similarity: speed samples every 2 ms", "engine/discharge.cpp",
     "sample_interval_s_(kSampleInterval * free_fall_time(sim, setup)),\n      steps_at_start_(sim.particle_steps()),",
     "sample_interval_s_(2e-3),\n      steps_at_start_(sim.particle_steps()),", "similar|bit for bit"),
    ("wall_stuck: any stop with the flow still is wall_stuck", "engine/discharge.cpp",
     "if (still && widest_open_gap_m(sim_.particles(), setup_.orifice_m) >= setup_.smallest_diameter_m)",
     "if (still)", "wall_stuck|misclassifies"),
    ("wall_stuck: a pile on sticky walls called clogged", "engine/discharge.cpp",
     "      return stop(RunStatus::wall_stuck);", "      {}", "wall_stuck"),
    ("wall_stuck: the open gap measured to the wall, not the last shadow", "engine/discharge.cpp",
     "  return std::max(widest, half - covered_to);", "  return std::max(widest, half);", "widest|wall_stuck"),
    ("size table: mass fractions over d^2, not d^3", "config/size_table.cpp",
     "fraction /= diameter * diameter * diameter;", "fraction /= diameter * diameter;", "mass-fraction table"),
    ("size table: any rising table ending at the whole looks cumulative", "config/size_table.cpp",
     "return sum > 1.1 * whole;", "return true;", "cumulative"),
    ("size table: cumulative rows not differenced", "config/size_table.cpp",
     "fraction = passing - below;", "fraction = passing;", "cumulative"),
    ("task ids: unclog_taps ignored", "sweep/tasks.cpp",
     '(*parent)[leaf] == key.default_value)', 'true)',
     "task id|tasks"),
    ("cost gate: a core-week read as ten", "sweep/cost.hpp",
     "inline constexpr double kConfirmTotal_s = 168.0 * 3600.0;", "inline constexpr double kConfirmTotal_s = 1680.0 * 3600.0;",
     "cost gate"),
    ("plausibility: a density in g/cm^3 passes unremarked", "config/plausibility.cpp",
     "if (rho < kImplausibleDensity_kg_m3)", "if (rho < 0)", "plausibility"),
]


def run(cmd, cwd, log, timeout=None):
    with open(log, "a") as out:
        out.write("\n$ " + " ".join(cmd) + "\n")
        out.flush()
        return subprocess.run(cmd, cwd=cwd, stdout=out, stderr=subprocess.STDOUT, timeout=timeout).returncode


def first_failure(log, since):
    """The first test ctest listed as failed in the log after byte `since`."""
    with open(log) as f:
        f.seek(since)
        text = f.read()
    failed = re.findall(r"\d+ - (.+?) \((?:Failed|Timeout|SEGFAULT|Subprocess aborted|Exception)", text)
    return failed[0].strip() if failed else "?"


def copy_tree(source, scratch):
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=source, check=True,
                           capture_output=True).stdout.decode().split("\0")
    src = os.path.join(scratch, "src")
    shutil.rmtree(src, ignore_errors=True)
    for f in filter(None, files):
        if (f.startswith("results/") and not f.startswith("results/law/")) or not os.path.isfile(os.path.join(source, f)):
            continue  # the science folders are data the tests do not read (the law file they do)
        os.makedirs(os.path.dirname(os.path.join(src, f)) or src, exist_ok=True)
        shutil.copy2(os.path.join(source, f), os.path.join(src, f))
    return src


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scratch", default=os.path.join(tempfile.gettempdir(), "clogmap-mutate"),
                    help="the scratch copy and its build (default: clogmap-mutate in the temporary folder)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--only", action="append", default=[],
                    help="run the mutants whose name contains this text (repeatable)")
    ap.add_argument("--list", action="store_true")
    args = ap.parse_args()
    chosen = [m for m in MUTANTS if not args.only or any(o in m[0] for o in args.only)]
    if args.list:
        for m in chosen:
            print(f"{m[0]}  ({m[1]})")
        return 0
    source = subprocess.run(["git", "rev-parse", "--show-toplevel"], cwd=os.path.dirname(os.path.abspath(__file__)),
                            check=True, capture_output=True, text=True).stdout.strip()
    os.makedirs(args.scratch, exist_ok=True)
    src = copy_tree(source, args.scratch)
    build = os.path.join(args.scratch, "build")
    log = os.path.join(args.scratch, "mutate.log")
    open(log, "w").close()
    for name, path, find, _, _ in chosen:
        count = open(os.path.join(src, path)).read().count(find)
        if count != 1:
            print(f"stale mutant '{name}': its text occurs {count} times in {path}", file=sys.stderr)
            return 1

    start = time.time()
    print(f"building the unmutated copy in {build} (log: {log})", flush=True)
    if run(["cmake", "-S", src, "-B", build, "-DCMAKE_BUILD_TYPE=Release"], src, log) != 0 or \
            run(["cmake", "--build", build, f"-j{args.jobs}", "--target", "clogmap_tests"], src, log) != 0:
        print("the unmutated copy does not build", file=sys.stderr)
        return 1
    survived = 0
    for name, path, find, replace, focus in chosen:
        t0 = time.time()
        file = os.path.join(src, path)
        original = open(file).read()
        open(file, "w").write(original.replace(find, replace))
        try:
            # The test binary and the clogmap binary it runs; the benchmarks are not rebuilt.
            if run(["cmake", "--build", build, f"-j{args.jobs}", "--target", "clogmap_tests"], src, log) != 0:
                verdict = "caught (does not build)"
            else:
                ctest = ["ctest", "--test-dir", build, f"-j{args.jobs}", "--output-on-failure"]
                since = os.path.getsize(log)
                if focus and run(ctest + ["-R", focus], src, log, timeout=1800) != 0:
                    verdict = f"caught by {first_failure(log, since)}"
                elif run(ctest + ["--stop-on-failure"], src, log, timeout=3600) != 0:
                    verdict = f"caught by {first_failure(log, since)}"
                else:
                    verdict = "SURVIVED"
                    survived += 1
        finally:
            open(file, "w").write(original)
            os.utime(file)  # newer than the mutated build: the next rebuild restores it
        print(f"{verdict:<60}  {name}  [{time.time() - t0:.0f} s]", flush=True)
    print(f"{len(chosen) - survived} of {len(chosen)} mutants caught, {survived} survived, "
          f"{(time.time() - start) / 60:.1f} min", flush=True)
    return 1 if survived else 0


if __name__ == "__main__":
    sys.exit(main())
