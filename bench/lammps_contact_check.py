#!/usr/bin/python3
"""Cross-check of clogmap's contact law against LAMMPS (needs `lmp` and a built `clogmap`).

Not part of CI. Two R = 0.05 mm disks (and one disk on a flat wall), head-on, no gravity,
the docs/model.md §2 moduli (K_n = 43.556 MPa, K_t = 54.444 MPa from E = 60 MPa, nu = 2/7):

  1. gran/hertz/history, gamma_n = 3.081e11 1/(m s): LAMMPS's measured restitution at
     0.01/0.1/1 m/s vs `clogmap contact ... --set damping.mode=lammps_hertz_history
     --set damping.gamma_n_per_m_s=3.081e11` (docs/model.md §2 reference: e = 0.643/0.500/0.334).
  2. The mappings export-lammps relies on, at 0.1 m/s: pair granular dmt + viscoelastic (same
     law as 1), pair granular tsuji with the coefficient that reproduces clogmap's exact
     alpha(e) (restitution mode, e = 0.5), and the same three against a wall, where fix
     wall/gran granular needs E/(1+nu) (see config/lammps_export.cpp).
  3. DMT cohesion (phi = 0.005 N/m, LAMMPS dmt gamma = phi/2), disk-disk and disk-wall.
  4. Oblique disk-disk impacts (tangential law and Coulomb cap), each LAMMPS case run 5 times.
  5. JKR (material.cohesion_model=jkr, phi = 0.05 N/m; LAMMPS pair granular jkr, gamma = phi/2):
     two disks pulled apart from the zero-load overlap, quasi-statically, no damping: the
     strongest pull (3 pi gamma R_eff) and the separation beyond 2 R where the contact breaks
     (the pull-off distance). clogmap's side is build/bench_contact_probe pull-off.
  6. Rolling resistance (material.rolling_resistance=sds; LAMMPS rolling sds): a disk rolling on
     a floor under gravity, its deceleration once the rolling cap binds ((5/7) mu_roll g).
     clogmap's side is build/bench_contact_probe rolling.

Both sides integrate at the same dt (clogmap's, t_c/200). Contact times are counted in steps.

usage: bench/lammps_contact_check.py [--clogmap PATH] [--probe PATH] [--lmp PATH] [--keep DIR]
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

E, NU, RHO, R = 60e6, 2.0 / 7.0, 400.0, 5e-5
G_S = E / (2 * (1 + NU))
K_N = 4 * G_S / (3 * (1 - NU))
K_T = 4 * G_S / (2 - NU)
GAMMA_N = 3.081e11
MU = 0.5
REFERENCE = {0.01: 0.643, 0.1: 0.500, 1.0: 0.334}  # docs/model.md §2, measured in LAMMPS


def lammps_tsuji_alpha(c):
    return (1.2728 - 4.2783 * c + 11.087 * c**2 - 22.348 * c**3 + 27.467 * c**4
            - 18.022 * c**5 + 4.8218 * c**6)


def tsuji_coefficient(alpha):
    lo, hi = 0.0, 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if lammps_tsuji_alpha(mid) > alpha:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def clogmap_contact(binary, speed, wall, sets):
    cmd = [binary, "contact", "--r1", repr(R), "--speed", repr(speed)]
    cmd += ["--wall"] if wall else ["--r2", repr(R)]
    for s in sets:
        cmd += ["--set", s]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


LAMMPS_HEADER = """units si
dimension 2
atom_style sphere
atom_modify map array
boundary f f p
newton off
comm_modify vel yes
region box block -0.001 0.001 -0.001 0.001 -0.5 0.5
create_box 1 box
"""


def run_lammps(lmp, workdir, name, script):
    path = os.path.join(workdir, f"in.{name}")
    with open(path, "w") as f:
        f.write(script)
    log = os.path.join(workdir, f"log.{name}")
    run = subprocess.run([lmp, "-in", path, "-log", log, "-screen", "none"], cwd=workdir,
                         capture_output=True, text=True)
    if run.returncode != 0:
        raise RuntimeError(f"LAMMPS failed on {path} ({run.stderr.strip()})")
    return log


def lammps_result(lmp, workdir, name, script):
    """Runs `script` and returns the fields of its line `RESULT ...` (numbers)."""
    log = run_lammps(lmp, workdir, name, script)
    with open(log) as f:
        for line in f:
            if line.startswith("RESULT"):
                return [float(x) for x in line.split()[1:]]
    raise RuntimeError(f"no RESULT in {log}")


def lammps_collision(lmp, workdir, name, speed, wall, dt, pair_lines, wall_fix, t_contact):
    """Head-on collision along x; returns (restitution, contact time)."""
    gap = 1e-10  # start just apart: the approach takes no time worth counting
    steps = int(math.ceil((3.0 * t_contact + gap / speed) / dt))
    if wall:
        atoms = f"create_atoms 1 single {R + gap!r} 0 0\n"
        velocity = f"velocity all set {-speed!r} 0 0\n"
        gap_var = f"variable gap equal x[1]-{R!r}\n"
        vout = "vx[1]"
        walls = ("region solid block -0.0005 0 -0.0005 0.0005 -0.01 0.01 side out units box\n"
                 "region far block 0.0008 0.0009 0.0008 0.0009 -0.01 0.01 side out units box\n"
                 "region outside intersect 2 solid far\n"
                 f"{wall_fix} region outside\n")
    else:
        atoms = (f"create_atoms 1 single {-(R + gap / 2)!r} 0 0\n"
                 f"create_atoms 1 single {R + gap / 2!r} 0 0\n")
        velocity = (f"group a id 1\ngroup b id 2\nvelocity a set {speed / 2!r} 0 0\n"
                    f"velocity b set {-speed / 2!r} 0 0\n")
        gap_var = f"variable gap equal x[2]-x[1]-{2 * R!r}\n"
        vout = "(vx[2]-vx[1])"
        walls = ""
    script = LAMMPS_HEADER + f"""{atoms}set atom * diameter {2 * R!r} density {RHO!r}
{velocity}{pair_lines}
neighbor 1e-5 bin
neigh_modify delay 0 every 1 check yes
{walls}fix integrate all nve/sphere
fix twod all enforce2d
timestep {dt!r}
{gap_var}variable touching equal v_gap<0
fix contact all ave/time 1 {steps} {steps} v_touching
thermo {steps}
run {steps}
print "RESULT $({vout}:%.15g) $(f_contact:%.15g)"
"""
    v_out, fraction = lammps_result(lmp, workdir, name, script)
    return v_out / speed, fraction * steps * dt


def lammps_oblique(lmp, workdir, name, speed, angle_deg, dt, pair_lines, t_contact):
    """Oblique disk-disk impact in clogmap's own geometry (engine/collision.cpp): disk 1 above
    disk 2, n = +y, approach speed split by momentum (equal disks: halves). Returns (e, ratio of
    the contact-point tangential velocity out/in, omega of disk 1)."""
    a = math.radians(angle_deg)
    vn, vt = -speed * math.cos(a), speed * math.sin(a)
    gap = 1e-10
    steps = int(math.ceil((3.0 * t_contact) / dt))
    script = LAMMPS_HEADER + f"""create_atoms 1 single 0 {2 * R + gap!r} 0
create_atoms 1 single 0 0 0
set atom * diameter {2 * R!r} density {RHO!r}
group a id 1
group b id 2
velocity a set {vt / 2!r} {vn / 2!r} 0
velocity b set {-vt / 2!r} {-vn / 2!r} 0
{pair_lines}
neighbor 1e-5 bin
neigh_modify delay 0 every 1 check yes
fix integrate all nve/sphere
fix twod all enforce2d
timestep {dt!r}
compute spin all property/atom omegaz
variable w1 equal c_spin[1]
variable w2 equal c_spin[2]
thermo_style custom step v_w1 v_w2
thermo {steps}
run {steps}
print "RESULT $((vy[1]-vy[2]):%.15g) $((vx[1]-vx[2]+v_w1*{R!r}+v_w2*{R!r}):%.15g) $(v_w1:%.15g)"
"""
    vn_out, vt_out, w1 = lammps_result(lmp, workdir, name, script)
    return -vn_out / vn, vt_out / vt, w1


def lammps_pull_off(lmp, workdir, phi, speed, dt, start_overlap, travel):
    """Two disks, JKR without damping: disk 2 moved along +x at `speed` (fix move) from overlap
    `start_overlap` over `travel`. Returns (strongest pull on disk 1, gap at the break)."""
    steps = int(math.ceil(travel / speed / dt))
    every = max(1, steps // 20000)
    table = os.path.join(workdir, "pull_off.txt")
    script = LAMMPS_HEADER + f"""create_atoms 1 single 0 0 0
create_atoms 1 single {2 * R - start_overlap!r} 0 0
set atom * diameter {2 * R!r} density {RHO!r}
group a id 1
group b id 2
pair_style granular
pair_coeff * * jkr {E!r} 0 {NU!r} {phi / 2!r} tangential mindlin {K_T!r} 0.5 {MU!r} damping viscoelastic
neighbor 1e-5 bin
neigh_modify delay 0 every 1 check yes
fix hold a move linear 0 0 0
fix pull b move linear {speed!r} 0 0
fix twod all enforce2d
timestep {dt!r}
variable gap equal x[2]-x[1]-{2 * R!r}
variable pull equal fx[1]
fix out all print {every} "${{gap}} ${{pull}}" file {table} screen no
run {steps}
"""
    run_lammps(lmp, workdir, "pull_off", script)
    strongest, broke = 0.0, None
    with open(table) as f:
        for line in f:
            if line.startswith("#"):
                continue
            gap, pull = (float(x) for x in line.split())
            if pull == 0.0 and gap > 0 and strongest > 0:
                broke = gap
                break
            strongest = max(strongest, pull)
    return strongest, broke


def lammps_rolling(lmp, workdir, v0, dt, overlap, steps1, steps2, k_roll, gamma_roll, mu_roll, coeff):
    """A disk on a floor (y = 0) under 9.8 m/s^2, rolling at v0 from its static overlap; pair
    granular dmt (phi = 0: the cap K_n a delta) + mindlin + tsuji, rolling sds. Returns the
    speed after steps1 and after steps1 + steps2 steps."""
    wall = (f"granular dmt {E / (1 + NU)!r} {coeff!r} {NU!r} 0 tangential mindlin {K_T!r} 0.5 {MU!r} "
            f"damping tsuji rolling sds {k_roll!r} {gamma_roll!r} {mu_roll!r}")
    script = LAMMPS_HEADER + f"""create_atoms 1 single 0 {R - overlap!r} 0
set atom * diameter {2 * R!r} density {RHO!r}
velocity all set {v0!r} 0 0
set atom 1 omega 0 0 {-v0 / R!r}
pair_style granular
pair_coeff * * dmt {E!r} {coeff!r} {NU!r} 0 tangential mindlin {K_T!r} 0.5 {MU!r} damping tsuji rolling sds {k_roll!r} {gamma_roll!r} {mu_roll!r}
neighbor 1e-5 bin
neigh_modify delay 0 every 1 check yes
region floor block -0.001 0.001 -0.001 0 -0.01 0.01 side out units box
fix wall all wall/gran/region {wall} region floor
fix integrate all nve/sphere
fix twod all enforce2d
fix gravity all gravity 9.8 vector 0 -1 0
timestep {dt!r}
run {steps1}
print "V1 $(vx[1]:%.15g)"
run {steps2}
print "V2 $(vx[1]:%.15g)"
"""
    log = run_lammps(lmp, workdir, "rolling", script)
    out = {}
    with open(log) as f:
        for line in f:
            if line.startswith("V1 ") or line.startswith("V2 "):
                out[line[:2]] = float(line.split()[1])
    return out["V1"], out["V2"]


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--clogmap", default=os.path.join(here, "..", "build", "clogmap"))
    ap.add_argument("--probe", default=os.path.join(here, "..", "build", "bench_contact_probe"))
    ap.add_argument("--lmp", default=shutil.which("lmp"))
    ap.add_argument("--keep", help="keep the LAMMPS inputs and logs here")
    args = ap.parse_args()
    if not args.lmp:
        print("lammps_contact_check: lmp not found (Debian package lammps)", file=sys.stderr)
        return 2
    if not os.access(args.clogmap, os.X_OK):
        print(f"lammps_contact_check: {args.clogmap} not built", file=sys.stderr)
        return 2
    workdir = args.keep or tempfile.mkdtemp(prefix="clogmap_contact_check_")
    os.makedirs(workdir, exist_ok=True)

    hh = f"pair_style gran/hertz/history {K_N!r} {K_T!r} {GAMMA_N!r} {GAMMA_N / 2!r} {MU!r} 1\npair_coeff * *"
    hh_wall = f"fix wall all wall/gran/region hertz/history {K_N!r} {K_T!r} {GAMMA_N!r} {GAMMA_N / 2!r} {MU!r} 1"
    hertz_sets = ["damping.mode=lammps_hertz_history", f"damping.gamma_n_per_m_s={GAMMA_N!r}"]

    print("# 1. gran/hertz/history, two R = 0.05 mm disks, gamma_n = 3.081e11 1/(m s), same dt both sides")
    print(f"{'speed_m/s':>10} {'dt_s':>10} {'e_clogmap':>10} {'e_lammps':>10} {'e_model.md':>12} "
          f"{'tc_clogmap_s':>13} {'tc_lammps_s':>12}")
    worst = 0.0
    for v in (0.01, 0.1, 1.0):
        c = clogmap_contact(args.clogmap, v, False, hertz_sets)
        e, tc = lammps_collision(args.lmp, workdir, f"hh_{v}", v, False, c["dt_s"], hh, None, c["contact_time_s"])
        worst = max(worst, abs(e - c["restitution"]))
        print(f"{v:>10g} {c['dt_s']:>10.3g} {c['restitution']:>10.4f} {e:>10.4f} {REFERENCE[v]:>12.3f} "
              f"{c['contact_time_s']:>13.4g} {tc:>12.4g}")

    alpha = clogmap_contact(args.clogmap, 0.1, False, [])["tsuji_alpha"]
    coeff = tsuji_coefficient(alpha)
    mat = lambda e_mod, damp, model: (f"dmt {e_mod!r} {damp!r} {NU!r} 0 tangential mindlin {K_T!r} 0.5 {MU!r} "
                                      f"damping {model}")
    cases = [
        ("hertz/history", hertz_sets, hh, hh_wall),
        ("granular dmt viscoelastic", hertz_sets,
         f"pair_style granular\npair_coeff * * {mat(E, GAMMA_N, 'viscoelastic')}",
         f"fix wall all wall/gran/region granular {mat(E / (1 + NU), GAMMA_N, 'viscoelastic')}"),
        (f"granular dmt tsuji({coeff:.5f})", [],
         f"pair_style granular\npair_coeff * * {mat(E, coeff, 'tsuji')}",
         f"fix wall all wall/gran/region granular {mat(E / (1 + NU), coeff, 'tsuji')}"),
    ]
    print()
    print(f"# 2. export-lammps mappings at 0.1 m/s (tsuji: clogmap restitution mode, e = 0.5, alpha = {alpha:.6g})")
    print(f"{'lammps law':>32} {'partner':>8} {'e_clogmap':>10} {'e_lammps':>10} {'tc_clogmap_s':>13} {'tc_lammps_s':>12}")
    for label, sets, pair_lines, wall_fix in cases:
        for wall in (False, True):
            c = clogmap_contact(args.clogmap, 0.1, wall, sets)
            # the wall cases need a pair style too; the pair never interacts with one disk
            e, tc = lammps_collision(args.lmp, workdir, f"case{len(label)}_{len(sets)}_{int(wall)}",
                                     0.1, wall, c["dt_s"], pair_lines, wall_fix, c["contact_time_s"])
            worst = max(worst, abs(e - c["restitution"]))
            print(f"{label:>32} {'wall' if wall else 'disk':>8} {c['restitution']:>10.4f} {e:>10.4f} "
                  f"{c['contact_time_s']:>13.4g} {tc:>12.4g}")
    # 3. DMT cohesion, contact-only, gamma = phi/2: slow impacts lose a cohesion-set share of energy.
    phi = 0.005
    print()
    print(f"# 3. DMT cohesion phi = {phi} N/m (LAMMPS dmt gamma = phi/2), viscoelastic gamma_n as in 1")
    print(f"{'speed_m/s':>10} {'partner':>8} {'e_clogmap':>10} {'e_lammps':>10} {'tc_clogmap_s':>13} {'tc_lammps_s':>12}")
    for v in (0.3, 0.15, 0.02):
        for wall in (False, True):
            c = clogmap_contact(args.clogmap, v, wall, hertz_sets + [f"material.cohesion_N_per_m={phi!r}"])
            stuck = c["restitution"] is None
            pair_lines = f"pair_style granular\npair_coeff * * dmt {E!r} {GAMMA_N!r} {NU!r} {phi / 2!r} " \
                         f"tangential mindlin {K_T!r} 0.5 {MU!r} damping viscoelastic"
            wall_fix = (f"fix wall all wall/gran/region granular dmt {E / (1 + NU)!r} {GAMMA_N!r} {NU!r} {phi / 2!r} "
                        f"tangential mindlin {K_T!r} 0.5 {MU!r} damping viscoelastic")
            t_c = c["hertz_contact_time_s"] * 10 if stuck else c["contact_time_s"]
            e, tc = lammps_collision(args.lmp, workdir, f"coh_{v}_{int(wall)}", v, wall, c["dt_s"], pair_lines,
                                     wall_fix, t_c)
            if stuck:  # LAMMPS: still touching at the end means stuck too
                print(f"{v:>10g} {'wall' if wall else 'disk':>8} {'stuck':>10} "
                      f"{'stuck' if tc > 0.99 * 3 * t_c else f'{e:.4f}':>10}")
                continue
            worst = max(worst, abs(e - c["restitution"]))
            print(f"{v:>10g} {'wall' if wall else 'disk':>8} {c['restitution']:>10.4f} {e:>10.4f} "
                  f"{c['contact_time_s']:>13.4g} {tc:>12.4g}")
    # 4. Oblique impacts: tangential spring, dashpot and Coulomb cap (stick at small angles,
    # slide at large ones), disk-disk at 0.1 m/s. gran/hertz/history caps at mu |F_n| with the
    # damping included, which is clogmap's friction_cap=total_normal (its default cap differs).
    # Each LAMMPS case runs `repeats` times: pair granular (29Sep2021) is not deterministic here.
    repeats = 5
    print()
    print("# 4. oblique disk-disk impacts at 0.1 m/s, mu = 0.5: normal e, contact-point tangential velocity "
          f"ratio out/in, spin of disk 1; LAMMPS run {repeats} times (n_distinct = different outcomes)")
    print(f"{'lammps law':>28} {'clogmap cap':>22} {'angle':>5} {'e_clog':>7} {'e_lmp':>7} {'vt_clog':>8} "
          f"{'vt_lmp':>17} {'w1_clog':>8} {'w1_lmp':>8} {'n_distinct':>10}")
    worst_t = 0.0
    oblique = [(cases[0][0], hertz_sets + ["material.friction_cap=total_normal"], cases[0][2], "total_normal"),
               (cases[0][0], hertz_sets, cases[0][2], "elastic_plus_cohesive"),
               (cases[2][0], [], cases[2][2], "elastic_plus_cohesive")]
    for k, (label, sets, pair_lines, cap) in enumerate(oblique):
        for angle in (10.0, 30.0, 60.0):
            cmd = [args.clogmap, "contact", "--r1", repr(R), "--r2", repr(R), "--speed", "0.1",
                   "--angle-deg", repr(angle)]
            for x in sets:
                cmd += ["--set", x]
            c = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
            runs = [lammps_oblique(args.lmp, workdir, f"obl{k}_{int(angle)}", 0.1, angle, c["dt_s"], pair_lines,
                                   c["contact_time_s"]) for _ in range(repeats)]
            e, _, w1 = runs[0]
            vts = sorted(r[1] for r in runs)
            o = c["oblique"]
            if cap == "total_normal" or label.startswith("granular"):
                worst_t = max(worst_t, min(abs(v - o["tangential_velocity_ratio"]) for v in vts))
            spread = f"{vts[0]:.4f}" if vts[0] == vts[-1] else f"{vts[0]:.4f}..{vts[-1]:.4f}"
            print(f"{label:>28} {cap:>22} {angle:>5g} {c['restitution']:>7.4f} {e:>7.4f} "
                  f"{o['tangential_velocity_ratio']:>8.4f} {spread:>17} {o['omega1_rad_per_s']:>8.4g} {w1:>8.4g} "
                  f"{len(set(vts)):>10}")
    print(f"# closest LAMMPS outcome vs clogmap (exact mappings only): largest |tangential ratio difference| = "
          f"{worst_t:.2g}")

    # 5. JKR pull-off: strongest pull and break distance, quasi-static, no damping on either side.
    phi_jkr = 0.05
    jkr_sets = ["material.cohesion_model=jkr", f"material.cohesion_N_per_m={phi_jkr!r}"]
    probe = json.loads(subprocess.run([args.probe, "pull-off", repr(R)] + sum((["--set", x] for x in jkr_sets), []),
                                      check=True, capture_output=True, text=True).stdout)
    travel = probe["zero_load_overlap_m"] + 2.0 * probe["analytic_pull_off_distance_m"]
    f_l, d_l = lammps_pull_off(args.lmp, workdir, phi_jkr, 1e-4, 1e-9, probe["zero_load_overlap_m"], travel)
    print()
    print(f"# 5. JKR pull-off, two R = 0.05 mm disks, phi = {phi_jkr} N/m (LAMMPS jkr gamma = phi/2), "
          "pulled apart quasi-statically, no damping")
    print(f"{'quantity':>22} {'clogmap':>12} {'lammps':>12} {'analytic':>12} {'clog/lmp-1':>11}")
    jkr_worst = 0.0
    for label, c_value, l_value, exact in (
            ("pull-off force N", probe["pull_off_force_N"], f_l, probe["analytic_pull_off_force_N"]),
            ("pull-off distance m", probe["pull_off_distance_m"], d_l, probe["analytic_pull_off_distance_m"])):
        rel = c_value / l_value - 1 if l_value else float("nan")
        jkr_worst = max(jkr_worst, abs(rel))
        print(f"{label:>22} {c_value:>12.5g} {(l_value if l_value is not None else float('nan')):>12.5g} "
              f"{exact:>12.5g} {rel:>11.2g}")

    # 6. Rolling resistance: deceleration of a disk rolling on a floor.
    k_roll, gamma_roll, mu_roll, v0 = 1.0, 0.0, 0.1, 0.01
    roll_sets = ["material.rolling_resistance=sds", f"material.rolling_stiffness_N_per_m={k_roll!r}",
                 f"material.rolling_damping_N_s_per_m={gamma_roll!r}", f"material.rolling_friction={mu_roll!r}"]
    steps1, steps2 = 5000, 40000
    probe = json.loads(subprocess.run([args.probe, "rolling", repr(R), repr(v0), str(steps1), str(steps2)] +
                                      sum((["--set", x] for x in roll_sets), []),
                                      check=True, capture_output=True, text=True).stdout)
    v1, v2 = lammps_rolling(args.lmp, workdir, v0, probe["dt_s"], probe["static_overlap_m"], steps1, steps2,
                            k_roll, gamma_roll, mu_roll, coeff)
    decel_l = (v1 - v2) / (steps2 * probe["dt_s"])
    print()
    print(f"# 6. rolling sds (k_roll = {k_roll} N/m, gamma_roll = {gamma_roll}, mu_roll = {mu_roll}): a R = 0.05 mm "
          f"disk rolling at {v0} m/s on a floor, 9.8 m/s^2, restitution/tsuji damping")
    print(f"{'quantity':>22} {'clogmap':>12} {'lammps':>12} {'analytic':>12} {'clog/lmp-1':>11}")
    print(f"{'deceleration m/s^2':>22} {probe['deceleration_m_per_s2']:>12.5g} {decel_l:>12.5g} "
          f"{probe['analytic_deceleration_m_per_s2']:>12.5g} {probe['deceleration_m_per_s2'] / decel_l - 1:>11.2g}")
    print(f"{'speed after m/s':>22} {probe['v2_m_per_s']:>12.6g} {v2:>12.6g}")

    print(f"\n# largest |e_clogmap - e_lammps| = {worst:.2g}; JKR largest relative difference {jkr_worst:.2g}; "
          f"LAMMPS files in {workdir}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
