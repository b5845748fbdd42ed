"""pytest: the bond_kappa figure (Bo_c against kappa, plot/clogmap_plot.py) says what the data say:
on the committed headline search results/phi_c_of_g/ its points are the critical cohesions of
/boundary converted here by hand, with the fitted law of results/law/bo_c.json; on copies of
tests/data/results_tiny_boundary/results.h5 edited into other searches it labels an E axis, leaves
off a law fitted elsewhere, and skips a search that is not along kappa.

    /usr/bin/python3 -m pytest tests/test_bond_kappa.py      (ctest runs it as python_bond_kappa)
"""
import json
import os
import shutil
import subprocess

import h5py
import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..")
PLOT = os.path.join(ROOT, "plot", "clogmap_plot.py")
HEADLINE = os.path.join(ROOT, "results", "phi_c_of_g")
BOUNDARY = os.path.join(HERE, "data", "results_tiny_boundary")
# The drawn numbers are the reader's arithmetic on the file's doubles; the same formulas written
# here in another order differ by rounding only.
RTOL = 1e-12


def notes_of(folder, out):
    """The --notes entry of bond_kappa for folder, drawn into out."""
    notes = os.path.join(out, "notes.json")
    done = subprocess.run(["/usr/bin/python3", "-B", PLOT, str(folder), "--only", "bond_kappa", "--out", str(out),
                           "--notes", notes], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr
    with open(notes) as f:
        return json.load(f)["bond_kappa"]


def edited_boundary(tmp_path, edit):
    """A copy of the tiny boundary search's results.h5 in tmp_path/search, changed by edit(file)."""
    folder = tmp_path / "search"
    folder.mkdir()
    shutil.copy(os.path.join(BOUNDARY, "results.h5"), folder / "results.h5")
    with h5py.File(folder / "results.h5", "r+") as f:
        edit(f)
    return folder


def rename_outer_axis(f, name, values=None):
    f["boundary"].move("gravity_G", name)
    f["grid"].move("gravity_G", name)
    f["grid"].attrs["axes"] = json.dumps([name])
    if values is not None:
        f[f"boundary/{name}"][...] = values
        f[f"grid/{name}"][...] = values


def test_headline_points_are_bo_c_and_kappa_of_each_gravity(tmp_path):
    # The fast preset's disks (docs/model.md §1): diameters uniform in 0.1-0.3 mm, so <R> = 0.1 mm;
    # rho = 400 kg/m^3, E = 60 MPa; the headline's results.h5 predates base_config and its spec
    # sets none of them.
    radius, rho, modulus = 0.1e-3, 400.0, 60e6
    with h5py.File(os.path.join(HEADLINE, "results.h5"), "r") as f:
        g = f["boundary/gravity_G"][:]
        phi = {s: f[f"boundary/critical{s}"][:] for s in ("", "_lo", "_hi")}
    drawn = notes_of(HEADLINE, tmp_path)
    assert "skipped" not in drawn and os.path.isfile(tmp_path / "bond_kappa.png")
    points = drawn["points"]
    assert [p["gravity_G"] for p in points] == list(g) == [1.0, 0.38, 0.16, 0.1, 0.05, 0.01]
    assert drawn["mean_radius_m"] == pytest.approx(radius, rel=RTOL)
    weight = rho * g * 9.8 * radius ** 2  # N/m of cohesion per unit Bond number
    np.testing.assert_allclose([p["kappa"] for p in points], modulus / (rho * g * 9.8 * radius), rtol=RTOL)
    for s, key in (("", "bond"), ("_lo", "bond_lo"), ("_hi", "bond_hi")):
        np.testing.assert_allclose([p[key] for p in points], phi[s] / weight, rtol=RTOL)
    # results/README.md's table of the headline, to its 3 significant figures.
    np.testing.assert_allclose([p["bond"] for p in points], [38.5, 83.1, 109, 107, 124, 146], rtol=5e-3)
    assert [p["label"] for p in points] == ["g = 1 G", "g = 0.38 G", "g = 0.16 G", "g = 0.1 G", "g = 0.05 G",
                                            "g = 0.01 G"]
    # The law fitted to this folder is drawn, with the file's own coefficients.
    with open(os.path.join(ROOT, "results", "law", "bo_c.json")) as f:
        law = json.load(f)
    assert "law_left_off" not in drawn
    assert drawn["law"]["A"] == pytest.approx(np.exp(law["fit"]["a"]), rel=RTOL)
    assert drawn["law"]["b"] == law["fit"]["b"] and drawn["law"]["kappa0"] == law["fit"]["kappa0"]
    assert any("stopped at their budget" in c for c in drawn["caveats"])


def test_headline_with_other_results_leaves_the_law_off(tmp_path):
    folder = tmp_path / "changed"
    folder.mkdir()
    shutil.copy(os.path.join(HEADLINE, "results.h5"), folder / "results.h5")
    with h5py.File(folder / "results.h5", "r+") as f:
        f["boundary/critical"][0] *= 2  # same spec, other results: not what the law was fitted to
    drawn = notes_of(folder, tmp_path / "plots")
    assert "law" not in drawn
    assert drawn["law_left_off"] == "results/law/bo_c.json was fitted to other results of this search (its points differ)"


def test_a_search_over_youngs_modulus_is_labelled_by_e(tmp_path):
    folder = edited_boundary(tmp_path, lambda f: rename_outer_axis(f, "material.youngs_modulus_Pa", [6e7, 6e8]))
    drawn = notes_of(folder, tmp_path / "plots")
    assert "skipped" not in drawn
    points = drawn["points"]
    assert [p["label"] for p in points] == ["E = 6e+07 Pa", "E = 6e+08 Pa"]
    # 0.4-0.6 mm disks (<R> = 0.25 mm), rho 400 kg/m^3, at the base's 1 G.
    np.testing.assert_allclose([p["kappa"] for p in points], np.array([6e7, 6e8]) / (400 * 9.8 * 0.25e-3), rtol=RTOL)
    with h5py.File(folder / "results.h5", "r") as f:
        np.testing.assert_allclose([p["bond"] for p in points], f["boundary/critical"][:] / (400 * 9.8 * 0.25e-3 ** 2),
                                   rtol=RTOL)
    assert np.isnan(points[1]["bond_hi"])  # an end beyond the searched range: a triangle, no number
    assert drawn["law_left_off"].startswith("results/law/bo_c.json was fitted to results/phi_c_of_g")


@pytest.mark.parametrize("edit, reason", [
    (lambda f: rename_outer_axis(f, "hopper.orifice_m"),
     "the outer axes hopper.orifice_m are not gravity_G, material.youngs_modulus_Pa or particles.density_kg_m3"),
    (lambda f: f.attrs.modify("spec", json.dumps(dict(json.loads(f.attrs["spec"]), boundary=dict(
        json.loads(f.attrs["spec"])["boundary"], axis="material.friction")))),
     "needs a search over material.cohesion_N_per_m (this one is over material.friction)"),
    (lambda f: f["boundary"].pop("gravity_G"), "results.h5 has no /boundary/gravity_G"),
])
def test_a_search_not_along_kappa_is_skipped(tmp_path, edit, reason):
    drawn = notes_of(edited_boundary(tmp_path, edit), tmp_path / "plots")
    assert drawn["skipped"].startswith("Bo_c(kappa) needs a search over cohesion whose outer axes vary only g, E or rho")
    assert reason in drawn["skipped"]
    assert not os.path.exists(tmp_path / "plots" / "bond_kappa.png")
