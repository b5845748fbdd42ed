#!/usr/bin/python3
"""The law `clogmap predict` evaluates, fitted to a finished boundary search.

usage: /usr/bin/python3 science/law.py [SEARCH_DIR] [OUT_JSON]
       (default results/phi_c_of_g -> results/law/bo_c.json)

By the similarity of docs/model.md §8, phi_c = rho g <R>^2 F(kappa, ...) with the stiffness number
kappa = E / (rho g <R>): a search over g at fixed E is a search over kappa. Each outer point's
critical cohesion and 95 % interval become a static Bond number Bo_c = phi_c / (rho g <R>^2) at
its kappa, and ln Bo_c = a + b ln(kappa / kappa0) is fitted by weighted least squares (each
point weighted by its interval's width in ln, sigma = ln(hi/lo) / (2 x 1.96)), with the
covariance of (a, b), the chi-square of the residuals and its p-value (lack of fit). The file
keeps the points, the fit, the domain (the search's base run config, which `clogmap predict`
resolves to compare a user's config with) and the provenance (folder, spec hash, model
version, the commit that last changed the folder's data: results.h5, not its figures).
"""
import json
import math
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "plot"))
from clogmap_results import Missing, Results, Z95  # noqa: E402  (one reader of a results folder)


def chi2_sf(x, dof):
    """Upper tail of the chi-square distribution (series of the regularised gamma function)."""
    a, y = dof / 2.0, x / 2.0
    if y <= 0:
        return 1.0
    term = total = 1.0 / a
    for n in range(1, 500):
        term *= y / (a + n)
        total += term
        if term < 1e-15 * total:
            break
    lower = total * math.exp(-y + a * math.log(y) - math.lgamma(a))
    return max(0.0, 1.0 - lower)


def main(folder, out):
    sweep = Results(folder)
    if "boundary/critical" not in sweep.data:
        sys.exit(f"science/law.py: {folder} holds no boundary search")
    if sweep.base_setting("particles", "diameter", "distribution") != "uniform_diameter":
        sys.exit("science/law.py: only a uniform_diameter search is supported")
    try:
        similar = sweep.similarity_points()  # kappa and Bo_c as the kappa figure draws them
    except Missing as why:
        sys.exit(f"science/law.py: {folder}: {why}")
    mean_radius = similar["mean_radius_m"]
    points = []
    for k in range(len(similar["kappa"])):
        if not all(np.isfinite(similar[s][k]) for s in ("bond", "bond_lo", "bond_hi")):
            continue
        points.append({**{axis: float(similar[axis][k]) for axis in similar["varying"]},
                       **{s: float(similar[s][k]) for s in ("kappa", "bond", "bond_lo", "bond_hi")}})
    kappa = np.array([p["kappa"] for p in points])
    kappa0 = float(kappa.min())
    x = np.log(kappa / kappa0)
    y = np.log([p["bond"] for p in points])
    sigma = np.array([math.log(p["bond_hi"] / p["bond_lo"]) / (2 * Z95) for p in points])
    design = np.vstack([np.ones_like(x), x]).T
    weights = np.diag(1 / sigma ** 2)
    covariance = np.linalg.inv(design.T @ weights @ design)
    a, b = covariance @ design.T @ weights @ y
    residual = (y - design @ np.array([a, b])) / sigma
    chi2, dof = float(residual @ residual), len(points) - 2
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    data = os.path.join(os.path.abspath(folder), "results.h5")  # a redrawn figure is not new data
    revision = subprocess.run(["git", "log", "-1", "--format=%H", "--", data], capture_output=True,
                              text=True, cwd=root).stdout.strip()
    law = {
        "about": "Bo_c(kappa) for `clogmap predict`: ln Bo_c = a + b ln(kappa/kappa0), Bo_c = phi_c/(rho g <R>^2), "
                 "kappa = E/(rho g <R>); fitted by science/law.py (docs/model.md §8)",
        "format": "clogmap-law 1",
        "source": {"folder": os.path.relpath(os.path.abspath(folder), root),
                   "spec_name": str(sweep.name), "spec_hash": sweep.spec_hash, "model_version": sweep.model_version,
                   "revision": revision, "command": " ".join(["/usr/bin/python3 science/law.py"] + sys.argv[1:])},
        "domain_config": sweep.spec["base"],
        "mean_radius_m": mean_radius,
        "kappa_range": [float(kappa.min()), float(kappa.max())],
        "points": points,
        "fit": {"kappa0": kappa0, "a": float(a), "b": float(b), "covariance": covariance.tolist(),
                "chi2": chi2, "dof": dof, "p_lack_of_fit": chi2_sf(chi2, dof)},
    }
    os.makedirs(os.path.dirname(out) or ".", exist_ok=True)
    with open(out, "w") as f:
        json.dump(law, f, indent=1)
        f.write("\n")
    print(f"{out}: Bo_c = {math.exp(a):.4g} (kappa/{kappa0:.4g})^{b:.4f} +- {math.sqrt(covariance[1][1]):.4f}, "
          f"{len(points)} points, chi2 {chi2:.2f} on {dof} dof (p = {law['fit']['p_lack_of_fit']:.2f})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "results/phi_c_of_g",
                  sys.argv[2] if len(sys.argv) > 2 else "results/law/bo_c.json"))
