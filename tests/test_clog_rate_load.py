"""pytest: the clog rate for any load (plot/clogmap_clog_rate.py) and its figure kind clog_rate
(plot/clogmap_plot.py): phi_c(N) on synthetic slices with a known answer, the intervals' coverage
on simulated recirculating runs, the reasons given where phi_c(N) is outside the grid, the
reader's /clog_rate on the committed recirculating folder tests/data/results_tiny_recirculate/
(made by the engine: its README.md), and the figure drawn there and skipped without /clog_rate.

    /usr/bin/python3 -m pytest tests/test_clog_rate_load.py      (ctest runs it as python_clog_rate_load)
"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..")
sys.path.insert(0, os.path.join(ROOT, "plot"))

import clogmap_clog_rate as ccr  # noqa: E402
import clogmap_results as cr  # noqa: E402

PLOT = os.path.join(ROOT, "plot", "clogmap_plot.py")
RECIRCULATE = os.path.join(HERE, "data", "results_tiny_recirculate")
TINY = os.path.join(HERE, "data", "results_tiny")
S0 = 10
# The bisection in the interpolation fraction runs 100 halvings: phi_c is then exact to rounding,
# a few ulps of ln phi.
EXACT = 1e-12


class Table:
    """A stand-in for Results with only clog_rate(): a synthetic /clog_rate."""

    def __init__(self, axes, columns):
        self.table = {"axes": axes, "arch_grains": S0, "columns": {k: np.asarray(v) for k, v in columns.items()},
                      "units": {}, "descriptions": {}}

    def clog_rate(self):
        return self.table


def exact_slice(phi, mean, p0, g=None, weight=10 ** 6):
    """Columns whose estimates are exactly <s> = mean and p0 (weight clogs and decided runs: the
    intervals shrink toward the estimates)."""
    phi, mean, p0 = (np.broadcast_to(np.asarray(v, float), np.shape(phi)) for v in (phi, mean, p0))
    columns = {ccr.PHI_AXIS: phi, "runs": np.full(len(phi), weight), "decided": np.full(len(phi), weight),
               "arches": np.round(p0 * weight), "clogs": np.full(len(phi), weight), "exposure_grains": mean * weight}
    if g is not None:
        columns["gravity_G"] = np.full(len(phi), g)
    return columns


def joined(*slices):
    return {k: np.concatenate([s[k] for s in slices]) for k in slices[0]}


def analytic_phi_c(a, b, p0, load):
    """<s> = a phi^-b and constant p0: P(clog | N) = 0.5 where exp(-(N - s0)/<s>) = 0.5 / (1 - p0)."""
    return (a * math.log(2 * (1 - p0)) / (load - S0)) ** (1 / b)


def true_p(phi, load, a, b, p0_of):
    return ccr.p_clog(load, p0_of(phi), a * phi ** -b, S0)


def true_phi_c(load, a, b, p0_of, lo, hi):
    """The continuous model's crossing by bisection in phi itself, not through the module's
    interpolation."""
    for _ in range(200):
        mid = math.sqrt(lo * hi)
        lo, hi = (lo, mid) if true_p(mid, load, a, b, p0_of) >= 0.5 else (mid, hi)
    return math.sqrt(lo * hi)


# ---------------------------------------------------------------------------------------------
# The model on synthetic slices


def test_p_clog_is_the_load_formula():
    assert ccr.p_clog(1010, 0.2, 1000, S0) == pytest.approx(0.2 + 0.8 * (1 - math.exp(-1)), rel=1e-15)
    assert ccr.p_clog(1e7, 0.3, math.inf, S0) == 0.3  # no clog: only the arches at opening
    assert ccr.p_clog(S0, 0.3, 5.0, S0) == 0.3  # no grain beyond s0 yet
    assert ccr.p_clog(1e3, 0.0, 0.0, S0) == 1.0
    with pytest.raises(ValueError, match="below s0"):
        ccr.p_clog(5, 0.1, 100, S0)


@pytest.mark.parametrize("load", ccr.CRITICAL_LOADS)
def test_phi_c_of_a_power_law_with_constant_p0_is_analytic(load):
    a, b, p0 = 3.0e4, 1.7, 0.12
    phi = np.geomspace(1e-3, 10, 9)  # spans every load's crossing
    model = ccr.load_model(Table([ccr.PHI_AXIS], exact_slice(phi, a * phi ** -b, p0)), loads=(load,))
    (c,) = model["slices"][0]["critical"]
    assert c["reason"] is None
    assert c["phi_c"] == pytest.approx(analytic_phi_c(a, b, p0, load), rel=EXACT)
    # 10^6 clogs and runs a point: the interval is narrow and holds the truth.
    assert c["phi_c_lo"] < analytic_phi_c(a, b, p0, load) < c["phi_c_hi"]
    assert c["phi_c_hi"] / c["phi_c_lo"] < 1.01


def test_phi_c_with_p0_linear_in_ln_phi_per_gravity():
    # Two gravities, each its own power law and p0 rising with cohesion: the interpolation is
    # exact for both, so phi_c(N) is the continuous model's crossing.
    laws = {1.0: (5.0e4, 2.0), 0.16: (8.0e3, 1.2)}
    phi = np.geomspace(1e-2, 100, 9)
    p0_of = lambda x: 0.05 + 0.02 * np.log(x / 1e-2)
    table = Table(["gravity_G", ccr.PHI_AXIS],
                  joined(*(exact_slice(phi, a * phi ** -b, np.round(p0_of(phi) * 1e6) / 1e6, g)
                           for g, (a, b) in laws.items())))
    model = ccr.load_model(table, loads=(1500, 1e5))
    assert [s["values"] for s in model["slices"]] == [{"gravity_G": 0.16}, {"gravity_G": 1.0}]
    for s in model["slices"]:
        a, b = laws[s["values"]["gravity_G"]]
        for c in s["critical"]:
            # p0 rounded to the counts' 1e-6: the interpolation's p0 differs from p0_of by that.
            p0_counts = lambda x: np.interp(np.log(x), np.log(phi), np.round(p0_of(phi) * 1e6) / 1e6)
            truth = true_phi_c(c["load"], a, b, p0_counts, phi[0], phi[-1])
            assert c["reason"] is None, c
            assert c["phi_c"] == pytest.approx(truth, rel=1e-9)
    # The two gravities differ: a slice is not read from the other's rows.
    assert model["slices"][0]["critical"][0]["phi_c"] != pytest.approx(model["slices"][1]["critical"][0]["phi_c"],
                                                                        rel=1e-3)


def test_outside_the_grid_is_nan_with_its_reason():
    a, b, p0 = 3.0e4, 1.7, 0.12
    phi = np.geomspace(0.1, 1, 4)
    model = ccr.load_model(Table([ccr.PHI_AXIS], exact_slice(phi, a * phi ** -b, p0)), loads=(1500, 1e5, 1e7))
    small, middle, big = model["slices"][0]["critical"]
    # N = 1500: phi_c = 4.2 N/m, beyond the grid's 1: P < 0.5 everywhere.
    assert analytic_phi_c(a, b, p0, 1500) > phi[-1]
    assert math.isnan(small["phi_c"]) and math.isnan(small["phi_c_lo"]) and math.isnan(small["phi_c_hi"])
    assert "above it" in small["reason"] and "grid (1)" in small["reason"]
    assert phi[0] < analytic_phi_c(a, b, p0, 1e5) < phi[-1] and middle["reason"] is None
    assert middle["phi_c"] == pytest.approx(analytic_phi_c(a, b, p0, 1e5), rel=EXACT)
    # N = 1e7: phi_c = 0.024 N/m, below the grid's 0.1.
    assert analytic_phi_c(a, b, p0, 1e7) < phi[0]
    assert math.isnan(big["phi_c"]) and "below it" in big["reason"] and "grid (0.1)" in big["reason"]
    # p0 above one half clogs at any load: phi_c is below every grid.
    model = ccr.load_model(Table([ccr.PHI_AXIS], exact_slice(phi, a * phi ** -b, 0.6)), loads=(1500,))
    assert "below it" in model["slices"][0]["critical"][0]["reason"]


def test_an_interval_end_beyond_the_grid_is_nan_while_phi_c_is_given():
    # Few counts: wide intervals, whose lower curve never reaches 0.5 on the grid.
    phi = np.array([0.01, 0.02, 0.04])
    columns = {ccr.PHI_AXIS: phi, "runs": [4, 4, 4], "decided": [4, 4, 4], "arches": [0, 0, 0],
               "clogs": [1, 2, 2], "exposure_grains": [4000.0, 3000.0, 2000.0]}
    (c,) = ccr.load_model(Table([ccr.PHI_AXIS], columns), loads=(1500,))["slices"][0]["critical"]
    assert c["reason"] is None and phi[0] < c["phi_c"] < phi[-1]
    assert math.isnan(c["phi_c_hi"]) and "above it" in c["hi_reason"]
    assert math.isnan(c["phi_c_lo"]) and "below it" in c["lo_reason"]


def test_points_without_p_clog_are_left_out_and_named():
    phi = np.array([0.0, 0.01, 0.02, 0.04, 0.08])
    columns = exact_slice(phi, 2e3 * np.maximum(phi, 1e-9) ** -1.5, 0.1)
    columns["decided"] = columns["decided"].copy()
    columns["arches"] = columns["arches"].copy()
    columns["decided"][3], columns["arches"][3] = 0, 0  # phi = 0.04: p0 undecided
    model = ccr.load_model(Table([ccr.PHI_AXIS], columns), loads=(1e5,))
    s = model["slices"][0]
    assert s["reason"][3].startswith("no run decided p0")
    (c,) = s["critical"]
    assert "φ = 0 left out (no logarithm)" in c["notes"]
    assert any(n.startswith("φ = 0.04 left out: no run decided p0") for n in c["notes"])
    # The crossing (phi_c = 0.052 N/m) is then found between 0.02 and 0.08, still exact for the law.
    assert phi[2] < c["phi_c"] < phi[4]
    assert c["phi_c"] == pytest.approx((2e3 * math.log(2 * 0.9) / (1e5 - S0)) ** (1 / 1.5), rel=EXACT)
    # One usable point left: no crossing can be found.
    for k in (1, 4):
        columns["runs"] = columns["runs"].copy()
        columns["runs"][k] = 0
    (c,) = ccr.load_model(Table([ccr.PHI_AXIS], columns), loads=(1e5,))["slices"][0]["critical"]
    assert c["reason"].startswith("fewer than 2 grid points") and math.isnan(c["phi_c"])


def test_a_point_without_a_clog_bounds_p_by_its_lower_bound():
    columns = {ccr.PHI_AXIS: [0.01, 0.1], "runs": [4, 4], "decided": [4, 4], "arches": [1, 1],
               "clogs": [0, 5], "exposure_grains": [600.0, 50.0]}
    s = ccr.load_model(Table([ccr.PHI_AXIS], columns), loads=(1e3,))["slices"][0]
    assert s["mean"][0] == math.inf and s["mean_hi"][0] == math.inf
    assert s["mean_lo"][0] == pytest.approx(2 * 600 / ccr.CHI2_INGREDIENT, rel=1e-15)
    curve = ccr.load_curve(s, 1e3, S0)
    lo, hi = cr.wilson(1, 4, ccr.Z_INGREDIENT)
    assert curve["p"][0] == 0.25 and curve["p_lo"][0] == lo
    assert curve["p_hi"][0] == pytest.approx(hi + (1 - hi) * (1 - math.exp(-990 / s["mean_lo"][0])), rel=1e-14)
    # Between the two points the rate 1/<s> is interpolated (0 at the clog-free end): the crossing
    # is where p0 + (1 - p0)(1 - exp(-990 t / 10)) = 0.5 at fraction t of the way in ln phi.
    (c,) = s["critical"]
    t = 10 * math.log(1.5) / 990
    assert c["phi_c"] == pytest.approx(math.exp(math.log(0.01) + t * math.log(10)), rel=EXACT)


# ---------------------------------------------------------------------------------------------
# Coverage on simulated recirculating runs


def simulated_point(rng, mean, p0, runs, grains):
    """Counts of /clog_rate from `runs` simulated recirculating runs: the first avalanche arches
    with p0 (else it passes s0), then exponential sizes beyond s0 of mean <s>, each ending in a
    clog, until the run's `grains` are spent (the last censored)."""
    arches = int(rng.binomial(runs, p0))
    clogs, exposure = 0, 0.0
    for _ in range(runs):
        left = grains
        while True:
            size = rng.exponential(mean)
            if size >= left:
                exposure += left
                break
            exposure += size
            clogs += 1
            left -= size + S0  # the next avalanche's first s0 grains do not count toward <s>
    return arches, clogs, exposure


def test_intervals_cover_the_truth_on_simulated_runs():
    rng = np.random.default_rng(20261225)
    a, b, p0, load = 400.0, 1.5, 0.1, 1e3
    phi = np.array([0.075, 0.15, 0.3, 0.6, 1.2])
    truth_phi_c = analytic_phi_c(a, b, p0, load)
    assert phi[2] < truth_phi_c < phi[3]
    truth_p = true_p(phi, load, a, b, lambda x: np.full_like(x, p0))
    replicates, p_covered, phi_c_covered, ends_found = 300, np.zeros(len(phi)), 0, 0
    for _ in range(replicates):
        counts = [simulated_point(rng, a * x ** -b, p0, runs=20, grains=20000) for x in phi]
        columns = {ccr.PHI_AXIS: phi, "runs": [20] * 5, "decided": [20] * 5, "arches": [c[0] for c in counts],
                   "clogs": [c[1] for c in counts], "exposure_grains": [c[2] for c in counts]}
        s = ccr.load_model(Table([ccr.PHI_AXIS], columns), loads=(load,))["slices"][0]
        curve = ccr.load_curve(s, load, S0)
        p_covered += (curve["p_lo"] <= truth_p) & (truth_p <= curve["p_hi"])
        (c,) = s["critical"]
        lo = c["phi_c_lo"] if np.isfinite(c["phi_c_lo"]) else 0.0  # an end beyond the grid: unbounded
        hi = c["phi_c_hi"] if np.isfinite(c["phi_c_hi"]) else math.inf
        phi_c_covered += lo <= truth_phi_c <= hi
        ends_found += np.isfinite(c["phi_c_lo"]) and np.isfinite(c["phi_c_hi"])
    # At least 95 % at each point by construction (the rectangle of two 97.5 % intervals; about
    # 99 % here, as a Bonferroni bound is loose); 300 replicates put the estimate within about
    # 2.5 % of 95 % (binomial sd 1.3 %). Both ends must mostly lie on the grid (97 % here), or
    # the interval says nothing: coverage alone would pass an interval as wide as the grid.
    assert np.all(p_covered / replicates >= 0.93), p_covered / replicates
    assert phi_c_covered / replicates >= 0.93, phi_c_covered / replicates
    assert ends_found / replicates >= 0.8, ends_found / replicates


def test_the_file_s_95_percent_intervals_are_reproduced():
    # At the sweep's own threshold the module's likelihood-ratio interval is the file's: the same
    # bisection as sweep/clog_rate.cpp, so that the 97.5 % ends rest on a checked computation.
    table = cr.Results(RECIRCULATE).clog_rate()
    c = table["columns"]
    compared = 0
    for i in range(len(c["runs"])):
        mean, lo, hi = ccr.mean_size_interval(c["clogs"][i], c["exposure_grains"][i], ccr.CHI2_95)
        if c["clogs"][i] > 0:
            assert (mean, lo, hi) == pytest.approx((c["mean_size"][i], c["mean_size_lo"][i], c["mean_size_hi"][i]),
                                                   rel=1e-12)
            compared += 1
        else:
            assert np.isnan(c["mean_size"][i]) and np.isnan(c["mean_size_hi"][i])
            assert lo == pytest.approx(c["mean_size_lo"][i], rel=1e-14)
        if c["decided"][i] > 0:
            assert cr.wilson(int(c["arches"][i]), int(c["decided"][i])) == (c["p0_lo"][i], c["p0_hi"][i])
    assert compared >= 1


# ---------------------------------------------------------------------------------------------
# The reader and the figure on folders the engine made


def test_the_reader_gives_clog_rate_as_the_file_holds_it():
    r = cr.Results(RECIRCULATE)
    table = r.clog_rate()
    assert table["axes"] == r.axes and table["arch_grains"] == S0
    with h5py.File(os.path.join(RECIRCULATE, "results.h5"), "r") as f:
        group = f["clog_rate"]
        names = [n for n in group if n != "arch_grains"]
        assert sorted(table["columns"]) == sorted(names)
        for n in names:
            np.testing.assert_array_equal(table["columns"][n], group[n][()], err_msg=n)
            assert table["units"][n] == group[n].attrs["units"]
        assert table["descriptions"]["mean_size"] == group.attrs["mean_size"]
    # Rows in the order of /points, with the same axis values.
    for a in r.axes:
        np.testing.assert_array_equal(table["columns"][a], r.data[f"points/{a}"])
    assert r.frame("clog_rate")["clogs"].tolist() == list(table["columns"]["clogs"])
    with pytest.raises(cr.Missing, match="no /clog_rate"):
        cr.Results(TINY).clog_rate()


def notes_of(folder, out):
    notes = os.path.join(out, "notes.json")
    done = subprocess.run(["/usr/bin/python3", "-B", PLOT, str(folder), "--only", "clog_rate", "--out", str(out),
                           "--notes", notes], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr
    with open(notes) as f:
        return json.load(f)["clog_rate"]


def test_the_figure_draws_the_model_of_the_committed_folder(tmp_path):
    drawn = notes_of(RECIRCULATE, tmp_path)
    assert "skipped" not in drawn, drawn
    assert os.path.isfile(tmp_path / "clog_rate.png")
    r = cr.Results(RECIRCULATE)
    model = ccr.load_model(r, loads=(1e3, 1500, 1e5, 1e7))
    assert len(drawn["slices"]) == len(model["slices"]) == len(set(r.grid["gravity_G"]))
    c = r.clog_rate()["columns"]
    for notes, s in zip(drawn["slices"], model["slices"]):
        assert notes["values"] == {"gravity_G": s["values"]["gravity_G"]}
        assert notes["label"] == f"g = {s['values']['gravity_G']:g} G"
        assert [p["phi"] for p in notes["points"]] == list(s["phi"])
        for p, row in zip(notes["points"], s["points"]):
            assert p["clogs"] == c["clogs"][row]
            # A point without a clog is drawn as its lower bound.
            assert p.get("lower_bound", False) == (c["clogs"][row] == 0 and p["phi"] > 0)
        assert [x["load"] for x in notes["critical"]] == [1e3, 1500, 1e5, 1e7]
        for x, y in zip(notes["critical"], s["critical"]):
            for key in ("phi_c", "phi_c_lo", "phi_c_hi"):
                assert x[key] == y[key] or (math.isnan(x[key]) and math.isnan(y[key])), (key, x, y)
            assert x["reason"] == y["reason"]
            if y["reason"] is not None:
                assert f"φc(N = {y['load']:g}): {y['reason']}" in " ".join(drawn.get("messages", []))
    assert drawn["arch_grains"] == S0
    # Provenance as every kind gives it: the sweep's name, its disks and repetitions.
    spec = json.load(open(os.path.join(RECIRCULATE, "spec.json")))
    assert f"sweep '{spec['name']}'" in drawn["caption"]
    assert f"{spec['repetitions']} repetitions per point" in drawn["caption"]
    assert drawn["title"].startswith("Clog rate")


def test_the_figure_skips_a_sweep_without_clog_rate(tmp_path):
    drawn = notes_of(TINY, tmp_path)
    assert drawn["skipped"] == "needs a recirculating sweep: results.h5 has no /clog_rate (no grid point's runs recirculate)"
    assert not os.path.exists(tmp_path / "clog_rate.png")


def test_the_figure_skips_a_recirculating_sweep_not_over_cohesion(tmp_path):
    folder = tmp_path / "other"
    folder.mkdir()
    shutil.copy(os.path.join(RECIRCULATE, "results.h5"), folder / "results.h5")
    with h5py.File(folder / "results.h5", "r+") as f:
        axes = json.loads(f["grid"].attrs["axes"])
        renamed = ["material.friction" if a == ccr.PHI_AXIS else a for a in axes]
        for group in ("grid", "points", "clog_rate"):
            f[group].move(ccr.PHI_AXIS, "material.friction")
        f["grid"].attrs["axes"] = json.dumps(renamed)
    drawn = notes_of(folder, tmp_path / "plots")
    assert drawn["skipped"].startswith("needs a grid axis material.cohesion_N_per_m")


def test_the_figure_marks_phi_c_where_the_model_puts_it(tmp_path):
    # The committed folder's counts replaced by exact ones, <s> = a phi^-b and p0 = 0.1 at each
    # gravity: the figure's phi_c(N) is then the analytic one, and it draws a crossing.
    folder = tmp_path / "exact"
    folder.mkdir()
    shutil.copy(os.path.join(RECIRCULATE, "results.h5"), folder / "results.h5")
    b, p0, weight = 1.5, 0.1, 10 ** 6
    with h5py.File(folder / "results.h5", "r+") as f:
        g = f["clog_rate"]
        phi, gravity = g[ccr.PHI_AXIS][()], g["gravity_G"][()]
        lo, hi = sorted(set(phi[phi > 0]))[:2]
        # At each gravity phi_c(1500) sits a third of the way from lo to hi in ln phi.
        target = np.exp(np.log(lo) + (np.log(hi) - np.log(lo)) * np.where(gravity == gravity.max(), 1 / 3, 2 / 3))
        a = (1500 - S0) / math.log(2 * (1 - p0)) * target ** b
        for name, values in (("runs", np.full(len(phi), weight)), ("decided", np.full(len(phi), weight)),
                             ("arches", np.full(len(phi), p0 * weight)), ("clogs", np.full(len(phi), weight))):
            g[name][...] = values.astype(np.uint64)
        g["exposure_grains"][...] = a * np.where(phi > 0, phi, 1.0) ** -b * weight
    drawn = notes_of(folder, tmp_path / "plots")
    assert len(drawn["slices"]) == 2
    for notes in drawn["slices"]:
        expected = target[gravity == notes["values"]["gravity_G"]][0]
        (c,) = [c for c in notes["critical"] if c["load"] == 1500]
        assert c["reason"] is None and c["phi_c"] == pytest.approx(expected, rel=EXACT)
        assert c["phi_c_lo"] < expected < c["phi_c_hi"]


def test_the_table_script_writes_phi_c_per_slice_and_load(tmp_path):
    out = tmp_path / "clog_rate_load.csv"
    done = subprocess.run(["/usr/bin/python3", "-B", os.path.join(ROOT, "plot", "clogmap_clog_rate.py"), RECIRCULATE,
                           "--out", str(out)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    with open(out) as f:
        rows = list(csv.DictReader(f))
    model = ccr.load_model(cr.Results(RECIRCULATE))
    expected = [(s, c) for s in model["slices"] for c in s["critical"]]
    assert len(rows) == len(expected) == 3 * len(model["slices"])
    for row, (s, c) in zip(rows, expected):
        assert float(row["gravity_G"]) == s["values"]["gravity_G"] and float(row["load_grains"]) == c["load"]
        for key in ("phi_c", "phi_c_lo", "phi_c_hi"):
            assert (row[key] == "" and math.isnan(c[key])) or float(row[key]) == c[key]
        assert row["reason"] == (c["reason"] or "")
    done = subprocess.run(["/usr/bin/python3", "-B", os.path.join(ROOT, "plot", "clogmap_clog_rate.py"), TINY],
                          capture_output=True, text=True)
    assert done.returncode == 2 and "no /clog_rate" in done.stderr


def test_a_point_without_a_clog_is_drawn_as_a_lower_bound(tmp_path):
    # The committed folder's points all clog; one edited to hold none (as the sweep writes it:
    # <s> and its upper end NaN, its lower end 2 T / 3.841).
    folder = tmp_path / "unclogged"
    folder.mkdir()
    shutil.copy(os.path.join(RECIRCULATE, "results.h5"), folder / "results.h5")
    with h5py.File(folder / "results.h5", "r+") as f:
        g = f["clog_rate"]
        row = int(np.flatnonzero(g[ccr.PHI_AXIS][()] > 0)[0])
        g["clogs"][row] = 0
        g["mean_size"][row], g["mean_size_hi"][row] = np.nan, np.nan
        g["mean_size_lo"][row] = 2 * g["exposure_grains"][row] / ccr.CHI2_95
        phi, gravity = g[ccr.PHI_AXIS][row], g["gravity_G"][row]
    drawn = notes_of(folder, tmp_path / "plots")
    bounds = [(s["values"]["gravity_G"], p["phi"]) for s in drawn["slices"] for p in s["points"] if p.get("lower_bound")]
    assert bounds == [(gravity, phi)]
    # Its P(clog | N) is then p0 at most up to the bound's: the model gives <s> = inf there.
    s = [s for s in ccr.load_model(cr.Results(folder))["slices"] if s["values"]["gravity_G"] == gravity][0]
    k = list(s["phi"]).index(phi)
    assert s["mean"][k] == math.inf and ccr.load_curve(s, 1e3, S0)["p"][k] == s["p0"][k]
