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
+-0.35 D and +-0.45 D over the mean of the two central bins. Reads results.h5 only (h5py).
"""
import sys

import h5py
import numpy as np

EDGE_BINS, CENTRE_BINS = [0, 1, 8, 9], [4, 5]


def flatness(profile):
    centre = np.mean(profile[CENTRE_BINS])
    return np.mean(profile[EDGE_BINS]) / centre if centre > 0 else np.nan


def main(folder):
    with h5py.File(f"{folder}/results.h5", "r") as f:
        axes = list(f["grid"].keys())
        points, tasks = f["points"], f["tasks"]
        mean_profile = points["throat_profile/v_mean_m_per_s"][:]
        status = [s.decode() for s in tasks["status"][:]]
        point_of_task, out = tasks["point"][:], tasks["discharged"][:]
        run_profiles = tasks["throat_v_m_per_s"][:]
        runs_in = points["throat_profile/runs"][:]
        is_flow = tasks["throat_profile_is_flow"][:]
        print("| " + " | ".join(axes) + " | drained / clogged | disks out (clogged) "
              "| runs flowing | peak [m/s] | flatness [range over runs] |")
        print("|" + " --- |" * (len(axes) + 5))
        for p in range(len(mean_profile)):
            mine = np.flatnonzero(point_of_task == p)
            drained = [t for t in mine if status[t] == "drained"]
            clogged = [t for t in mine if status[t] == "clogged"]
            out_text = (f"{int(min(out[clogged]))}-{int(max(out[clogged]))}" if clogged else "-")
            per_run = [flatness(run_profiles[t]) for t in mine
                       if is_flow[t] and not np.isnan(run_profiles[t][EDGE_BINS + CENTRE_BINS]).any()]
            if per_run and not np.isnan(mean_profile[p]).any():
                shape = (f"{int(np.max(runs_in[p]))} | {np.max(mean_profile[p]):.3f} | "
                         f"{flatness(mean_profile[p]):.3f} [{min(per_run):.3f}, {max(per_run):.3f}]")
            else:
                shape = "0 | - | -"
            values = " | ".join(f"{points[a][p]:g}" for a in axes)
            print(f"| {values} | {len(drained)} / {len(clogged)} | {out_text} | {shape} |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: science/profiles.py RESULTS_FOLDER")
    main(sys.argv[1])
