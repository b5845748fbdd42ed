#!/usr/bin/env python3
"""Prints the throat-profile table of a finished sweep folder (the paper's Figs 3B, 6, 7, 9).

    science/profiles.py results/fig6

One row per grid point: its axis values, how many runs drained and clogged (with the range of
disks out before the clogs), the peak of the mean profile over the drained runs, and the
flatness v(|x| = 0.4 D) / v(0) of that mean profile with its range over the drained runs.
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
        print("| " + " | ".join(axes) + " | drained / clogged | disks out (clogged) | peak [m/s] "
              "| flatness [range over drained runs] |")
        print("|" + " --- |" * (len(axes) + 4))
        for p in range(len(mean_profile)):
            mine = np.flatnonzero(point_of_task == p)
            drained = [t for t in mine if status[t] == "drained"]
            clogged = [t for t in mine if status[t] == "clogged"]
            out_text = (f"{int(min(out[clogged]))}-{int(max(out[clogged]))}" if clogged else "-")
            if drained and not np.isnan(mean_profile[p]).any():
                per_run = [flatness(run_profiles[t]) for t in drained]
                shape = (f"{np.max(mean_profile[p]):.3f} | {flatness(mean_profile[p]):.3f} "
                         f"[{np.nanmin(per_run):.3f}, {np.nanmax(per_run):.3f}]")
            else:
                shape = "- | -"
            values = " | ".join(f"{points[a][p]:g}" for a in axes)
            print(f"| {values} | {len(drained)} / {len(clogged)} | {out_text} | {shape} |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: science/profiles.py RESULTS_FOLDER")
    main(sys.argv[1])
