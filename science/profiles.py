#!/usr/bin/env python3
"""Prints the throat-profile table of a finished sweep folder (the paper's Figs 3B, 6, 7, 9).

    science/profiles.py results/fig6

One row per grid point: its axis values, how many runs drained and clogged (with the range of
disks out before the clogs), and the shape of the point's mean profile as results.h5 holds it
and throat_profiles.png draws it (each bin the mean of every crossing it holds over the point's
runs that flowed through the throat): the number of those runs, the peak, and the flatness
v(|x| = 0.4 D) / v(0) with its range over those runs whose own profile defines one. A run that
clogged at once but let the throat's column fall out has a few stray crossings; the sweep leaves
its profile out (`/tasks/throat_profile_is_flow` = 0) and so does this table.
Flatness is the engine's own definition (engine/observe.cpp): the mean of the bins centred at
+-0.35 D and +-0.45 D over the mean of the two central bins (+-0.05 D), the bins found by their
centres in results.h5 (`/points/throat_profile/x_over_D`). Reads results.h5 only (h5py).
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "plot"))
from clogmap_results import Results  # noqa: E402  (one reader of a results folder)


def bins_at(x_over_d, *centres):
    """The indices of the bins centred at +-each of `centres` (in units of D)."""
    return list(np.flatnonzero(np.isclose(np.abs(x_over_d)[:, None], centres).any(axis=1)))


def main(folder):
    sweep = Results(folder)
    data = sweep.data
    x_over_d = data["points/throat_profile/x_over_D"]
    edge_bins, centre_bins = bins_at(x_over_d, 0.35, 0.45), bins_at(x_over_d, 0.05)

    def flatness(profile):
        centre = np.mean(profile[centre_bins])
        return np.mean(profile[edge_bins]) / centre if centre > 0 else np.nan

    axes = sweep.axes
    mean_profile = data["points/throat_profile/v_mean_m_per_s"]
    status, point_of_task, out = data["tasks/status"], data["tasks/point"], data["tasks/discharged"]
    run_profiles, runs_in = data["tasks/throat_v_m_per_s"], data["points/throat_profile/runs"]
    is_flow = data["tasks/throat_profile_is_flow"]
    print("| " + " | ".join(axes) + " | drained / clogged | disks out (clogged) "
          "| runs flowing | peak [m/s] | flatness [range over runs] |")
    print("|" + " --- |" * (len(axes) + 5))
    for p in range(len(mean_profile)):
        mine = np.flatnonzero(point_of_task == p)
        drained = [t for t in mine if status[t] == "drained"]
        clogged = [t for t in mine if status[t] == "clogged"]
        out_text = (f"{int(min(out[clogged]))}-{int(max(out[clogged]))}" if clogged else "-")
        per_run = [flatness(run_profiles[t]) for t in mine
                   if is_flow[t] and not np.isnan(run_profiles[t][edge_bins + centre_bins]).any()]
        if per_run and not np.isnan(mean_profile[p]).any():
            shape = (f"{int(np.max(runs_in[p]))} | {np.max(mean_profile[p]):.3f} | "
                     f"{flatness(mean_profile[p]):.3f} [{min(per_run):.3f}, {max(per_run):.3f}]")
        else:
            shape = "0 | - | -"
        values = " | ".join(f"{data[f'points/{a}'][p]:g}" for a in axes)
        print(f"| {values} | {len(drained)} / {len(clogged)} | {out_text} | {shape} |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: science/profiles.py RESULTS_FOLDER")
    main(sys.argv[1])
