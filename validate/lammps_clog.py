#!/usr/bin/python3
"""Does LAMMPS, given the same filled hopper, reach the same clog outcome as clogmap?

usage: /usr/bin/python3 validate/lammps_clog.py run [--phi P ...] [--seed S ...] [--out DIR] [--set KEY=VALUE ...]
       /usr/bin/python3 validate/lammps_clog.py report [--out DIR]

At 1 G with the paper's parameters (fast preset, N = 1500, D = 1.75 mm, mu = 0.5, e = 0.7) and
phi in PHIS, each seed's hopper is filled by clogmap and discharged twice from the same state:
by `clogmap run` and by LAMMPS, from `clogmap export-lammps --walls per-segment --stop
clog-rules` (the script stops itself by clogmap's discharge rules, docs/model.md §4). One folder
per seed pair, DIR/phi_<phi>/seed_<seed>/, holds what each step wrote; a step whose output is
there is not rerun, so an interrupted campaign resumes where it stopped (a LAMMPS run cut short
restarts from plug removal: it has no checkpoint). Every step is logged to DIR/runs.log as
science/run.sh logs its calls (command, wall time, machine, exit status).

Steps of a pair: config.json; clogmap.json (`clogmap run`, with dumps at plug removal and at
the end); state.json (clogmap's plug-removal dump against the exported data file: the same
disks, positions and velocities, to the bit); lammps/ (in.clogmap, log.lammps.gz, exits.clogmap,
outcome.txt, final.dump.gz); lammps.json (LAMMPS's end state classified by clogmap's rules);
pair.json (both outcomes side by side). `report` prints and writes DIR/summary.md and
DIR/p_clog.png: per phi P(clog) in each code with 95 % Wilson intervals, Fisher's exact test of
their difference, and the seeds on which the codes disagree.

--set KEY=VALUE changes the run config (a smoke test: --set particles.count=200 --set
hopper.throat_length_m=0.004); a pair folder made with another config is refused.
Environment: CLOGMAP (binary, default build/clogmap), LMP (default lmp).
"""
import argparse
import gzip
import json
import math
import os
import resource
import shlex
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check import fisher_exact_p, wilson  # noqa: E402  (one implementation of each statistic)

PHIS = [1e-3, 3e-3, 1e-2]  # N/m: below, near and above clogmap's phi_c(1 G) ~ 2.7e-3
SEEDS = list(range(1, 9))
WHOLE_SEEDS = [1, 2]  # the whole protocol in LAMMPS (--whole): the first seeds of the pairs, to compare
BASE = {"preset": "fast", "particles": {"count": 1500}, "material": {"friction": 0.5, "restitution": 0.7},
        "hopper": {"orifice_m": 1.75e-3}, "gravity_G": 1.0}
# The paper's Fig 10 at 1 G (docs/model.md §6, results/README.md §1): flow at these phi, a clog at 0.5.
PAPER_FIG10_1G = {0.01: "flows", 0.05: "flows", 0.1: "flows", 0.5: "clogs"}
# P(clog) = clogged / (runs of these); `stalled` (LAMMPS only, see classify_lammps) is a timeout to be.
COUNTED = ("drained", "clogged", "timeout", "wall_stuck", "stalled")
DEFAULT_OUT = "results/validation/lammps_clog"
NICENESS = 15

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
CLOGMAP = os.environ.get("CLOGMAP", os.path.join(ROOT, "build", "clogmap"))
LMP = os.environ.get("LMP", "lmp")


def fail(message):
    print(f"lammps_clog: {message}", file=sys.stderr)
    sys.exit(2)


def machine():
    cpu = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")), "?")
    load = " ".join(open("/proc/loadavg").read().split()[:3])
    return f"{os.cpu_count()} cores, {cpu}, load {load}"


def log_step(out, command, wall_s, cpu_s, status):
    """One line per step in science/run.sh's runs.log format (plot/clogmap_plot.read_runs_log),
    its sixth field the step's CPU time: on a shared machine the wall time says little of the cost."""
    stamp = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    with open(os.path.join(out, "runs.log"), "a") as f:
        f.write(f"{stamp}\t{command}\t{wall_s:.0f} s wall\t{machine()}\t{status}\t{cpu_s:.0f} s CPU\n")


def run_step(out, argv, cwd=None, env=None):
    """Runs argv (at this process's niceness, NICENESS), logs it, returns {wall_s, cpu_s}; exits on failure with its stderr's last line."""
    start, before = time.time(), resource.getrusage(resource.RUSAGE_CHILDREN)
    proc = subprocess.run(argv, cwd=cwd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cost = {"wall_s": time.time() - start,
            "cpu_s": after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime}
    where = f"cd {shlex.quote(os.path.relpath(cwd))} && " if cwd else ""
    log_step(out, where + " ".join(shlex.quote(a) for a in argv), cost["wall_s"], cost["cpu_s"],
             f"exit {proc.returncode}")
    if proc.returncode != 0:
        last = (proc.stderr.strip().splitlines() or ["(no message)"])[-1]
        fail(f"{argv[0]} {argv[1] if len(argv) > 1 else ''} failed (exit {proc.returncode}): {last}")
    return cost


def write_json(path, value):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(value, f, indent=1)
        f.write("\n")
    os.replace(tmp, path)


def read_json(path):
    with open(path) as f:
        return json.load(f)


def gzip_file(path):
    with open(path, "rb") as src, gzip.open(path + ".gz", "wb") as dst:
        shutil.copyfileobj(src, dst)
    os.remove(path)


def set_key(config, key, text):
    """--set a.b=value into the config dict (value parsed as JSON when it is JSON)."""
    try:
        value = json.loads(text)
    except ValueError:
        value = text
    node = config
    parts = key.split(".")
    for part in parts[:-1]:
        node = node.setdefault(part, {})
    node[parts[-1]] = value


def run_config(phi, seed, sets):
    config = json.loads(json.dumps(BASE))
    config["material"]["cohesion_N_per_m"] = phi
    config["seed"] = seed
    for item in sets:
        key, sep, value = item.partition("=")
        if not sep or not key:
            fail(f"--set {item!r}: expected KEY=VALUE")
        set_key(config, key, value)
    return config


def read_dump(path):
    """Atoms of a LAMMPS text dump (gzipped when its name ends in .gz), by id: {id: {column: float}}."""
    with (gzip.open(path, "rt") if path.endswith(".gz") else open(path)) as f:
        lines = f.read().splitlines()
    head = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    columns = lines[head].split()[2:]
    atoms = {}
    for line in lines[head + 1:]:
        values = dict(zip(columns, map(float, line.split())))
        atoms[int(values["id"])] = values
    return atoms


def read_data_file(path):
    """Atoms (id type diameter density x y z) and Velocities of a LAMMPS data file, by id."""
    atoms, section = {}, None
    for line in open(path):
        words = line.split()
        if not words:
            continue
        if words[0] in ("Atoms", "Velocities"):
            section = words[0]
            continue
        if section == "Atoms":
            atoms[int(words[0])] = {"radius": 0.5 * float(words[2]), "x": float(words[4]), "y": float(words[5])}
        elif section == "Velocities":
            atoms[int(words[0])].update(vx=float(words[1]), vy=float(words[2]))
    return atoms


def same_state(dump_path, data_path):
    """Whether clogmap's plug-removal dump and the exported data file hold the same disks, exactly."""
    a, b = read_dump(dump_path), read_data_file(data_path)
    worst = {k: 0.0 for k in ("radius", "x", "y", "vx", "vy")}
    for i in set(a) & set(b):
        for k in worst:
            worst[k] = max(worst[k], abs(a[i][k] - b[i][k]))
    same = set(a) == set(b) and all(v == 0.0 for v in worst.values())
    return {"same": same, "disks_clogmap": len(a), "disks_export": len(b), "ids_equal": set(a) == set(b),
            "max_abs_difference": worst}


def widest_open_gap(disks, orifice_m):
    """engine::widest_open_gap_m: the widest strip within |x| < D/2 that no disk's shadow covers."""
    half = 0.5 * orifice_m
    shadows = sorted((max(x - r, -half), min(x + r, half)) for x, r in disks if max(x - r, -half) < min(x + r, half))
    widest, covered_to = 0.0, -half
    for lo, hi in shadows:
        widest = max(widest, lo - covered_to)
        covered_to = max(covered_to, hi)
    return max(widest, half - covered_to)


def read_outcome(path, text_keys=("stop",)):
    """The script's outcome.txt or fill.txt: one "key value" per line; numbers as floats but for text_keys."""
    outcome = {}
    for line in open(path):
        key, _, value = line.strip().partition(" ")
        if key:
            outcome[key] = value if key in text_keys else float(value)
    return outcome


def classify_lammps(lammps_dir):
    """LAMMPS's end state by clogmap's rules (docs/model.md §4). The script decided drained and
    timeout itself; a stop at rest is `wall_stuck` if an open gap >= d_min crosses the orifice
    (disks below the removal line, which clogmap would have removed, left out), else `clogged`
    if >= 5 % of N remain above the exit, else `stalled`: clogmap would run on to its time cap
    (counted as not clogged, like `timeout`)."""
    o = read_outcome(os.path.join(lammps_dir, "outcome.txt"))
    result = {"stop": o["stop"], "discharged": int(o["exits"]), "time_s": o["time_s"],
              "t_first_exit_s": o["t_first_s"] if o["exits"] > 0 else None,
              "t_last_exit_s": o["t_last_s"] if o["exits"] > 0 else None, "tau_s": o["tau_s"],
              "n_above_exit": int(o["n_above_exit"]), "check_s": o["check_s"]}
    if o["stop"] == "at_rest":
        dump = os.path.join(lammps_dir, "final.dump")
        atoms = read_dump(dump if os.path.exists(dump) else dump + ".gz")
        disks = [(a["x"], a["radius"]) for a in atoms.values() if a["y"] >= o["y_removal_m"]]
        gap = widest_open_gap(disks, o["orifice_m"])
        result["widest_open_gap_m"] = gap
        if gap >= o["d_min_m"]:
            result["status"] = "wall_stuck"
        elif o["n_above_exit"] * 20 >= o["n_total"]:
            result["status"] = "clogged"
        else:
            result["status"] = "stalled"
    else:
        result["status"] = o["stop"]
    if result["status"] == "clogged":
        result["clog_time_s"] = result["t_last_exit_s"] or 0.0
    return result


def claim_folder(folder, config):
    """The folder's run config: written on first use; a folder made with another is refused, so
    that a resumed campaign never mixes two configs."""
    config_path = os.path.join(folder, "config.json")
    if os.path.exists(config_path):
        if read_json(config_path) != config:
            fail(f"{config_path}: made with another config (other --set?): use another --out")
    else:
        write_json(config_path, config)
    return config


def run_pair(out, phi, seed, sets):
    folder = os.path.join(out, f"phi_{phi:g}", f"seed_{seed}")
    os.makedirs(folder, exist_ok=True)
    config = claim_folder(folder, run_config(phi, seed, sets))
    if os.path.exists(os.path.join(folder, "pair.json")):
        return read_json(os.path.join(folder, "pair.json"))
    rel = os.path.relpath(folder)
    snapshots = os.path.join(folder, "clogmap_snapshots")
    lammps_dir = os.path.join(folder, "lammps")
    # Each step's {wall_s, cpu_s}, kept as it ends, so that a resumed pair still has them all.
    cost_path = os.path.join(folder, "cost.json")
    cost = read_json(cost_path) if os.path.exists(cost_path) else {}

    def timed(step, argv, **kwargs):
        cost[step] = run_step(out, argv, **kwargs)
        write_json(cost_path, cost)

    clogmap_json = os.path.join(folder, "clogmap.json")
    if not os.path.exists(clogmap_json):
        if os.path.exists(snapshots):
            shutil.rmtree(snapshots)
        timed("clogmap_run", [CLOGMAP, "run", os.path.join(rel, "config.json"), "--out", clogmap_json + ".tmp",
                              "--snapshot-dir", snapshots])
        os.replace(clogmap_json + ".tmp", clogmap_json)
    state_json = os.path.join(folder, "state.json")
    outcome = os.path.join(lammps_dir, "outcome.txt")
    if not os.path.exists(outcome):
        if not os.path.exists(os.path.join(lammps_dir, "data.clogmap")):
            timed("export", [CLOGMAP, "export-lammps", os.path.join(rel, "config.json"), "--out", lammps_dir,
                             "--walls", "per-segment", "--stop", "clog-rules"])
        if not os.path.exists(state_json):
            write_json(state_json, same_state(os.path.join(snapshots, "plug_removal.lammpstrj"),
                                              os.path.join(lammps_dir, "data.clogmap")))
        env = dict(os.environ, OMP_NUM_THREADS="1")
        timed("lammps", [LMP, "-in", "in.clogmap", "-log", "log.lammps", "-screen", "none"], cwd=lammps_dir, env=env)
    lammps = classify_lammps(lammps_dir)
    write_json(os.path.join(folder, "lammps.json"), lammps)
    for name in ("log.lammps", "final.dump"):
        path = os.path.join(lammps_dir, name)
        if os.path.exists(path):
            gzip_file(path)
    # The data file is export-lammps' output for config.json, rewritten at will; clogmap's
    # plug-removal dump is the same state (state.json); its end dump is kept for rendering.
    for path in (os.path.join(lammps_dir, "data.clogmap"), os.path.join(snapshots, "plug_removal.lammpstrj")):
        if os.path.exists(path):
            os.remove(path)
    for name in os.listdir(snapshots) if os.path.isdir(snapshots) else []:
        if name.endswith(".lammpstrj"):
            gzip_file(os.path.join(snapshots, name))
    c = read_json(clogmap_json)
    pair = {"phi_N_per_m": phi, "seed": seed, "config": config, "same_state": read_json(state_json)["same"],
            "clogmap": {"status": c["status"], "discharged": c["discharged"], "clog_time_s": c.get("clog_time_s"),
                        "sim_time_s": c.get("sim_time_s"), "wall_time_s": c.get("wall_time_s")},
            "lammps": {k: lammps.get(k) for k in ("status", "discharged", "clog_time_s", "time_s")},
            "cost": cost}
    write_json(os.path.join(folder, "pair.json"), pair)
    return pair


def run_whole(out, phi, seed, sets):
    """The whole protocol in LAMMPS: it pours clogmap's fill batches itself (export-lammps --fill
    lammps), removes the plug and discharges by the same stop rules. One folder per seed,
    DIR/whole/phi_<phi>/seed_<seed>/, steps skipped when their output is there, as run_pair."""
    folder = os.path.join(out, "whole", f"phi_{phi:g}", f"seed_{seed}")
    os.makedirs(folder, exist_ok=True)
    config = claim_folder(folder, run_config(phi, seed, sets))
    if os.path.exists(os.path.join(folder, "whole.json")):
        return read_json(os.path.join(folder, "whole.json"))
    lammps_dir = os.path.join(folder, "lammps")
    cost_path = os.path.join(folder, "cost.json")
    cost = read_json(cost_path) if os.path.exists(cost_path) else {}
    if not os.path.exists(os.path.join(lammps_dir, "outcome.txt")):
        if not os.path.exists(os.path.join(lammps_dir, "in.clogmap")):
            cost["export"] = run_step(out, [CLOGMAP, "export-lammps", os.path.join(os.path.relpath(folder), "config.json"),
                                            "--out", lammps_dir, "--walls", "per-segment", "--stop", "clog-rules",
                                            "--fill", "lammps"])
            write_json(cost_path, cost)
        cost["lammps"] = run_step(out, [LMP, "-in", "in.clogmap", "-log", "log.lammps", "-screen", "none"],
                                  cwd=lammps_dir, env=dict(os.environ, OMP_NUM_THREADS="1"))
        write_json(cost_path, cost)
    lammps = classify_lammps(lammps_dir)
    fill = read_outcome(os.path.join(lammps_dir, "fill.txt"), text_keys=("fill_end",))
    for name in os.listdir(lammps_dir):
        if name.endswith(".data") or name == "data.clogmap":
            os.remove(os.path.join(lammps_dir, name))  # export-lammps' output for config.json, rewritten at will
        elif name in ("log.lammps", "final.dump", "plug_removal.dump"):
            gzip_file(os.path.join(lammps_dir, name))
    whole = {"phi_N_per_m": phi, "seed": seed, "config": config, "fill": fill,
             "lammps": {k: lammps.get(k) for k in ("status", "discharged", "clog_time_s", "time_s")}, "cost": cost}
    write_json(os.path.join(folder, "whole.json"), whole)
    return whole


def load_pairs(out):
    pairs = []
    for phi_dir in sorted(os.listdir(out)) if os.path.isdir(out) else []:
        if not phi_dir.startswith("phi_"):
            continue
        for seed_dir in os.listdir(os.path.join(out, phi_dir)):
            path = os.path.join(out, phi_dir, seed_dir, "pair.json")
            if os.path.exists(path):
                pairs.append(read_json(path))
    return sorted(pairs, key=lambda p: (p["phi_N_per_m"], p["seed"]))


def load_whole(out):
    root = os.path.join(out, "whole")
    runs = []
    for phi_dir in sorted(os.listdir(root)) if os.path.isdir(root) else []:
        for seed_dir in os.listdir(os.path.join(root, phi_dir)):
            path = os.path.join(root, phi_dir, seed_dir, "whole.json")
            if os.path.exists(path):
                runs.append(read_json(path))
    return sorted(runs, key=lambda r: (r["phi_N_per_m"], r["seed"]))


def mcnemar_exact_p(b, c):
    """Two-sided exact McNemar test: of the b + c seeds where the codes disagree, is the split
    b:c more uneven than a fair coin gives? (The pairs share their filled state, so this paired
    test is sharper than Fisher's, which treats the two codes' runs as independent samples.)"""
    n = b + c
    if n == 0:
        return 1.0
    tail = sum(math.comb(n, k) for k in range(0, min(b, c) + 1)) / 2 ** n
    return min(1.0, 2 * tail)


def per_phi(pairs):
    """{phi: {code: (clogged, counted)}, fisher_p, mcnemar_p, disagree: [seeds]} over finished pairs."""
    table = {}
    for phi in sorted({p["phi_N_per_m"] for p in pairs}):
        at = [p for p in pairs if p["phi_N_per_m"] == phi]
        row = {"pairs": len(at)}
        for code in ("clogmap", "lammps"):
            counted = [p for p in at if p[code]["status"] in COUNTED]
            row[code] = (sum(p[code]["status"] == "clogged" for p in counted), len(counted))
        row["fisher_p"] = fisher_exact_p(*row["clogmap"], *row["lammps"])
        both = [p for p in at if p["clogmap"]["status"] in COUNTED and p["lammps"]["status"] in COUNTED]
        b = sum(p["clogmap"]["status"] == "clogged" and p["lammps"]["status"] != "clogged" for p in both)
        c = sum(p["clogmap"]["status"] != "clogged" and p["lammps"]["status"] == "clogged" for p in both)
        row["mcnemar_p"] = mcnemar_exact_p(b, c)
        row["disagree"] = [p["seed"] for p in at if (p["clogmap"]["status"] == "clogged") !=
                           (p["lammps"]["status"] == "clogged")]
        table[phi] = row
    return table


def fmt_time(t):
    return "-" if t is None else f"{t * 1e3:.1f} ms"


def fmt_cpu(step):
    return "-" if not step else f"{step['cpu_s']:.0f} s"


def report_text(pairs, whole):
    lines = ["Per seed pair (same filled state; clog time = the last exit before the clog; ended at = when the run",
             "stopped, from plug removal):", "",
             "| phi [N/m] | seed | same state | clogmap | out | clog time | ended at | LAMMPS | out | clog time | ended at "
             "| CPU: clogmap run / export (a fill) / LAMMPS |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for p in pairs:
        c, lm = p["clogmap"], p["lammps"]
        cost = p.get("cost", {})
        lines.append(f"| {p['phi_N_per_m']:g} | {p['seed']} | {'yes' if p['same_state'] else 'NO'} | {c['status']} | "
                     f"{c['discharged']} | {fmt_time(c['clog_time_s'])} | {fmt_time(c['sim_time_s'])} | {lm['status']} | "
                     f"{lm['discharged']} | {fmt_time(lm.get('clog_time_s'))} | {fmt_time(lm['time_s'])} | "
                     f"{fmt_cpu(cost.get('clogmap_run'))} / {fmt_cpu(cost.get('export'))} / {fmt_cpu(cost.get('lammps'))} |")
    lines += ["", "Per phi: P(clog) = clogged / (drained + clogged + timeout + wall_stuck + stalled), 95 % Wilson interval;",
              "Fisher's exact test of the two proportions, exact McNemar on the paired seeds:", "",
              "| phi [N/m] | pairs | clogmap P(clog) | LAMMPS P(clog) | Fisher p | McNemar p | seeds that disagree |",
              "| --- | --- | --- | --- | --- | --- | --- |"]
    for phi, row in per_phi(pairs).items():
        cells = []
        for code in ("clogmap", "lammps"):
            k, n = row[code]
            lo, hi = wilson(k, n)
            cells.append(f"{k}/{n} [{lo:.2f}, {hi:.2f}]")
        lines.append(f"| {phi:g} | {row['pairs']} | {cells[0]} | {cells[1]} | {row['fisher_p']:.3f} | "
                     f"{row['mcnemar_p']:.3f} | {', '.join(map(str, row['disagree'])) or 'none'} |")
    if whole:
        by_seed = {(p["phi_N_per_m"], p["seed"]): p for p in pairs}
        lines += ["", "The whole protocol in LAMMPS (it pours clogmap's batches, settles, removes the plug), beside the",
                  "same seed's pair:", "",
                  "| phi [N/m] | seed | LAMMPS fill | pile top | LAMMPS whole | out | clog time | pair: clogmap / LAMMPS | CPU |",
                  "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
        for r in whole:
            p = by_seed.get((r["phi_N_per_m"], r["seed"]))
            pair = f"{p['clogmap']['status']} / {p['lammps']['status']}" if p else "not run"
            lines.append(f"| {r['phi_N_per_m']:g} | {r['seed']} | {r['fill']['fill_end']} after {r['fill']['fill_time_s']:.3f} s "
                         f"| {r['fill']['pile_top_m'] * 1e3:.2f} mm | {r['lammps']['status']} | {r['lammps']['discharged']} | "
                         f"{fmt_time(r['lammps'].get('clog_time_s'))} | {pair} | {fmt_cpu(r['cost'].get('lammps'))} |")
    return "\n".join(lines) + "\n"


def draw(pairs, whole, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    table = per_phi(pairs)
    for code, marker, shift, label in (("clogmap", "o", 0.96, "clogmap"), ("lammps", "s", 1.04, "LAMMPS (same filled state)")):
        phis = [phi for phi in table if table[phi][code][1] > 0]
        probs = [table[phi][code][0] / table[phi][code][1] for phi in phis]
        bounds = [wilson(*table[phi][code]) for phi in phis]
        ax.errorbar([phi * shift for phi in phis], probs,
                    yerr=[[p - lo for p, (lo, _) in zip(probs, bounds)], [hi - p for p, (_, hi) in zip(probs, bounds)]],
                    marker=marker, capsize=3, linestyle="none", label=label)
    if whole:
        phis = sorted({r["phi_N_per_m"] for r in whole})
        counts = [[sum(r["lammps"]["status"] == "clogged" for r in whole if r["phi_N_per_m"] == phi),
                   sum(r["lammps"]["status"] in COUNTED for r in whole if r["phi_N_per_m"] == phi)] for phi in phis]
        keep = [(phi, k / n) for phi, (k, n) in zip(phis, counts) if n > 0]
        ax.plot([phi * 1.12 for phi, _ in keep], [prob for _, prob in keep], marker="D", linestyle="none", mfc="none",
                label="LAMMPS, whole protocol (its own pour; few seeds)")
    for phi, verdict in PAPER_FIG10_1G.items():
        ax.plot([phi], [1.0 if verdict == "clogs" else 0.0], marker="*", markersize=13, color="tab:red",
                linestyle="none", label="paper Fig 10, 1 G (flows: 0, clogs: 1)" if phi == 0.01 else None)
    ax.set_xscale("log")
    ax.set_xlim(5e-4, 1.0)
    ax.set_ylim(-0.05, 1.05)
    ax.set_xlabel("φ [N/m]")
    ax.set_ylabel("P(clog), 95 % Wilson interval")
    config = pairs[0]["config"]
    ax.set_title(f"Clog probability at {config.get('gravity_G', 1):g} G: clogmap and LAMMPS from the same filled "
                 f"hopper\n{config['preset']} preset, N = {config['particles']['count']}, "
                 f"D = {config['hopper']['orifice_m'] * 1e3:g} mm, μ = {config['material']['friction']:g}, "
                 f"e = {config['material']['restitution']:g}; pairs per φ: "
                 + ", ".join(f"{phi:g}: {row['pairs']}" for phi, row in table.items()), fontsize=9)
    ax.legend(fontsize=8, loc="center right")
    # What ran: the CPU time of every step recorded with the runs, and the machine of the last step.
    cpu = sum(step["cpu_s"] for r in pairs + whole for step in r.get("cost", {}).values())
    log = os.path.join(os.path.dirname(path), "runs.log")
    where = open(log).read().splitlines()[-1].split("\t")[3].split(", load")[0] if os.path.exists(log) else "?"
    fig.text(0.01, 0.01, f"validate/lammps_clog.py: {len(pairs)} seed pairs, {len(whole)} whole-protocol runs, "
             f"{cpu / 3600:.2f} CPU-hours recorded, on {where}", fontsize=6)
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def report(out, echo=True):
    """DIR/summary.md and DIR/p_clog.png from the finished pairs (printed too with echo); returns the pairs."""
    pairs, whole = load_pairs(out), load_whole(out)
    text = report_text(pairs, whole)
    if echo:
        print(text, end="")
    with open(os.path.join(out, "summary.md"), "w") as f:
        f.write(text)
    if pairs:
        draw(pairs, whole, os.path.join(out, "p_clog.png"))
    return pairs


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("action", choices=["run", "report"])
    parser.add_argument("--phi", type=float, action="append", help=f"cohesion [N/m] (default: {PHIS})")
    parser.add_argument("--seed", type=int, action="append", help=f"seeds (default: {SEEDS[0]}-{SEEDS[-1]})")
    parser.add_argument("--out", default=DEFAULT_OUT)
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--whole", action="store_true",
                        help="the whole protocol in LAMMPS (it pours and settles the pile itself) instead of the pairs")
    args = parser.parse_args()
    # Long CPU-bound runs on a shared machine: every step at niceness NICENESS (not added to the
    # caller's, as `nice -n` in front of each step would be).
    os.nice(max(0, NICENESS - os.nice(0)))
    os.makedirs(args.out, exist_ok=True)
    if args.action == "run":
        if not os.path.exists(CLOGMAP):
            fail(f"CLOGMAP={CLOGMAP}: no such binary (build the clogmap target)")
        if shutil.which(LMP) is None:
            fail(f"LMP={LMP}: not found (apt-get install lammps)")
        for phi in args.phi or PHIS:
            for seed in args.seed or (WHOLE_SEEDS if args.whole else SEEDS):
                if args.whole:
                    whole = run_whole(args.out, phi, seed, args.set)
                    print(f"phi {phi:g} seed {seed}, whole protocol in LAMMPS: fill {whole['fill']['fill_end']}, "
                          f"{whole['lammps']['status']} ({whole['lammps']['discharged']} out)", flush=True)
                    continue
                pair = run_pair(args.out, phi, seed, args.set)
                print(f"phi {phi:g} seed {seed}: clogmap {pair['clogmap']['status']} ({pair['clogmap']['discharged']} out), "
                      f"LAMMPS {pair['lammps']['status']} ({pair['lammps']['discharged']} out)", flush=True)
    report(args.out)


if __name__ == "__main__":
    main()
