"""pytest: plot/clogmap_results.py (the one reader of a results folder) on the committed folders
tests/data/results_tiny/ (a grid sweep) and tests/data/results_tiny_boundary/ (a boundary
search), both made by the engine (tests/data/results_tiny/README.md), and validate/check.py's
verdicts on synthetic results folders written here, each check once where it passes and once
where it fails.

    /usr/bin/python3 -m pytest tests/test_results.py      (ctest runs it as python_results)
"""
import itertools
import json
import math
import os
import shutil
import subprocess
import sys
import zlib

import h5py
import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..")
sys.path.insert(0, os.path.join(ROOT, "plot"))
sys.path.insert(0, os.path.join(ROOT, "validate"))

import check  # noqa: E402  (validate/check.py)
import clogmap_results as cr  # noqa: E402

TINY = os.path.join(HERE, "data", "results_tiny")
BOUNDARY = os.path.join(HERE, "data", "results_tiny_boundary")


def h5_contents(folder):
    """Every dataset of folder/results.h5 and its units, read with h5py alone."""
    data, units = {}, {}
    with h5py.File(os.path.join(folder, "results.h5"), "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                values = obj[()]
                data[name] = [v.decode() for v in values] if obj.dtype.kind == "O" else values
                units[name] = obj.attrs["units"]
        f.visititems(visit)
    return data, units


# ---------------------------------------------------------------------------------------------
# The reader on folders the engine wrote


@pytest.mark.parametrize("folder", [TINY, BOUNDARY])
def test_every_dataset_and_its_units_read_as_h5py_reads_them(folder):
    r = cr.Results(folder)
    data, units = h5_contents(folder)
    assert sorted(r.data) == sorted(data)
    for name, values in data.items():
        if isinstance(values, list):
            assert list(r.data[name]) == values, name
        else:
            np.testing.assert_array_equal(r.data[name], values, err_msg=name)
        assert r.units(name) == units[name], name
    with open(os.path.join(folder, "spec.json")) as f:
        spec = json.load(f)
    assert r.spec == {k: v for k, v in spec.items() if k != "spec_hash"}
    assert r.spec_hash == spec["spec_hash"]
    assert r.name == spec["name"]
    assert r.axes == sorted(spec["grid"])
    for axis in r.axes:
        assert list(r.grid[axis]) == spec["grid"][axis]


def test_grid_sweep_tables_have_one_row_per_point_and_per_task():
    r = cr.Results(TINY)
    points, tasks = r.table("points"), r.table("tasks")
    n_points = len(r.grid["gravity_G"]) * len(r.grid["material.cohesion_N_per_m"])
    assert {len(v) for v in points.values()} == {n_points}
    assert {len(v) for v in tasks.values()} == {n_points * r.spec["repetitions"]}
    assert "clog_probability" in points and "throat_profile/column_runs" in points
    assert "throat_profile/x_m" not in points  # a per-bin axis, not a per-point column
    assert "exit_times_s" not in tasks and "exit_times_offset" not in tasks
    np.testing.assert_array_equal(r.task_axis("gravity_G"), r.data["tasks/gravity_G"])
    # Over (g, phi) the sweep fits a boundary, one row per slice (one here), from its crossings.
    fit, crossings = r.table("boundary"), r.table("crossings")
    assert list(fit["slice"]) == [""] and set(fit) >= {"slope", "intercept", "crossings"}
    assert len(crossings["crossing_gravity_G"]) == int(fit["crossings"].sum())
    times = r.exit_times()
    assert len(times) == len(tasks["status"])
    assert sum(len(t) for t in times) == len(r.data["tasks/exit_times_s"])
    # Each run's exit times are its disks out, in order.
    assert [len(t) for t in times] == list(tasks["discharged"])
    assert all(np.all(np.diff(t) >= 0) for t in times)
    assert (tasks["discharged"] > 0).any()


def test_boundary_search_tables():
    r = cr.Results(BOUNDARY)
    assert r.table("points") == {}
    outer, runs, law = r.table("boundary"), r.table("boundary_runs"), r.table("law")
    assert {len(v) for v in outer.values()} == {len(r.grid["gravity_G"])}
    assert "critical" in outer and "run_value" not in outer and "law/slope" not in outer
    assert len(runs["run_point"]) == int(outer["runs"].sum())
    assert set(law) >= {"slope", "intercept", "points"}


def test_frames_carry_the_columns_and_their_units():
    pandas = pytest.importorskip("pandas")
    r = cr.Results(TINY)
    points = r.frame("points")
    assert isinstance(points, pandas.DataFrame)
    assert len(points) == len(r.data["points/repetitions"])
    np.testing.assert_array_equal(points["clog_probability"].to_numpy(), r.data["points/clog_probability"])
    assert points.attrs["units"]["clog_time_s_mean"] == "s"
    assert points.attrs["units"]["gravity_G"] == "G (9.8 m/s^2)"
    tasks = r.frame("tasks")
    assert set(tasks["status"]) <= {"drained", "clogged", "timeout", "wall_stuck", "unstable", "failed"}
    runs = cr.Results(BOUNDARY).frame("boundary_runs")
    assert runs.attrs["units"]["run_value"] == "N/m"


def test_works_without_pandas_until_a_frame_is_asked_for():
    code = ("import sys; sys.modules['pandas'] = None; sys.path.insert(0, sys.argv[1]); import clogmap_results as c; "
            "r = c.Results(sys.argv[2]); assert len(r.table('points')['clog_probability']) > 0\n"
            "try:\n    r.frame('points')\nexcept ImportError:\n    print('no pandas')")
    out = subprocess.run([sys.executable, "-c", code, os.path.join(ROOT, "plot"), TINY], capture_output=True,
                         text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout == "no pandas\n"


def test_units_come_from_the_attributes_not_from_the_names(tmp_path):
    r = cr.Results(TINY)
    assert r.units("points/clog_time_s_mean") == "s"
    assert r.units("tasks/flow_rate_kg_per_s") == "kg/s"
    assert r.units("tasks/status") == "none"
    assert r.axis_units("material.cohesion_N_per_m") == "N/m"
    assert cr.Results(BOUNDARY).axis_units("material.cohesion_N_per_m") == "N/m"  # not a grid axis there
    with pytest.raises(cr.Missing):
        r.units("points/no_such_thing")
    # Axes whose units attributes say what their names do not: the reader and the figures'
    # labels follow the attributes.
    odd = write_sweep(str(tmp_path / "odd"), {"hopper.throat_length_m": [1.0, 2.0], "particles.density_kg_m3": [1.0]}, 1,
                      {"point": [0, 1], "status": np.array(["drained", "clogged"])},
                      units={"hopper.throat_length_m": "furlong", "particles.density_kg_m3": "kg/m^3"})
    assert odd.axis_units("hopper.throat_length_m") == "furlong"
    import clogmap_plot
    sweep = clogmap_plot.Sweep(odd.folder)
    assert sweep.axis_label("hopper.throat_length_m") == "throat_length_m [furlong]"
    assert sweep.axis_label("particles.density_kg_m3") == "density_kg_m3 [kg/m³]"
    assert sweep.short("particles.density_kg_m3", 2.5) == "density_kg_m3 = 2.5 kg/m³"
    assert sweep.short("gravity_G", 0.16) == "g = 0.16 G"


def test_base_settings_and_mean_radius():
    r = cr.Results(TINY)
    assert r.base_setting("particles", "count") == 80
    assert r.base_setting("preset") == "fast"
    assert r.base_setting("hopper", "throat_length_m") == 0.001
    assert r.mean_radius_m() == pytest.approx(0.15e-3)  # sizes uniform in 0.25-0.35 mm
    # A file without base_config (written before it was): the spec's base, else the schema's default.
    r.base_config = None
    assert r.base_setting("particles", "count") == 80
    assert r.base_setting("material", "friction") == cr.run_schema()["properties"]["material"]["properties"]["friction"]["default"]


def test_similarity_points_of_a_search_over_gravity():
    # Computed here from the file's own numbers: 60 disks of 0.4-0.6 mm (<R> = 0.25 mm), rho 400
    # kg/m^3, E 60 MPa (its base_config), g from /boundary/gravity_G in units of 9.8 m/s^2.
    r = cr.Results(BOUNDARY)
    got = r.similarity_points()
    assert got["varying"] == ["gravity_G"]
    assert got["mean_radius_m"] == pytest.approx(0.25e-3, rel=1e-15)
    with h5py.File(os.path.join(BOUNDARY, "results.h5"), "r") as f:
        g = f["boundary/gravity_G"][:] * 9.8
        for s in ("", "_lo", "_hi"):
            np.testing.assert_allclose(got["bond" + s], f[f"boundary/critical{s}"][:] / (400 * g * 0.25e-3 ** 2),
                                       rtol=1e-13)
    np.testing.assert_allclose(got["kappa"], 6e7 / (400 * g * 0.25e-3), rtol=1e-13)
    np.testing.assert_array_equal(got["material.youngs_modulus_Pa"], [6e7, 6e7])
    assert np.isnan(got["bond_lo"][1]) and np.isnan(got["bond_hi"][1])  # ends beyond the range stay NaN


def test_similarity_points_refuse_a_search_not_along_kappa(tmp_path):
    shutil.copy(os.path.join(BOUNDARY, "results.h5"), tmp_path / "results.h5")
    with h5py.File(tmp_path / "results.h5", "r+") as f:
        f["boundary"].move("gravity_G", "hopper.orifice_m")
        f["grid"].move("gravity_G", "hopper.orifice_m")
        f["grid"].attrs["axes"] = json.dumps(["hopper.orifice_m"])
    with pytest.raises(cr.Missing, match="hopper.orifice_m are not gravity_G"):
        cr.Results(str(tmp_path)).similarity_points()
    with h5py.File(tmp_path / "results.h5", "r+") as f:
        spec = json.loads(f.attrs["spec"])
        f.attrs["spec"] = json.dumps(dict(spec, boundary=dict(spec["boundary"], axis="material.friction")))
    with pytest.raises(cr.Missing, match="needs a search over material.cohesion_N_per_m"):
        cr.Results(str(tmp_path)).similarity_points()
    with pytest.raises(cr.Missing, match="not a boundary search"):
        cr.Results(TINY).similarity_points()


def test_the_example_in_docs_python_md_runs_and_says_what_it_shows(monkeypatch, capsys):
    pytest.importorskip("pandas")
    with open(os.path.join(ROOT, "docs", "python.md")) as f:
        block = f.read().split("```python\n", 1)[1].split("```", 1)[0]
    monkeypatch.chdir(ROOT)
    namespace = {}
    exec(compile(block, "docs/python.md", "exec"), namespace)
    r = namespace["r"]
    assert r.axes == ["gravity_G", "hopper.orifice_m"]
    assert [r.axis_units(a) for a in r.axes] == ["G (9.8 m/s^2)", "m"]
    assert r.units("points/flow_rate_per_s_mean") == "1/s"
    assert namespace["points"].attrs["units"]["flow_rate_per_s_mean"] == "1/s"
    assert "clog_probability_hi" in capsys.readouterr().out


# ---------------------------------------------------------------------------------------------
# The Wilson interval


def test_wilson_against_hand_computed_values():
    # centre -+ half, centre = (p + z^2/2n) / (1 + z^2/n), half = z sqrt(p(1-p)/n + z^2/4n^2) / (1 + z^2/n)
    # at z = 1.959963984540054, worked out in 40-digit decimals and rounded to 6 (to 4 they are
    # Newcombe's (1998) table: 0/10 -> 0-0.2775, 1/10 -> 0.0179-0.4042, 5/10 -> 0.2366-0.7634).
    for (k, n), (lo, hi) in {(5, 10): (0.236593, 0.763407), (1, 10): (0.017876, 0.404150),
                             (0, 10): (0.0, 0.277533), (10, 10): (0.722467, 1.0),
                             (3, 4): (0.300642, 0.954413), (1, 1): (0.206549, 1.0)}.items():
        assert cr.wilson(k, n) == pytest.approx((lo, hi), abs=1e-6), (k, n)


def test_wilson_is_clamped_exactly_at_the_ends_and_needs_a_trial():
    for n in range(1, 200):
        lo, hi = cr.wilson(0, n)
        assert lo == 0.0 and 0.0 < hi < 1.0
        lo, hi = cr.wilson(n, n)
        assert hi == 1.0 and 0.0 < lo < 1.0
    with pytest.raises(ValueError):
        cr.wilson(0, 0)


def test_wilson_reproduces_the_sweeps_own_bounds_bit_for_bit():
    r = cr.Results(TINY)
    clogged = r.data["points/clogged"].astype(int)
    counted = sum(r.data[f"points/{s}"].astype(int) for s in cr.COUNTED_STATUSES)
    lo, hi = r.data["points/clog_probability_lo"], r.data["points/clog_probability_hi"]
    assert counted.min() > 0
    # The folder must hold the interesting cases: a point that never clogs, and one between.
    assert (clogged == 0).any() and ((clogged > 0) & (clogged < counted)).any()
    for p in range(len(clogged)):
        assert cr.wilson(clogged[p], counted[p]) == (lo[p], hi[p]), p
    # The rounded z of a textbook would not do.
    assert any(cr.wilson(k, n, z=1.96) != (a, b) for k, n, a, b in zip(clogged, counted, lo, hi))


# ---------------------------------------------------------------------------------------------
# runs.log and journal.log


def test_runs_log_of_the_committed_folder():
    log = cr.Results(TINY).runs_log()
    assert log["command"] == "clogmap sweep tests/data/results_tiny.json --out tests/data/results_tiny --threads 2"
    assert log["calls"] == 1 and log["killed"] == 0
    assert log["run_time"].endswith("summed over 16 recorded run(s)")


def test_runs_log_counts_killed_calls_and_sums_wall_times(tmp_path):
    machine = "2 cores, AMD EPYC, load 1.0 1.0 1.0"
    (tmp_path / "runs.log").write_text(
        f"t0\tbuild/clogmap sweep a.json --out x\t0 s wall\t{machine}\tstarted\n"
        f"t1\tbuild/clogmap sweep a.json --out x\t100 s wall\t{machine}\texit 0\n"
        f"t2\tbuild/clogmap sweep a.json --out x\t0 s wall\t{machine}\tstarted\n"
        f"t3\tbuild/clogmap sweep a.json --out x\t0 s wall\t{machine}\tstarted\n"
        f"t4\tbuild/clogmap sweep a.json --out x\t50.5 s wall\t{machine}\texit 0\t9 s summed\n")
    assert cr.read_runs_log(str(tmp_path)) == {
        "command": "clogmap sweep a.json --out x", "run_time": "9 s summed", "wall_s": 150.5, "calls": 2,
        "killed": 1, "machine": "2 cores, AMD EPYC"}
    assert cr.read_runs_log(str(tmp_path / "none")) is None


def test_journal_records_are_the_tasks_of_results_h5():
    r = cr.Results(TINY)
    records = sorted(r.journal(), key=lambda rec: rec["index"])
    assert [rec["id"] for rec in records] == list(r.data["tasks/id"])
    assert [rec["status"] for rec in records] == list(r.data["tasks/status"])
    assert [rec["result"]["discharged"] for rec in records] == list(r.data["tasks/discharged"])


def test_journal_leaves_out_torn_and_corrupt_lines(tmp_path):
    shutil.copy(os.path.join(TINY, "journal.log"), tmp_path / "journal.log")
    whole = cr.read_journal(str(tmp_path))
    lines = (tmp_path / "journal.log").read_bytes().splitlines(keepends=True)
    damaged = lines[1].replace(b'"index":', b'"indeX":')  # the checksum no longer matches
    (tmp_path / "journal.log").write_bytes(b"".join([lines[0], damaged] + lines[2:]) + lines[-1][:40])
    kept = cr.read_journal(str(tmp_path))
    assert [rec["id"] for rec in kept] == [rec["id"] for rec in whole[1:]]


# ---------------------------------------------------------------------------------------------
# validate/check.py's verdicts on synthetic sweeps


def write_sweep(folder, grid, repetitions, tasks, base=None, journal=None, units=None):
    """A results folder as the sweep writes one, with only what the checks read: the grid (its
    axes' units from `units`, else "1"), the points' axis values (the grid's product, the last
    axis fastest), the tasks' columns (each task's point given as tasks["point"]) and,
    optionally, journal.log records."""
    os.makedirs(folder, exist_ok=True)
    spec = {"name": os.path.basename(folder), "base": base or {}, "grid": grid, "repetitions": repetitions,
            "seed": 1}
    axes = sorted(grid)
    points = list(itertools.product(*[grid[a] for a in axes]))
    with h5py.File(os.path.join(folder, "results.h5"), "w") as f:
        f.attrs.update({"format": "clogmap-sweep-results 1", "spec_name": spec["name"], "spec": json.dumps(spec),
                        "spec_hash": "0" * 16, "model_version": "test"})
        f.create_group("grid").attrs["axes"] = json.dumps(axes)
        for i, a in enumerate(axes):
            unit = (units or {}).get(a, "1")
            f.create_dataset(f"grid/{a}", data=np.asarray(grid[a], float)).attrs["units"] = unit
            f.create_dataset(f"points/{a}", data=np.array([p[i] for p in points], float)).attrs["units"] = unit
        for name, column in tasks.items():
            column = np.asarray(column)
            if column.dtype.kind == "U":
                ds = f.create_dataset(f"tasks/{name}", data=column.astype(object), dtype=h5py.string_dtype())
            else:
                ds = f.create_dataset(f"tasks/{name}", data=column)
            ds.attrs["units"] = "1"
    if journal is not None:
        with open(os.path.join(folder, "journal.log"), "wb") as f:
            for record in [{"clogmap_journal": 1}] + journal:
                body = json.dumps(record).encode()
                f.write(b"%08x %s\n" % (zlib.crc32(body), body))
    return cr.Results(folder)


def gravity_sweep(folder, exponent):
    """Drained runs at five gravities whose rate goes like g^exponent, with a little scatter."""
    g = [0.1, 0.3, 1.0, 3.0, 10.0]
    point = np.repeat(np.arange(5), 4)
    scatter = np.tile([0.99, 1.01, 1.0, 1.0], 5)
    return write_sweep(folder, {"gravity_G": g}, 4,
                       {"point": point, "status": np.array(["drained"] * 20),
                        "flow_rate_per_s": 900.0 * np.array(g)[point] ** exponent * scatter})


@pytest.mark.parametrize("exponent, verdict", [(0.5, "pass"), (0.52, "pass"), (0.7, "FAIL")])
def test_beverloo_gravity_verdict(tmp_path, exponent, verdict):
    rows = check.check_beverloo_gravity(gravity_sweep(str(tmp_path / "g"), exponent), str(tmp_path / "g.png"))
    assert rows[0][3] == verdict
    assert rows[0][1].startswith(f"{exponent:.3f} +/- ")
    assert rows[1][3] == "no data"  # no exit times in this file: the collapse is not checked
    assert (tmp_path / "g.png").stat().st_size > 0


def test_beverloo_gravity_needs_three_gravities(tmp_path):
    sweep = write_sweep(str(tmp_path / "g"), {"gravity_G": [1.0, 2.0]}, 2,
                        {"point": [0, 0, 1, 1], "status": np.array(["drained", "drained", "clogged", "drained"]),
                         "flow_rate_per_s": [100.0, 101.0, math.nan, 140.0]})
    assert check.check_beverloo_gravity(sweep, str(tmp_path / "g.png"))[0][3] == "no data"


@pytest.mark.parametrize("shape, verdict", [("linear", "pass"), ("bowl", "FAIL")])
def test_beverloo_orifice_verdict(tmp_path, shape, verdict):
    D = np.array([1.0e-3, 1.25e-3, 1.5e-3, 1.75e-3, 2.0e-3])
    point = np.repeat(np.arange(5), 3)
    w23 = 2e4 * (D - 0.3e-3) if shape == "linear" else 1e10 * (D - 1.4e-3) ** 2 + 10.0
    sweep = write_sweep(str(tmp_path / "D"), {"hopper.orifice_m": list(D)}, 3,
                        {"point": point, "status": np.array(["drained"] * 15),
                         "flow_rate_per_s": w23[point] ** 1.5 * np.tile([0.995, 1.0, 1.005], 5)},
                        base={"particles": {"diameter": {"min_m": 0.1e-3, "max_m": 0.3e-3}}})
    rows = check.check_beverloo_orifice(sweep, str(tmp_path / "D.png"))
    assert rows[0][3] == verdict
    if shape == "linear":  # D0 = 0.3 mm of <d> = 0.2 mm, from the base's sizes
        assert "k = D0/<d> = 1.50" in rows[0][1]


def clog_sweep(folder, probability):
    """16 runs at each of two orifices and three gravities, of which probability[D][g] clog."""
    g, D, reps = [0.1, 1.0, 10.0], [1.0e-3, 2.0e-3], 16
    status, point = [], []
    for k in range(3):
        for d in range(2):  # grid order: gravity_G, then hopper.orifice_m fastest
            clogs = int(round(probability[d][k] * reps))
            status += ["clogged"] * clogs + ["drained"] * (reps - clogs)
            point += [k * 2 + d] * reps
    return write_sweep(folder, {"gravity_G": g, "hopper.orifice_m": D}, reps,
                       {"point": point, "status": np.array(status)})


def test_clog_noncohesive_passes_when_only_the_orifice_matters(tmp_path):
    sweep = clog_sweep(str(tmp_path / "c"), [[0.75, 0.75, 0.75], [0.125, 0.125, 0.125]])
    rows = check.check_clog_noncohesive(sweep, str(tmp_path / "c.png"))
    assert [r[3].split()[0] for r in rows] == ["pass", "pass", "pass"]
    assert rows[0][0] == "P(clog) independent of g at D/<d> = 5.0"  # <d> = 0.2 mm, the fast preset's


def test_clog_noncohesive_fails_when_gravity_matters(tmp_path):
    sweep = clog_sweep(str(tmp_path / "c"), [[0.0, 0.5, 1.0], [0.5, 0.5, 0.5]])
    rows = check.check_clog_noncohesive(sweep, str(tmp_path / "c.png"))
    assert rows[0][3].startswith("FAIL")  # D/<d> = 5: from never to always clogging with g
    assert rows[2][3].startswith("FAIL")  # pooled over g, the two orifices clog alike


def dt_sweep(folder, clogged_of_32, runs=32):
    dt = [2e-7, 1e-7]
    status = []
    for k in clogged_of_32:
        status += ["clogged"] * k + ["drained"] * (runs - k)
    return write_sweep(folder, {"dt_s": dt}, 32,
                       {"point": np.repeat([0, 1], runs), "status": np.array(status)})


# (4, 11): not significant (Fisher p = 0.075) but 0.22 apart, beyond the 0.2 margin.
@pytest.mark.parametrize("counts, verdict", [((16, 18), "pass"), ((4, 26), "FAIL"), ((4, 11), "FAIL"), ((4, 10), "pass")])
def test_dt_convergence_verdict(tmp_path, counts, verdict):
    rows = check.check_dt_convergence(dt_sweep(str(tmp_path / "dt"), counts), str(tmp_path / "dt.png"))
    assert rows[0][3].split()[0] == verdict


def test_dt_convergence_waits_for_every_run(tmp_path):
    rows = check.check_dt_convergence(dt_sweep(str(tmp_path / "dt"), (4, 20), runs=20), str(tmp_path / "dt.png"))
    assert rows[0][3] == "in progress"


def test_fisher_exact_p_against_hand_computed_values():
    # 1/2 against 1/2 (margins 2 and 2 of 4): every table is at least as likely as this one.
    assert check.fisher_exact_p(1, 2, 1, 2) == pytest.approx(1.0)
    # 0/3 against 3/3: P = 1/C(6,3) = 0.05 for this table and again for its mirror.
    assert check.fisher_exact_p(0, 3, 3, 3) == pytest.approx(0.1)


def avalanche_sweep(folder, sizes_of_runs):
    journal = [{"id": f"{i:016x}", "index": i, "point": 0, "repetition": i, "status": "clogged",
                "result": {"avalanche_sizes": sizes, "failed_taps": 0}} for i, sizes in enumerate(sizes_of_runs)]
    n = len(sizes_of_runs)
    return write_sweep(folder, {}, n, {"point": np.zeros(n, int), "status": np.array(["clogged"] * n)},
                       journal=journal)


def test_avalanche_verdict(tmp_path):
    # 60 sizes at the quantiles of an exponential of mean 30, dealt to 6 runs of 11 (the first
    # of each run, from the settled pile, is not in the test).
    quantiles = [-30 * math.log(1 - (i + 0.5) / 60) for i in range(60)]
    exponential = [[5.0] + quantiles[r::6] for r in range(6)]
    rows = check.check_avalanche(avalanche_sweep(str(tmp_path / "e"), exponential), str(tmp_path / "e.png"))
    assert rows[0][3] == "pass" and rows[0][1].startswith("n = 60 avalanches")
    constant = [[5.0] + [30.0] * 10 for _ in range(6)]  # every avalanche the same size: not exponential
    rows = check.check_avalanche(avalanche_sweep(str(tmp_path / "c"), constant), str(tmp_path / "c.png"))
    assert rows[0][3] == "FAIL"


def test_summary_and_exit_status(tmp_path, capsys):
    root = tmp_path / "validation"
    gravity_sweep(str(root / "beverloo_gravity"), 0.5)
    assert check.main(str(root)) == 0
    summary = (root / "summary.md").read_text()
    assert "| beverloo_orifice | sweep not finished (no results.h5) |  | not run |" in summary
    assert summary == capsys.readouterr().out
    assert (root / "beverloo_gravity.png").exists()
    gravity_sweep(str(root / "beverloo_gravity"), 0.8)
    assert check.main(str(root)) == 1


def test_dt_convergence_judges_each_halving(tmp_path):
    dt = [4e-7, 2e-7, 1e-7]
    status = []
    for k in (4, 11, 12):  # the first halving 0.22 apart, the second 0.03
        status += ["clogged"] * k + ["drained"] * (32 - k)
    sweep = write_sweep(str(tmp_path / "dt3"), {"dt_s": dt}, 32, {"point": np.repeat([0, 1, 2], 32), "status": np.array(status)})
    rows = check.check_dt_convergence(sweep, str(tmp_path / "dt3.png"), "second sample")
    assert [r[3].split()[0] for r in rows] == ["FAIL", "pass"]
    assert rows[0][0] == "second sample: 4e-07 -> 2e-07 s"
