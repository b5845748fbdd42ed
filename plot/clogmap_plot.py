#!/usr/bin/python3
"""Figures of a finished sweep, from its results.h5 (never the journal), so they can be remade
from committed results; a DIR/runs.log (science/run.sh, validate/run.sh) adds the command, wall
time and machine to every title.

usage: /usr/bin/python3 plot/clogmap_plot.py DIR [--out DIR/plots] [--format png|svg|pdf] [--notes FILE]

`clogmap plot DIR` runs this script; so does every sweep when it finishes. Each figure kind is
one function in FIGURES: it gets the loaded Sweep and returns a matplotlib figure, or raises
Missing(reason) when the sweep lacks its data, and the kind is skipped with that reason.
Exit status: 0 (figures written, some kinds perhaps skipped), 2 (DIR is not a finished sweep),
3 (matplotlib, h5py or numpy missing: plotting unavailable).

--notes FILE writes what the figures say in words, as JSON, because a picture is hard to test:
{kind: {"file", "title", "caption", "messages" (every text drawn in place of data, such as "no
flow at this point"), "caveats" (every warning about what the figure rests on), "geometry" (for
kinds whose layout is checked: positions in points from the figure's lower left corner),
"mean_radius_m" (bond_collapse, bond_kappa), "points" (bond_kappa: every point drawn, its kappa,
Bo_c, interval ends and label), "law" or "law_left_off" (bond_kappa: the fitted law drawn, or why
none), "slices" and "arch_grains" (clog_rate: per value of the other axes its label, values, points
drawn (phi, <s> and its interval, clogs, p0, "lower_bound" where none clogged) and phi_c(N) per
load as plot/clogmap_clog_rate.py gives it)} or {"skipped": reason}}. Keys absent when empty.

A recirculating grid sweep over cohesion also draws `clog_rate` (<s> against phi, and P(clog | N)
for loads of 1e3, 1e5 and 1e7 grains with phi_c(N); plot/clogmap_clog_rate.py).

A boundary search draws SEARCH_FIGURES: `boundary` (the critical value against g), `bond_collapse`
(P(clog) against the static Bond number) and `bond_kappa` (Bo_c against the stiffness number
kappa, with the law of results/law/bo_c.json when it was fitted to that search).
"""
import argparse
import functools
import json
import math
import os
import sys
import textwrap

try:
    import numpy as np
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import colors, cm, transforms
    from clogmap_results import COUNTED_STATUSES, G, SIMILARITY_AXES, Z95, Missing, Results, read_runs_log, wilson
    import clogmap_clog_rate
except ImportError as error:  # the sweep goes on without pictures
    print(f"clogmap plot: plotting unavailable: {error} (install python3-matplotlib python3-h5py)")
    sys.exit(3)

G_AXIS = "gravity_G"
ORIFICE_AXIS = "hopper.orifice_m"
PHI_AXIS = "material.cohesion_N_per_m"

plt.rcParams.update({"font.size": 9, "axes.titlesize": 9, "figure.titlesize": 10, "savefig.dpi": 110,
                     "svg.hashsalt": "clogmap", "svg.fonttype": "path"})


AXIS_LABELS = {
    G_AXIS: ("g", "G = 9.8 m/s²"),
    PHI_AXIS: ("φ", "N/m"),
    "material.friction": ("μ", "1"),
    "material.restitution": ("e", "1"),
    "hopper.orifice_m": ("D", "m"),
}


class Sweep(Results):
    """results.h5 of one sweep folder (clogmap_results.Results), and what the figure being drawn
    says in words."""

    def __init__(self, folder):
        super().__init__(folder)
        self.points = len(self.data.get("points/repetitions", []))
        # A boundary search has grid axes but no /points table: every figure kind then skips.
        self.point_axis = {a: self.data.get(f"points/{a}", []) for a in self.axes}
        self.index = {a: np.array([list(self.grid[a]).index(v) for v in self.point_axis[a]], dtype=int)
                      for a in self.axes}
        self.repetitions = self.spec.get("repetitions", 0)
        self.notes = {}  # what the figure being drawn says in words (--notes)
        self.layout_checks = []  # functions of the finished figure that record its geometry

    def shown_units(self, path):
        """An axis's units as its labels write them: AXIS_LABELS's, else results.h5's with powers
        as superscripts; "" for a number, and for a name the file gives no units (the boundary
        figure's "critical value" of a file without the search's axis)."""
        if path in AXIS_LABELS:
            units = AXIS_LABELS[path][1]
        else:
            try:
                units = self.axis_units(path).replace("^2", "²").replace("^3", "³")
            except Missing:
                units = ""
        return "" if units in ("1", "none") else units

    def axis_label(self, path):
        name = AXIS_LABELS.get(path, (path.split(".")[-1],))[0]
        units = self.shown_units(path)
        return f"{name} [{units}]" if units else name

    def short(self, path, value):
        """"name = value units" for a panel's or a curve's label (gravity in G)."""
        name = AXIS_LABELS.get(path, (path.split(".")[-1],))[0]
        units = "G" if path == G_AXIS else self.shown_units(path)
        text = value if isinstance(value, str) else f"{value:g}"
        return f"{name} = {text}" + (f" {units}" if units else "")

    def caption(self):
        """Material (the preset, or what a custom one is), N, repetitions and spec name, for
        every figure."""
        def values(key):
            if f"tasks/{key}" not in self.data:
                return []
            found = [v for v in self.data[f"tasks/{key}"].tolist() if not (isinstance(v, float) and math.isnan(v))]
            return sorted({int(v) if isinstance(v, float) and v.is_integer() else v for v in found})
        base = self.spec.get("base", {})
        presets = values("preset") or [base.get("preset", "fast")]
        counts = values("n_particles") or [base.get("particles", {}).get("count", "?")]
        runs = (f"up to {self.spec['boundary'].get('max_runs_per_point', 64)} runs per point" if "boundary" in self.spec
                else f"{self.repetitions} repetitions per point")
        material = self.material
        if material is None:  # a results.h5 from before "material": the preset, and what the spec sets apart
            own = [key for key in ("particles.diameter", "particles.density_kg_m3", "material.youngs_modulus_Pa")
                   if any(a == key or a.startswith(key + ".") for a in self.axes) or
                   functools.reduce(lambda node, k: node.get(k, {}) if isinstance(node, dict) else {},
                                    key.split("."), base) != {}]
            material = f"preset {', '.join(map(str, presets))}" + (f" with its own {', '.join(own)}" if own else "")
        return (f"sweep '{self.name}'  ·  {material}  ·  "
                f"N = {', '.join(map(str, counts))} disks  ·  {runs}")

    def say(self, text):
        """A text the figure draws in place of data: recorded for --notes, and returned."""
        self.notes.setdefault("messages", []).append(text)
        return text

    def caveat(self, text):
        """A warning about what the figure rests on: recorded for --notes, and returned."""
        self.notes.setdefault("caveats", []).append(text)
        return text

    def provenance(self):
        """What ran the sweep, for how long and where (runs.log), in two lines."""
        log = read_runs_log(self.folder)
        if log is None:
            return ""
        lost = f" (and {log['killed']} killed call(s) of unlogged length)" if log["killed"] else ""
        runs = f"; runs: {log['run_time']}" if log["run_time"] else ""
        return (f"{log['command']}\n{log['wall_s']:.0f} s wall over {log['calls']} logged call(s){lost}{runs}, "
                f"{log['machine']}")

    def numeric(self, axis):
        return np.asarray(self.grid[axis]).dtype.kind in "fiu"

    def slices(self, keep):
        """Point groups over every combination of the axes not in `keep`: [(label, points)]."""
        others = [a for a in self.axes if a not in keep]
        groups = {}
        for p in range(self.points):
            key = tuple(self.index[a][p] for a in others)
            groups.setdefault(key, []).append(p)
        out = []
        for key in sorted(groups):
            label = ", ".join(self.short(a, self.grid[a][i]) for a, i in zip(others, key))
            out.append((label, groups[key]))
        return out

    def point_count(self, status, point):
        """Runs of a status at a grid point (0 for a count a results.h5 written before it lacks)."""
        name = "points/" + status
        return self.data[name][point] if name in self.data else 0

    def runs_of(self, point, counted=True):
        """Task indices of a point (counted: drained, clogged, timeout or wall_stuck, as the point's statistics)."""
        tasks = np.flatnonzero(self.data["tasks/point"] == point)
        if counted:
            status = self.data["tasks/status"]
            tasks = [t for t in tasks if status[t] in COUNTED_STATUSES]
        return list(tasks)


def finish(fig, sweep, title):
    provenance = sweep.provenance()
    sweep.notes.update(title=title, caption=sweep.caption())
    lines = [title, sweep.caption()] + ([provenance] if provenance else [])
    # About 15 characters of 9-point text per inch: lines longer than the figure are wrapped,
    # and every wrapped line lowers the axes' top as the provenance lines do.
    width = max(20, int(15 * fig.get_figwidth()))
    wrapped = [w for line in lines for w in textwrap.wrap(line, width)]
    fig.suptitle("\n".join(wrapped), fontsize=9)
    extra = len(wrapped) - 2
    if extra > 0:
        fig.subplots_adjust(top=fig.subplotpars.top - 0.15 * extra / fig.get_figheight())
    return fig


def footnote(fig, text, top, caveats=()):
    """A 7-point note along the bottom edge, wrapped to the figure's width (about 18 characters
    per inch), with any caveats above it in dark red, then the axes laid out between them and
    `top` (the title's share is above)."""
    width = max(30, int(18 * fig.get_figwidth()))
    lines = textwrap.wrap(text, width)
    fig.text(0.01, 0.012, "\n".join(lines), fontsize=7, va="bottom")
    height = 0.012 + len(lines) * 7 * 1.3 / 72 / fig.get_figheight()
    warned = [w for c in caveats for w in textwrap.wrap("caveat: " + c, width)]
    if warned:
        fig.text(0.01, height + 0.004, "\n".join(warned), fontsize=7, va="bottom", color="#a50f15")
        height += 0.004 + len(warned) * 7 * 1.3 / 72 / fig.get_figheight()
    fig.tight_layout(rect=(0, height + 0.01, 1, top))


def log_positions(values):
    """x positions on a log10 scale for axis values; 0 (no logarithm) sits one step left of the
    smallest positive value. Returns (positions, has_zero, step)."""
    values = np.asarray(values, dtype=float)
    positive = np.log10(values[values > 0]) if np.any(values > 0) else np.array([0.0])
    ordered = np.unique(positive)
    step = np.min(np.diff(ordered)) if len(ordered) > 1 else 0.5
    zero_at = ordered[0] - 1.5 * step
    pos = np.where(values > 0, np.log10(np.where(values > 0, values, 1)), zero_at)
    return pos, bool(np.any(values <= 0)), step


def value_ticks(ax, which, values, positions):
    labels = ["0" if v <= 0 else f"{v:g}" for v in values]
    (ax.set_xticks if which == "x" else ax.set_yticks)(positions, labels)


def p_colour():
    return colors.LinearSegmentedColormap.from_list("clog", ["#2166ac", "#f7f7f7", "#b2182b"])


# ---------------------------------------------------------------------------------------------
# Figure kinds


def phase_map(sweep):
    """Clog probability over (phi, g) per slice, with the P = 0.5 crossings, their Wilson band
    and the fitted boundary (95 % confidence band when three or more crossings)."""
    if G_AXIS not in sweep.axes or PHI_AXIS not in sweep.axes:
        raise Missing(f"needs grid axes {G_AXIS} and {PHI_AXIS}")
    sweep.need("points/clog_probability")
    slices = sweep.slices([G_AXIS, PHI_AXIS])
    phis, gs = np.asarray(sweep.grid[PHI_AXIS], float), np.asarray(sweep.grid[G_AXIS], float)
    xpos, has_zero, xstep = log_positions(phis)
    ypos, _, ystep = log_positions(gs)
    fig, axes = plt.subplots(len(slices), 1, figsize=(6.4, 4.2 * len(slices)), squeeze=False)
    cmap = p_colour()
    p_all = sweep.data["points/clog_probability"]
    lo_all, hi_all = sweep.data["points/clog_probability_lo"], sweep.data["points/clog_probability_hi"]
    clogged, reps = sweep.data["points/clogged"], sweep.data["points/repetitions"]
    order_x, order_y = np.argsort(xpos), np.argsort(ypos)
    xedges = cell_edges(xpos[order_x], xstep)
    yedges = cell_edges(ypos[order_y], ystep)
    for s, (label, points) in enumerate(slices):
        ax = axes[s][0]
        grid = np.full((len(gs), len(phis)), np.nan)
        lo, hi = grid.copy(), grid.copy()
        for p in points:
            gi = int(np.flatnonzero(order_y == sweep.index[G_AXIS][p])[0])
            fi = int(np.flatnonzero(order_x == sweep.index[PHI_AXIS][p])[0])
            grid[gi, fi], lo[gi, fi], hi[gi, fi] = p_all[p], lo_all[p], hi_all[p]
            counted = sum(int(sweep.point_count(status, p)) for status in COUNTED_STATUSES)
            # In the cell's upper part: the crossing and its band run through the row's centre.
            top = yedges[gi + 1] - 0.06 * (yedges[gi + 1] - yedges[gi])
            ax.text(xpos[order_x][fi], top, f"{p_all[p]:.2f}  ({clogged[p]}/{counted})",
                    ha="center", va="top", fontsize=7,
                    color="white" if abs(p_all[p] - 0.5) > 0.35 else "black")
        mesh = ax.pcolormesh(xedges, yedges, np.ma.masked_invalid(grid), cmap=cmap, vmin=0, vmax=1,
                             edgecolors="#666", linewidth=0.5)
        mesh.set_gid(f"phase_mesh_{s}")
        # Crossings and their band: where P_clog's 95 % Wilson bounds pass 0.5 along each row.
        xs_sorted = xpos[order_x]
        crossings = []
        for gi in range(len(gs)):
            x_mid = first_rise(xs_sorted, grid[gi], phis[order_x])
            if x_mid is None:
                continue
            x_lo = first_rise(xs_sorted, hi[gi], phis[order_x])  # upper bound rises first
            x_hi = first_rise(xs_sorted, lo[gi], phis[order_x])
            y = ypos[order_y][gi]
            left = x_lo if x_lo is not None else xedges[1 if has_zero else 0]
            right = x_hi if x_hi is not None else xedges[-1]
            ax.plot([left, right], [y, y], color="black", lw=1, alpha=0.8)
            ax.plot([left, left], [y - 0.08 * ystep, y + 0.08 * ystep], color="black", lw=1)
            ax.plot([right, right], [y - 0.08 * ystep, y + 0.08 * ystep], color="black", lw=1)
            ax.plot([x_mid], [y], marker="x", color="black", ms=8, mew=2, gid=f"crossing_{s}_{gi}")
            crossings.append((y, x_mid))
        caption = fit_line(ax, sweep, s, crossings, yedges)
        if has_zero:
            ax.axvline(xedges[1], color="#333", lw=1.5)
        value_ticks(ax, "x", phis[order_x], xs_sorted)
        value_ticks(ax, "y", gs[order_y], ypos[order_y])
        ax.set_xlim(xedges[0], xedges[-1])
        ax.set_ylim(yedges[0], yedges[-1])
        ax.set_xlabel("cohesion φ [N/m] (log scale" + ("; φ = 0 in its own column" if has_zero else "") + ")")
        ax.set_ylabel("gravity g [G = 9.8 m/s²] (log scale)")
        ax.set_title((label + "\n" if label else "") + caption)
        fig.colorbar(mesh, ax=ax, label="clog probability P_clog", fraction=0.05, pad=0.03)
    footnote(fig, "cell: P_clog (clogged / counted runs); ×: P_clog = 0.5 crossing, bar: where its "
             "95 % Wilson interval contains 0.5", top=0.9)
    return finish(fig, sweep, "Phase map: clog probability")


def cell_edges(centres, step):
    """Cell boundaries halfway between sorted centres, half a step beyond the ends."""
    mids = (centres[1:] + centres[:-1]) / 2 if len(centres) > 1 else np.array([])
    return np.concatenate([[centres[0] - step / 2], mids, [centres[-1] + step / 2]])


def first_rise(x, p, values):
    """First rise of p through 0.5 along increasing x, over positive axis values only (as the
    sweep's own boundary fit), interpolated linearly in x (= log10 phi)."""
    keep = [i for i in range(len(x)) if values[i] > 0 and not math.isnan(p[i])]
    for a, b in zip(keep, keep[1:]):
        if p[a] < 0.5 <= p[b]:
            return x[a] + (0.5 - p[a]) / (p[b] - p[a]) * (x[b] - x[a])
    return None


def fit_line(ax, sweep, s, crossings, yedges):
    """The sweep's fitted boundary for slice s, and a 95 % band from the crossings' scatter."""
    if not sweep.has("boundary/intercept") or s >= len(sweep.data["boundary/intercept"]):
        return "no boundary fit"
    a, slope = sweep.data["boundary/intercept"][s], sweep.data["boundary/slope"][s]
    err = sweep.data["boundary/slope_stderr"][s]
    if math.isnan(a) or math.isnan(slope):
        return "boundary: fewer than 2 crossings, no fit"
    y = np.linspace(yedges[0], yedges[-1], 50)
    ax.plot(a + slope * y, y, "k--", lw=1.5, label="fit")
    n = len(crossings)
    if n >= 3:
        cy = np.array([c[0] for c in crossings])
        cx = np.array([c[1] for c in crossings])
        ssr = float(np.sum((cx - (a + slope * cy)) ** 2))
        sxx = float(np.sum((cy - cy.mean()) ** 2))
        t95 = {1: 12.71, 2: 4.30, 3: 3.18, 4: 2.78, 5: 2.57, 6: 2.45, 7: 2.36, 8: 2.31}.get(n - 2, 2.0)
        half = t95 * np.sqrt(ssr / (n - 2) * (1 / n + (y - cy.mean()) ** 2 / sxx))
        ax.fill_betweenx(y, a + slope * y - half, a + slope * y + half, color="black", alpha=0.12, lw=0)
    text = f"boundary log10 φc = {a:.2f} + {slope:.2f} log10 g"
    return text + (f",  s = {slope:.2f} ± {err:.2f}" if not math.isnan(err) else "  (2 crossings: no error on s)")


def throat_profiles(sweep):
    """v(x) across the throat, mean over runs with the std shaded: one panel per cohesion (the
    paper's grouping), curves coloured by g, each labelled with how many of its point's runs
    flowed through the throat (the sweep leaves out a run whose window crossings are under half
    its exits: the throat's column falling out below an arch). Each bin is the mean of every
    crossing it holds over those runs, so a run that clogged after a few crossings weighs only
    those few."""
    sweep.need("points/throat_profile/v_mean_m_per_s", "points/throat_profile/x_m")
    x_mm = sweep.data["points/throat_profile/x_m"] * 1e3
    if ORIFICE_AXIS in sweep.axes and "points/throat_profile/x_over_D" in sweep.data:
        # The bins are tenths of each point's own orifice: x differs from point to point.
        orifice = sweep.grid[ORIFICE_AXIS]
        x_of = lambda p: sweep.data["points/throat_profile/x_over_D"] * orifice[sweep.index[ORIFICE_AXIS][p]] * 1e3
    else:
        x_of = lambda p: x_mm
    vm, vs = sweep.data["points/throat_profile/v_mean_m_per_s"], sweep.data["points/throat_profile/v_std_m_per_s"]
    runs_in = sweep.data.get("points/throat_profile/runs")
    recorded = sweep.data.get("points/repetitions")

    def runs_text(p):
        if runs_in is None or recorded is None:
            return ""
        return f" ({int(np.max(runs_in[p]))} of {int(recorded[p])} runs)"

    if np.all(np.isnan(vm)):
        raise Missing(no_profile_reason(sweep, range(sweep.points)))
    colour_axis = G_AXIS if G_AXIS in sweep.axes else (sweep.axes[0] if sweep.axes else None)
    panels = sweep.slices([colour_axis] if colour_axis else [])
    cols = min(3, len(panels))
    rows = math.ceil(len(panels) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(max(3.3 * cols + 0.6, 5.5), 2.8 * rows + 0.9), squeeze=False,
                             sharex=True, sharey=True)
    values = sweep.grid[colour_axis] if colour_axis else [None]
    palette = colour_scale(colour_axis, values)
    # Headroom above the fastest curve for the legends: profiles peak on the axis and the
    # panels share y, so a legend inside the curves' range would hide the top curve.
    top, bottom = np.nanmax(vm + np.nan_to_num(vs)), np.nanmin(vm - np.nan_to_num(vs))
    curves_most = max(sum(not np.all(np.isnan(vm[p])) for p in points) for _, points in panels)
    span = (top - bottom) or max(abs(top), 1e-3)  # one flat curve: still a visible range
    axes[0][0].set_ylim(bottom - 0.05 * span, top + (0.1 + 0.09 * curves_most) * span)
    for k, (label, points) in enumerate(panels):
        ax = axes[k // cols][k % cols]
        for p in points:
            if np.all(np.isnan(vm[p])):
                continue
            v = values[sweep.index[colour_axis][p]] if colour_axis else None
            c = palette(v)
            curve = (sweep.short(colour_axis, v) if colour_axis else "all") + runs_text(p)
            ax.plot(x_of(p), vm[p], "-o", ms=2.5, color=c, label=curve, gid=f"throat_curve_{p}")
            ax.fill_between(x_of(p), vm[p] - np.nan_to_num(vs[p]), vm[p] + np.nan_to_num(vs[p]), color=c, alpha=0.2,
                            lw=0)
        ax.set_title(label or "all points")
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7, loc="upper center", framealpha=0.8)
        else:
            ax.text(0.5, 0.5, "\n".join(textwrap.wrap(sweep.say(no_profile_reason(sweep, points)), 52)), ha="center",
                    va="center", transform=ax.transAxes, color="#555", fontsize=7)
    for k in range(len(panels), rows * cols):
        axes[k // cols][k % cols].set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("x across the throat [mm] (0 = axis)")
    for row in axes:
        row[0].set_ylabel("downward speed −v_y [m/s]")
    fig.tight_layout(rect=(0, 0, 1, 0.9))
    return finish(fig, sweep, "Throat velocity profiles at mid-throat: mean over every crossing of the "
                              "runs that flowed, ±1 std over runs shaded")


# A run's throat profile counts when its window (the middle half of the flow) holds at least this
# many mid-throat crossings per exit in it: kMinCrossingsPerExit of sweep/aggregate.hpp, whose
# throat_profile_is_flow decides it (/tasks/throat_profile_is_flow).
MIN_CROSSINGS_PER_EXIT = 0.5
PROFILE_CRITERION = ("the flow criterion (mid-throat crossings in the middle half of the flow at least "
                     f"{MIN_CROSSINGS_PER_EXIT:g} per exit there)")


def no_profile_reason(sweep, points):
    """Why points have no throat profile, in words that match their runs: none let a disk out,
    or some drained or let disks out but no run's profile met the sweep's flow criterion (the
    throat's own column falling out below an arch does not)."""
    runs = [t for p in points for t in sweep.runs_of(p)]
    if not runs:
        return "no counted run (every run unstable, failed or pending)"
    status = sweep.data["tasks/status"]
    discharged = sweep.data.get("tasks/discharged")
    drained = sum(1 for t in runs if status[t] == "drained")
    let_out = sum(1 for t in runs if status[t] == "drained" or (discharged is not None and discharged[t] > 0))
    if let_out == 0:
        return f"no run flowed: none of the {len(runs)} runs let a disk out"
    if drained:
        return f"{drained} of {len(runs)} runs drained, but no run's throat profile met {PROFILE_CRITERION}"
    return (f"no run drained; {let_out} of {len(runs)} let disks out, but no run's throat profile met "
            f"{PROFILE_CRITERION}: the throat's column fell out below an arch")


def flowed(sweep, point):
    """Whether a point flowed: one of its counted runs drained, or flowed through the throat before
    it stopped (its throat profile met the sweep's flow criterion). A run whose only exits were
    the throat's own column falling out below an arch did not; a results.h5 without
    /tasks/throat_profile_is_flow counts any run that let a disk out."""
    status = sweep.data["tasks/status"]
    flow = sweep.data.get("tasks/throat_profile_is_flow")
    discharged = sweep.data.get("tasks/discharged")
    for t in sweep.runs_of(point):
        if status[t] == "drained":
            return True
        if flow is not None and flow[t]:
            return True
        if flow is None and discharged is not None and discharged[t] > 0:
            return True
    return False


def colour_scale(axis, values):
    """Colour of an axis value: a log-spaced viridis for positive numbers, tab10 otherwise."""
    if axis is None:
        return lambda v: "C0"
    vals = list(values)
    numeric = all(isinstance(v, (int, float, np.floating, np.integer)) for v in vals)
    if numeric and all(v > 0 for v in vals) and len(vals) > 1:
        norm = colors.LogNorm(min(vals), max(vals))
        return lambda v: cm.plasma(0.8 * norm(v))
    return lambda v: f"C{vals.index(v) % 10}"


def velocity_grid(sweep):
    """|v| distribution of the disks above the exit during discharge, one histogram per grid
    point laid out as the grid (rows share their speed axis); background tinted by the
    point's clog probability, so a clogged cell is a lone bar at v = 0 on red."""
    sweep.need("tasks/speed_histogram", "tasks/speed_histogram_max_m_per_s", "points/clog_probability")
    counts, vmax = sweep.data["tasks/speed_histogram"], sweep.data["tasks/speed_histogram_max_m_per_s"]
    col_axis = PHI_AXIS if PHI_AXIS in sweep.axes else (sweep.axes[-1] if sweep.axes else None)
    cols_values = list(sweep.grid[col_axis]) if col_axis else [None]
    rows = sweep.slices([col_axis] if col_axis else [])
    if G_AXIS in sweep.axes and col_axis != G_AXIS:  # high gravity on top, as a (phi, g) map reads
        rows = sorted(rows, key=lambda r: -sweep.point_axis[G_AXIS][r[1][0]])
    fig, axes = plt.subplots(len(rows), len(cols_values), squeeze=False, sharey=True,
                             figsize=(max(6.0, 1.7 * len(cols_values) + 1.2), 1.35 * len(rows) + 1.6))
    p_clog = sweep.data["points/clog_probability"]
    cmap = p_colour()
    for r, (label, points) in enumerate(rows):
        row_limit = 0.0
        for p in points:
            ax = axes[r][sweep.index[col_axis][p] if col_axis else 0]
            runs = sweep.runs_of(p)
            h = counts[runs].sum(axis=0).astype(float) if runs else np.zeros(1)
            total = h.sum()
            pc = p_clog[p]
            ax.set_facecolor(colors.to_rgba(cmap(pc), 0.4) if not math.isnan(pc) else "#ddd")
            if total == 0:
                ax.text(0.5, 0.5, "no samples", ha="center", va="center", transform=ax.transAxes, fontsize=7)
                continue
            edges = np.linspace(0, float(np.nanmax(vmax[runs])), len(h) + 1)
            ax.stairs(np.where(h > 0, h / total, 1e-9), edges, fill=True, color="#222", alpha=0.85,
                      gid=f"speed_cell_{p}")
            row_limit = max(row_limit, edges[min(len(h), int(np.searchsorted(np.cumsum(h), 0.999 * total)) + 2)])
            ax.text(0.97, 0.93, f"P_clog {pc:.2f}\n{h[0] / total:.0%} at v < {edges[1]:.2g}", ha="right", va="top",
                    transform=ax.transAxes, fontsize=6.5)
        for ax in axes[r]:
            ax.set_yscale("log")
            ax.set_ylim(1e-4, 1.5)
            ax.set_xlim(0, row_limit or 1)
            ax.tick_params(labelsize=6.5)
            ax.xaxis.set_major_locator(plt.MaxNLocator(3))
        axes[r][0].set_ylabel((label + "\n" if label else "") + "fraction", fontsize=7.5)
    for c, v in enumerate(cols_values):
        axes[0][c].set_title(sweep.short(col_axis, v) if col_axis else "", fontsize=8)
    fig.supxlabel("speed |v| of disks above the exit, sampled every 2 ms of discharge [m/s]\n"
                  "bars: fraction of samples per bin, pooled over a point's runs (log scale); "
                  "background: P_clog, blue flows, red clogs", fontsize=7.5)
    fig.tight_layout(rect=(0, 0, 1, 0.88))
    return finish(fig, sweep, "Particle-speed distributions per grid point")


def bond_numbers(sweep):
    """Granular Bond-number distributions at plug removal and during flow, log axis, the mean
    of each marked; one column per slice without the cohesion axis, curves coloured by phi. The
    engine samples "during flow" from plug removal until the run stops, so at a point whose runs
    clogged at once it holds the static arch: such a point (see flowed) gets no during-flow curve
    but a "no flow" note in its panel."""
    sweep.need("points/bond_number/bin_edges", "points/bond_number/during_flow/counts")
    edges = sweep.data["points/bond_number/bin_edges"]
    colour_axis = PHI_AXIS if PHI_AXIS in sweep.axes else None
    columns = sweep.slices([colour_axis] if colour_axis else [])
    phases = [("at_plug_removal", "at plug removal"), ("during_flow", "during flow")]
    fig, axes = plt.subplots(2, len(columns), figsize=(max(6.0, 3.6 * len(columns) + 0.6), 6.0), squeeze=False,
                             sharex=True)
    palette = colour_scale(colour_axis, sweep.grid[colour_axis] if colour_axis else [None])
    drawn = 0
    zero_only = []
    for c, (label, points) in enumerate(columns):
        for r, (key, title) in enumerate(phases):
            ax = axes[r][c]
            counts = sweep.data[f"points/bond_number/{key}/counts"]
            samples = sweep.data[f"points/bond_number/{key}/samples"]
            means = sweep.data.get(f"points/bond_number/{key}/mean")
            still = []
            for p in points:
                v = sweep.grid[colour_axis][sweep.index[colour_axis][p]] if colour_axis else None
                if key == "during_flow" and not flowed(sweep, p):
                    still.append(sweep.short(colour_axis, v) if colour_axis else None)
                    continue
                if counts[p].sum() == 0:
                    if samples[p] > 0:
                        zero_only.append(sweep.short(colour_axis, v) if colour_axis else "all")
                    continue
                col = palette(v)
                ax.stairs(counts[p] / samples[p], edges, color=col, lw=1.4,
                          label=sweep.short(colour_axis, v) if colour_axis else None, gid=f"bond_curve_{key}_{p}")
                drawn += 1
                if means is not None and not math.isnan(means[p]) and means[p] > 0:
                    ax.axvline(means[p], color=col, ls="--", lw=1)
            if still:
                named = [n for n in still if n]
                text = ("no flow at this point" if len(points) == 1 or not named else
                        "no flow at " + ", ".join(named))
                alone = len(still) == len(points)  # nothing else in the panel: the note in its middle
                ax.text(0.5 if alone else 0.97, 0.5 if alone else 0.95,
                        sweep.say(text) + "\n(no run drained or flowed through the throat): not drawn",
                        ha="center" if alone else "right", va="center" if alone else "top", transform=ax.transAxes,
                        fontsize=7, color="#555")
            ax.set_xscale("log")
            ax.grid(alpha=0.3)
            ax.set_title(f"{title}" + (f"  ({label})" if label else ""))
            if c == 0:
                ax.set_ylabel("fraction of disk samples per bin\n(4 bins per decade)")
            if r == 1:
                ax.set_xlabel("granular Bond number Bo [1] (log scale)")
        handles = axes[0][c].get_legend_handles_labels()[0]
        if handles:
            axes[0][c].legend(fontsize=7, loc="upper left")
    if drawn == 0:
        raise Missing("no disk had a positive Bond number (no cohesion in the sweep)")
    note = ("dashed: mean Bo of each curve; during flow: points with a run that drained or flowed through the "
            "throat before it stopped")
    if zero_only:
        note += f"; Bo = 0 for {', '.join(sorted(set(zero_only)))} (no cohesion), not drawn"
    footnote(fig, note + "; disks touching a neighbour between the exit and 2 D above the orifice", top=0.9)
    return finish(fig, sweep, "Granular Bond numbers Bo = Σ 3φR_eff / (2ρR³g)")


def discharge_curves(sweep):
    """Discharged count N_out(t) per run and the same against t sqrt(g / G): one row per value
    of the axis that is not gravity, curves coloured by g."""
    sweep.need("tasks/exit_times_s", "tasks/exit_times_offset", "tasks/gravity_G")
    times, offset = sweep.data["tasks/exit_times_s"], sweep.data["tasks/exit_times_offset"]
    g_task = sweep.data["tasks/gravity_G"]
    if len(times) == 0:
        raise Missing("no run discharged a disk")
    colour_axis = G_AXIS if G_AXIS in sweep.axes else None
    rows = sweep.slices([colour_axis] if colour_axis else [])
    fig, axes = plt.subplots(len(rows), 2, figsize=(8.2, 2.3 * len(rows) + 1.2), squeeze=False, sharex="col")
    palette = colour_scale(colour_axis, sweep.grid[colour_axis] if colour_axis else [None])
    for r, (label, points) in enumerate(rows):
        seen = set()
        for p in points:
            v = sweep.grid[colour_axis][sweep.index[colour_axis][p]] if colour_axis else None
            for t in sweep.runs_of(p):
                ts = times[offset[t]:offset[t + 1]]
                if len(ts) == 0:
                    continue
                n = np.arange(1, len(ts) + 1)
                name = sweep.short(colour_axis, v) if colour_axis and v not in seen else None
                seen.add(v)
                for side, ax, x in (("t", axes[r][0], ts), ("scaled", axes[r][1], ts * math.sqrt(g_task[t]))):
                    ax.step(np.concatenate([[0], x]), np.concatenate([[0], n]), where="post", color=palette(v),
                            lw=1, alpha=0.8, label=name, gid=f"discharge_{side}_{t}")
        if not seen:
            for ax in axes[r]:
                ax.text(0.5, 0.5, "no disk discharged (clogged at plug removal)", ha="center", va="center",
                        transform=ax.transAxes, color="#555")
                ax.set_yticks([])
        for ax in axes[r]:
            ax.grid(alpha=0.3)
            ax.set_ylabel("discharged N_out")
            ax.set_title(label or "all points", fontsize=8)
        if axes[r][0].get_legend_handles_labels()[0]:
            axes[r][0].legend(fontsize=7, loc="lower right")
    axes[-1][0].set_xlabel("time since plug removal t [s]")
    axes[-1][1].set_xlabel("t · sqrt(g / G) [s]  (curves collapse for φ = 0)")
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.75 / fig.get_figheight()))  # room for the two-line title
    return finish(fig, sweep, "Discharge curves, one line per run")


def clog_probability(sweep):
    """P_clog against the swept axis (cohesion when swept), one curve per value of the other
    axes, with 95 % Wilson intervals. On a log axis a value 0 has no place: it is drawn in a
    column of its own left of a break (as phase_diagram.svg does), never joined to the curve."""
    sweep.need("points/clog_probability", "points/clog_probability_lo", "points/clog_probability_hi")
    numeric = [a for a in sweep.axes if sweep.numeric(a) and len(sweep.grid[a]) > 1]
    if not numeric:
        raise Missing("no numeric axis with more than one value")
    x_axis = PHI_AXIS if PHI_AXIS in numeric else numeric[0]
    xs = np.asarray(sweep.grid[x_axis], float)
    log_x = bool(np.all(xs >= 0)) and np.count_nonzero(xs > 0) >= 2
    xpos, has_zero, step = log_positions(xs) if log_x else (xs, False, 0)
    # Halfway between the zero column and the smallest positive value (log_positions puts 0 1.5
    # steps left of it).
    break_x = float(np.min(xpos[xs > 0])) - 0.75 * step if has_zero else None
    curves = sweep.slices([x_axis])
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    p, lo, hi = (sweep.data[f"points/clog_probability{s}"] for s in ("", "_lo", "_hi"))
    drawn = []
    for k, (label, points) in enumerate(curves):
        order = sorted(points, key=lambda q: xpos[sweep.index[x_axis][q]])
        x = np.array([xpos[sweep.index[x_axis][q]] for q in order])
        shift = (k - (len(curves) - 1) / 2) * 0.015 * (np.ptp(xpos) or 1)  # keep error bars apart
        y = p[order]
        zero = np.array([xs[sweep.index[x_axis][q]] <= 0 for q in order]) if has_zero else np.zeros(len(order), bool)
        record = {"line_x": [], "zero_x": []}
        gid = f"clog_curve_{k}"
        for part, fmt in ((~zero, "-o"), (zero, "o")):
            if not part.any():
                continue
            idx = np.flatnonzero(part)
            bars = ax.errorbar(x[idx] + shift, y[idx], yerr=[y[idx] - lo[np.array(order)[idx]],
                                                             hi[np.array(order)[idx]] - y[idx]],
                               fmt=fmt, ms=4, capsize=3, color=f"C{k % 10}", label=(label or None) if gid else None)
            if gid:
                bars.lines[0].set_gid(gid)
                gid = None
            record["line_x" if fmt == "-o" else "zero_x"] = [float(v) for v in x[idx] + shift]
        drawn.append(record)
    if has_zero:
        # The break: a double rule, and nothing drawn across it.
        for dx in (-0.04, 0.04):
            ax.axvline(break_x + dx * step, color="#555", lw=0.8)
    sweep.notes["geometry"] = {"break_x": break_x, "curves": drawn}
    if log_x:
        value_ticks(ax, "x", xs, xpos)
        ax.set_xlabel(sweep.axis_label(x_axis) + " (log scale" + ("; 0 set apart at the left" if has_zero else "") + ")")
    else:
        ax.set_xlabel(sweep.axis_label(x_axis))
    ax.set_ylim(-0.03, 1.03)
    ax.set_ylabel("clog probability P_clog [1]")
    ax.axhline(0.5, color="#999", lw=0.8, ls=":")
    ax.grid(alpha=0.3)
    if any(label for label, _ in curves):
        ax.legend(fontsize=8, loc="upper left")
    footnote(fig, "bars: 95 % Wilson score interval; P_clog = clogged / (drained + clogged + timeout + wall_stuck)",
              top=0.88)
    return finish(fig, sweep, "Clog probability")


def budget_caveat(sweep, stop):
    """[the caveat] when any of a search's points stopped at its run budget (stop: each point's
    stop_reason), else []."""
    budget = sum(1 for r in stop if r == "budget")
    if not budget:
        return []
    return [sweep.caveat(f"{budget} of {len(stop)} points stopped at their budget: intervals wider "
                         "than the precision target")]


def boundary(sweep):
    """The adaptive search's critical value against the outer axis (gravity) on log axes: the
    posterior median with its 95 % interval (an end beyond the searched range drawn as an arrow
    to the range's edge, never extrapolated), every run as a dot in a lane left of its interval
    (so no run hides under the marker), and the fitted power law, with a caveat when it rests on
    fewer than 3 points or any point stopped at its budget. The legend sits outside the axes."""
    sweep.need("boundary/critical", "boundary/critical_lo", "boundary/critical_hi", "boundary/run_point",
               "boundary/run_value", "boundary/run_status", "boundary/stop_reason")
    if "boundary/gravity_G" not in sweep.data:
        raise Missing("the boundary figure needs gravity_G as the outer axis")
    attrs = sweep.group_attrs.get("boundary", {})
    axis = str(attrs.get("axis", "critical value"))
    lo_range, hi_range = sweep.spec["boundary"]["range"]
    g = np.asarray(sweep.data["boundary/gravity_G"], float)
    crit, lo, hi = (np.asarray(sweep.data[f"boundary/critical{s}"], float) for s in ("", "_lo", "_hi"))
    stop = [str(r) for r in sweep.data["boundary/stop_reason"]]
    fig, ax = plt.subplots(figsize=(7.8, 4.6))
    colours = {"clogged": "#c0392b", "drained": "#2471a3", "wall_stuck": "#17a589"}
    run_point = np.asarray(sweep.data["boundary/run_point"], int)
    run_value = np.asarray(sweep.data["boundary/run_value"], float)
    run_status = [str(st) for st in sweep.data["boundary/run_status"]]
    # Each run sits in a lane LANE_PT points left of its point's interval, spread over
    # len(SLOTS_PT) slots there so runs at one value stay apart; the marker (MARKER_PT wide) and
    # the caps (2 CAP_PT wide) end well short of the lane.
    marker_pt, cap_pt, dot_area = 5.0, 4.0, 10.0
    slots_pt = (-9.0, -12.0, -15.0, -10.5, -13.5)
    slot = np.zeros(len(run_point), int)
    for k in range(len(g)):
        mine = np.flatnonzero(run_point == k)
        slot[mine] = np.arange(len(mine)) % len(slots_pt)
    runs_drawn = []
    for status in ("drained", "wall_stuck", "clogged", "other"):
        sel = np.array([(st == status) if status != "other" else (st not in colours) for st in run_status], bool)
        labelled = False
        for j, dx in enumerate(slots_pt):
            mine = sel & (slot == j)
            if not mine.any():
                continue
            lane = transforms.offset_copy(ax.transData, fig=fig, x=dx, y=0, units="points")
            runs_drawn.append(ax.scatter(g[run_point[mine]], run_value[mine], s=dot_area, alpha=0.55,
                                         color=colours.get(status, "#888"), transform=lane, zorder=2,
                                         label=None if labelled else f"run: {status}"))
            labelled = True
    markers = []
    for k in range(len(g)):
        if not np.isfinite(crit[k]):
            continue
        bottom = lo[k] if np.isfinite(lo[k]) else lo_range
        top = hi[k] if np.isfinite(hi[k]) else hi_range
        ax.errorbar([g[k]], [crit[k]], yerr=[[crit[k] - bottom], [top - crit[k]]], fmt="ks", ms=marker_pt,
                    capsize=cap_pt, zorder=3, label="critical value, 95 % interval" if not markers else None)
        markers.append((g[k], crit[k]))
        for end, edge, marker in ((lo[k], lo_range, "v"), (hi[k], hi_range, "^")):
            if not np.isfinite(end):
                ax.plot([g[k]], [edge], marker, color="k", ms=7, zorder=3)
        ax.annotate(stop[k], (g[k], crit[k]), textcoords="offset points", xytext=(6, 4), fontsize=7)
    caveats = []
    slope = sweep.data.get("boundary/law/slope")
    if slope is not None and len(slope) and np.isfinite(slope[0]):
        a, s, se = (float(sweep.data[f"boundary/law/{k}"][0]) for k in ("intercept", "slope", "slope_stderr"))
        used = sweep.data.get("boundary/law/points")
        n = int(used[0]) if used is not None and len(used) else None
        gg = np.logspace(np.log10(g.min()), np.log10(g.max()), 50)
        err = f" +/- {se:.2f}" if np.isfinite(se) else ""
        on = f" ({n} points)" if n is not None else ""
        ax.plot(gg, 10 ** (a + s * np.log10(gg)), "k--", lw=1,
                label=f"fit{on}: log10 crit = {a:.2f} + ({s:.2f}{err}) log10 g")
        if n is not None and n < 3:
            caveats.append(sweep.caveat(f"law fitted on {n} points: a line through {n} points has no scatter "
                                        "to test it by"))
    caveats += budget_caveat(sweep, stop)
    if len(g) >= 2 and (slope is None or not len(slope) or not np.isfinite(slope[0])):
        usable = sum(1 for k in range(len(g)) if np.isfinite(crit[k]) and np.isfinite(lo[k]) and np.isfinite(hi[k]))
        caveats.append(sweep.caveat(f"no law fitted: {usable} of {len(g)} points have a critical value with both "
                                    "interval ends inside the searched range (2 needed)"))
    ax.set_xscale("log")
    ax.set_yscale("log")
    # Room beside the outermost intervals for their lanes of runs (an offset in points, which
    # autoscaling does not see).
    pad = 10 ** (0.1 * math.log10(g.max() / g.min()) + 0.1)
    ax.set_xlim(g.min() / pad, g.max() * pad)
    ax.set_ylim(lo_range / 1.5, hi_range * 1.5)
    ax.set_xlabel(sweep.axis_label("gravity_G"))
    ax.set_ylabel(sweep.axis_label(axis))
    ax.grid(alpha=0.3, which="both")
    legend = ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    footnote(fig, "triangles: interval end beyond the searched range (not extrapolated); labels: why the search "
             "stopped; dots: runs, in a lane left of their point", top=0.88, caveats=caveats)

    def geometry(fig):
        points = lambda xy: (np.asarray(xy, float) * 72.0 / fig.dpi).round(2).tolist()
        box = lambda b: points([b.x0, b.y0, b.x1, b.y1])
        sweep.notes["geometry"] = {
            "marker_pt": marker_pt, "cap_pt": cap_pt, "run_radius_pt": round(math.sqrt(dot_area / math.pi), 2),
            "markers_pt": points(ax.transData.transform(markers)) if markers else [],
            "runs_pt": [xy for c in runs_drawn for xy in points(c.get_offset_transform().transform(c.get_offsets()))],
            "axes_pt": box(ax.get_window_extent()), "legend_pt": box(legend.get_window_extent())}
    sweep.layout_checks.append(geometry)
    return finish(fig, sweep, f"Boundary search: {axis} where P_clog = {sweep.spec['boundary'].get('probability', 0.5)}")


def bond_collapse(sweep):
    """A boundary search over cohesion at several gravities: P(clog) against the static granular
    Bond number Bo = phi / (rho g <R>^2). If phi_c grows like g the gravities' curves coincide;
    if like g^0.6 they spread by g^-0.4 in Bo. Lines: each gravity's fitted logistic (posterior
    median critical value and width); dots: its runs binned by half-decades of Bo with 95 %
    Wilson intervals, at the bin's geometric mean; ticks: every run."""
    if sweep.spec["boundary"]["axis"] != PHI_AXIS:
        raise Missing("needs a search over material.cohesion_N_per_m")
    sweep.need("boundary/critical", "boundary/width", "boundary/run_point", "boundary/run_value",
               "boundary/run_status")
    crit = np.asarray(sweep.data["boundary/critical"], float)
    if "boundary/gravity_G" in sweep.data:
        g = np.asarray(sweep.data["boundary/gravity_G"], float)
    else:  # gravity is not an outer axis: the base's (or the default) at every point
        g = np.full(len(crit), float(sweep.base_setting("gravity_G")))
    crit, width = (np.asarray(sweep.data[f"boundary/{k}"], float) for k in ("critical", "width"))
    radius = sweep.mean_radius_m()
    sweep.notes["mean_radius_m"] = radius
    rho = sweep.base_setting("particles", "density_kg_m3")
    run_point = np.asarray(sweep.data["boundary/run_point"], int)
    run_value = np.asarray(sweep.data["boundary/run_value"], float)
    run_status = sweep.data["boundary/run_status"]
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    palette = plt.get_cmap("viridis")
    for k in range(len(g)):
        colour = palette(k / max(1, len(g) - 1))
        per_phi = 1.0 / (rho * g[k] * G * radius ** 2)  # Bo per N/m of cohesion
        counted = [(v * per_phi, st == "clogged") for v, st, p in zip(run_value, run_status, run_point)
                   if p == k and st in ("clogged", "drained", "wall_stuck")]
        if counted:
            log_bo = np.log10([b for b, _ in counted])
            clog = np.array([c for _, c in counted], float)
            # Every run as a tick just outside [0, 1]: clogged above, not clogged below.
            ax.scatter(10 ** log_bo, np.where(clog > 0, 1.035, -0.035) + 0.008 * (k - len(g) / 2), marker="|",
                       s=40, color=colour, alpha=0.7, linewidths=1)
            bins = np.floor(2 * log_bo)
            for b in np.unique(bins):
                inside = bins == b
                n, kc = int(inside.sum()), int(clog[inside].sum())
                lo, hi = wilson(kc, n)
                ax.errorbar([10 ** log_bo[inside].mean() * (1 + 0.04 * (k - len(g) / 2))], [kc / n],
                            yerr=[[kc / n - lo], [hi - kc / n]], fmt="o", ms=3 + 0.5 * min(n, 8), color=colour,
                            alpha=0.8, capsize=2)
        if np.isfinite(crit[k]) and np.isfinite(width[k]):
            u = np.linspace(-4 * width[k] - 1, 4 * width[k] + 1, 200)
            ax.plot(crit[k] * np.exp(u) * per_phi, 1 / (1 + np.exp(-u / width[k])), color=colour, lw=1.5,
                    label=f"g = {g[k]:g} G: Bo_c = {crit[k] * per_phi:.3g}")
        elif counted:
            ax.plot([], [], "o", color=colour, label=f"g = {g[k]:g} G: no critical value in range")
    ax.set_xscale("log")
    ax.set_ylim(-0.07, 1.07)
    ax.set_xlabel(f"static Bond number Bo = φ / (ρ g ⟨R⟩²),  ρ = {rho:g} kg/m³, ⟨R⟩ = {radius * 1e3:g} mm")
    ax.set_ylabel("P(clog)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, loc="upper left")
    footnote(fig, "lines: fitted logistic per gravity; dots: runs per half-decade of Bo (95 % Wilson); "
             "ticks: each run (top: clogged)", top=0.88)
    title = "Clog probability against the static Bond number"
    return finish(fig, sweep, title + (": do the gravities collapse?" if len(g) > 1 else f" at g = {g[0]:g} G"))

# The law `clogmap predict` evaluates (science/law.py writes it), drawn over the search it was
# fitted to; beside plot/ in the repository, absent beside an installed binary.
LAW_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "results", "law", "bo_c.json")
# How the kappa figure names what its points vary: (symbol, units as written beside a value).
SIMILARITY_LABELS = {"gravity_G": ("g", "G"), "material.youngs_modulus_Pa": ("E", "Pa"),
                     "particles.density_kg_m3": ("ρ", "kg/m³")}


def law_for(sweep, similar):
    """(the law file's JSON, None) when LAW_FILE was fitted to this very search, else (None, why).
    The same spec hash and model version say it is the same search; its points agreeing with the
    folder's (kappa and Bo_c to 1e-9) say it was fitted to these runs, not an earlier state of it."""
    if not os.path.isfile(LAW_FILE):
        return None, "no results/law/bo_c.json beside plot/"
    with open(LAW_FILE) as f:
        law = json.load(f)
    source = law.get("source", {})
    if (source.get("spec_hash"), source.get("model_version")) != (sweep.spec_hash, sweep.model_version):
        return None, (f"results/law/bo_c.json was fitted to {source.get('folder')} (spec {source.get('spec_hash')}, "
                      f"model {source.get('model_version')}), not this search (spec {sweep.spec_hash}, "
                      f"model {sweep.model_version})")
    finite = [k for k in range(len(similar["kappa"]))
              if all(np.isfinite(similar[s][k]) for s in ("bond", "bond_lo", "bond_hi"))]
    fitted = law.get("points", [])
    same = len(fitted) == len(finite) and all(
        math.isclose(p[s], similar[s][k], rel_tol=1e-9) for p, k in zip(fitted, finite)
        for s in ("kappa", "bond", "bond_lo", "bond_hi"))
    if not same:
        return None, "results/law/bo_c.json was fitted to other results of this search (its points differ)"
    return law, None


def bond_kappa(sweep):
    """F(kappa): a boundary search over cohesion whose outer points vary g, E or rho, each point's
    critical static Bond number Bo_c = phi_c / (rho g <R>^2) against its stiffness number
    kappa = E / (rho g <R>) (docs/model.md §8), on log axes, with the search's 95 % interval on
    phi_c divided by the same rho g <R>^2 (an end beyond the searched range drawn as a triangle at
    the range's edge), each point labelled by what it varies; and the law fitted to this search
    (results/law/bo_c.json, when it was fitted to these very points), Bo_c = A (kappa/kappa0)^b,
    with its 95 % band over the measured kappa. Where the points do not fall on one line, the
    Bond number alone does not decide and kappa does."""
    try:
        similar = sweep.similarity_points()
    except Missing as why:
        raise Missing(f"Bo_c(kappa) needs a search over cohesion whose outer axes vary only g, E or rho: {why}")
    sweep.need("boundary/stop_reason")
    varying = similar["varying"]
    radius = similar["mean_radius_m"]
    sweep.notes["mean_radius_m"] = radius
    kappa, bond, bond_lo, bond_hi = (similar[k] for k in ("kappa", "bond", "bond_lo", "bond_hi"))
    lo_range, hi_range = sweep.spec["boundary"]["range"]
    weight = similar["weight_N_per_m"]

    def label(k):
        return ", ".join(f"{SIMILARITY_LABELS[a][0]} = {similar[a][k]:g} {SIMILARITY_LABELS[a][1]}" for a in varying)

    fig, ax = plt.subplots(figsize=(7.0, 4.8))
    drawn = []
    for k in range(len(kappa)):
        if not np.isfinite(bond[k]):
            sweep.say(f"{label(k)}: no critical value in the searched range")
            continue
        bottom = bond_lo[k] if np.isfinite(bond_lo[k]) else lo_range / weight[k]
        top = bond_hi[k] if np.isfinite(bond_hi[k]) else hi_range / weight[k]
        ax.errorbar([kappa[k]], [bond[k]], yerr=[[bond[k] - bottom], [top - bond[k]]], fmt="ks", ms=5, capsize=4,
                    zorder=3, label="Bo_c, 95 % interval" if not drawn else None)
        for end, edge, marker in ((bond_lo[k], lo_range / weight[k], "v"), (bond_hi[k], hi_range / weight[k], "^")):
            if not np.isfinite(end):
                ax.plot([kappa[k]], [edge], marker, color="k", ms=7, zorder=3)
        # Above and below by turns: neighbouring points a fraction of a decade apart keep their labels apart.
        ax.annotate(label(k), (kappa[k], bond[k]), textcoords="offset points", xytext=(6, 4 if len(drawn) % 2 else -11),
                    fontsize=7)
        drawn.append({**{a: float(similar[a][k]) for a in varying}, "label": label(k), "kappa": float(kappa[k]),
                      "bond": float(bond[k]), "bond_lo": float(bond_lo[k]), "bond_hi": float(bond_hi[k])})
    sweep.notes["points"] = drawn
    if not drawn:
        raise Missing(sweep.say("no outer point has a critical value in the searched range"))
    law, why = law_for(sweep, similar)
    if law is not None:
        fit = law["fit"]
        kappa0, a, b = fit["kappa0"], fit["a"], fit["b"]
        (c00, c01), (_, c11) = fit["covariance"]
        kk = np.logspace(*np.log10(law["kappa_range"]), 60)
        x = np.log(kk / kappa0)
        # The band as `clogmap predict` gives it (sweep/law.cpp's Law::bond_at): ln Bo_c +- z sd.
        sd = np.sqrt(c00 + 2 * x * c01 + x * x * c11)
        ax.fill_between(kk, np.exp(a + b * x - Z95 * sd), np.exp(a + b * x + Z95 * sd), color="#2471a3", alpha=0.15,
                        lw=0, label="law's 95 % band")
        ax.plot(kk, np.exp(a + b * x), color="#2471a3", lw=1.2,
                label=f"law: Bo_c = {math.exp(a):.3g} (κ/{kappa0:.3g})^({b:.3f} ± {math.sqrt(c11):.3f}); "
                      f"χ² {fit['chi2']:.2f} on {fit['dof']} dof")
        sweep.notes["law"] = {"A": math.exp(a), "b": b, "kappa0": kappa0, "kappa_range": law["kappa_range"],
                              "source": law["source"].get("folder")}
    else:
        sweep.notes["law_left_off"] = why
    caveats = budget_caveat(sweep, [str(r) for r in sweep.data["boundary/stop_reason"]])
    fixed = [f"{SIMILARITY_LABELS[a][0]} = {similar[a][0]:g} {SIMILARITY_LABELS[a][1]}"
             for a in SIMILARITY_AXES if a not in varying]
    ax.set_xscale("log")
    ax.set_yscale("log")
    shown = np.array([d["kappa"] for d in drawn])
    pad = 10 ** (0.08 * math.log10(shown.max() / shown.min()) + 0.15)
    ax.set_xlim(shown.min() / pad, shown.max() * pad * 1.5)  # room right of the last point for its label
    ax.set_xlabel(f"stiffness number κ = E / (ρ g ⟨R⟩),  ⟨R⟩ = {radius * 1e3:g} mm" +
                  (f",  {', '.join(fixed)}" if fixed else ""))
    ax.set_ylabel("critical static Bond number Bo_c = φ_c / (ρ g ⟨R⟩²)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, loc="lower right")
    footnote(fig, "bars: the search's 95 % interval on φ_c, divided by ρ g ⟨R⟩² at each point (triangles: an end "
             "beyond the searched range, not extrapolated); labels: what each point varies" +
             ("" if law is not None else f"; no law drawn: {why}"), top=0.88, caveats=caveats)
    return finish(fig, sweep, "Critical Bond number against the stiffness number: Bo_c(κ)")


# The loads whose P(clog | N) the clog_rate figure draws; its notes give phi_c(N) for these and
# for clogmap_clog_rate.CRITICAL_LOADS.
CURVE_LOADS = (1e3, 1e5, 1e7)
LOAD_STYLES = ("-", "--", ":")


def clog_rate(sweep):
    """A recirculating grid sweep's clog rate over cohesion, one colour per value of the other
    axes (gravity): left, <s> (mean grains between clogs) against phi on log-log axes with its
    95 % likelihood-ratio interval, a point without a clog as its lower bound with an arrow up;
    right, P(clog | N) = p0 + (1 - p0)(1 - exp(-(N - s0)/<s>)) for N = 1e3, 1e5, 1e7 grains, at the
    grid points with their intervals (each ingredient at 97.5 %, so P's at least 95 %) and between
    them on the interpolation that gives phi_c(N), each phi_c(N) marked with its interval at
    P = 0.5 (plot/clogmap_clog_rate.py). phi = 0 has no place on a log axis and is named, not
    drawn."""
    try:
        table = sweep.clog_rate()
    except Missing as why:
        raise Missing(f"needs a recirculating sweep: {why}")
    loads = tuple(sorted(set(CURVE_LOADS) | set(clogmap_clog_rate.CRITICAL_LOADS)))
    model = clogmap_clog_rate.load_model(sweep, loads)
    s0, columns = model["arch_grains"], table["columns"]
    label_of = lambda values: ", ".join(sweep.short(a, v) for a, v in values.items()) or "all points"
    outer = [a for a in table["axes"] if a != PHI_AXIS]
    palette = colour_scale(outer[0] if len(outer) == 1 else None,
                           sorted({columns[outer[0]][r] for r in range(len(columns["runs"]))}) if len(outer) == 1
                           else [])
    fig, (ax_s, ax_p) = plt.subplots(1, 2, figsize=(11.0, 4.8))
    notes_slices = []
    for k, sl in enumerate(model["slices"]):
        label = label_of(sl["values"])
        colour = palette(next(iter(sl["values"].values()))) if len(outer) == 1 else f"C{k % 10}"
        phi, rows = sl["phi"], sl["points"]
        # Slices side by side around each phi (a few % in phi), so that equal <s> do not hide one
        # another; the notes keep the grid's phi.
        shift = 1 + 0.03 * (k - (len(model["slices"]) - 1) / 2)
        drawn = []
        for phi_k, r in zip(phi, rows):
            mean, lo, hi = (float(columns[c][r]) for c in ("mean_size", "mean_size_lo", "mean_size_hi"))
            point = {"phi": float(phi_k), "mean_size": mean, "mean_size_lo": lo, "mean_size_hi": hi,
                     "clogs": int(columns["clogs"][r]), "p0": float(columns["p0"][r])}
            if phi_k <= 0:
                sweep.say(f"{label}: φ = 0 not drawn on the log axis (<s> = {mean:.3g} grains)" if np.isfinite(mean)
                          else f"{label}: φ = 0 not drawn on the log axis (no clog)")
            elif np.isfinite(mean):
                ax_s.errorbar([phi_k * shift], [mean], yerr=[[mean - lo], [hi - mean]], fmt="o", color=colour, ms=5,
                              capsize=3)
            elif np.isfinite(lo) and lo > 0:  # no clog: only <s> > lo
                ax_s.plot([phi_k * shift], [lo], marker="_", color=colour, ms=10, mew=2)
                ax_s.annotate("", xy=(phi_k * shift, lo * 3), xytext=(phi_k * shift, lo),
                              arrowprops=dict(arrowstyle="->", color=colour, lw=1.2))
                point["lower_bound"] = True
            else:
                sweep.say(f"{label}: φ = {phi_k:g}: no avalanche passed s0 = {s0} grains, no <s>")
            drawn.append(point)
        finite = [(x * shift, float(columns["mean_size"][r])) for x, r in zip(phi, rows)
                  if x > 0 and np.isfinite(columns["mean_size"][r])]
        if len(finite) >= 2:
            ax_s.plot(*zip(*finite), "-", color=colour, lw=0.8, alpha=0.6)
        ax_s.plot([], [], "o", color=colour, label=label)
        crit = {c["load"]: c for c in sl["critical"]}
        for n, style in zip(CURVE_LOADS, LOAD_STYLES):
            draw_load_curve(ax_p, sl, n, s0, colour, style, crit[float(n)])
        for c in sl["critical"]:
            if c["reason"] is not None:
                sweep.say(f"{label}: φc(N = {c['load']:g}): {c['reason']}")
        notes_slices.append({"label": label, "values": {a: (v if isinstance(v, str) else float(v))
                                                          for a, v in sl["values"].items()},
                             "points": drawn, "critical": [{k: v for k, v in c.items()} for c in sl["critical"]]})
    sweep.notes["slices"] = notes_slices
    sweep.notes["arch_grains"] = s0
    for ax in (ax_s, ax_p):
        ax.set_xscale("log")
        ax.set_xlabel(sweep.axis_label(PHI_AXIS))
        ax.grid(alpha=0.3, which="both")
    ax_s.set_yscale("log")
    ax_s.set_ylabel(f"<s>: mean grains between clogs (beyond s0 = {s0})")
    ax_s.set_title("<s> with its 95 % likelihood-ratio interval (arrow: no clog, lower bound)")
    if ax_s.get_legend_handles_labels()[0]:
        ax_s.legend(fontsize=7, loc="best")
    for n, style in zip(CURVE_LOADS, LOAD_STYLES):
        ax_p.plot([], [], style, color="#444", label=f"N = {n:.0e} grains")
    ax_p.axhline(0.5, color="#888", lw=0.8)
    ax_p.set_ylim(-0.03, 1.03)
    ax_p.set_ylabel("P(clog before N grains)")
    ax_p.set_title("P(clog | N) = p0 + (1 − p0)(1 − exp(−(N − s0)/<s>)); ×: φc(N)")
    ax_p.legend(fontsize=7, loc="best")
    stated = []
    for sl in model["slices"]:
        values = [f"N = {c['load']:g}: " + (f"{c['phi_c']:.3g} [{_end(c['phi_c_lo'])}, {_end(c['phi_c_hi'])}]"
                                            if np.isfinite(c["phi_c"]) else "outside the grid")
                  for c in sl["critical"] if c["load"] in clogmap_clog_rate.CRITICAL_LOADS]
        stated.append(f"{label_of(sl['values'])}: {', '.join(values)}")
    if np.any(np.asarray(columns[PHI_AXIS], float) <= 0):
        stated.append("φ = 0 not drawn (no logarithm)")
    footnote(fig, f"{recirculation_words(sweep)}; p0: runs whose first avalanche clogged before s0 = {s0} grains; "
             "P(clog | N)'s bars: p0's Wilson and <s>'s likelihood-ratio interval each at 97.5 % (so at least "
             "95 %); between grid points ln <s> and p0 linear in ln φ; φc(N) [N/m], first rise through 0.5, "
             "interval from the bars' curves (never extrapolated): " + "; ".join(stated), top=0.84)
    return finish(fig, sweep, "Clog rate: mean grains between clogs <s>, and P(clog) for a load of N grains")


def _end(value):
    return f"{value:.3g}" if np.isfinite(value) else "outside"


def recirculation_words(sweep):
    """The recirculating runs' settings, as the base gives them."""
    words = []
    for key, text in (("recirculate_grains", "{} grains a run"), ("unclog_taps", "{} taps")):
        try:
            value = sweep.base_setting(key)
        except (KeyError, TypeError):
            continue
        if value is not None and key not in sweep.axes:
            words.append(text.format(value))
    return "recirculating runs" + (f" ({', '.join(words)})" if words else "")


def draw_load_curve(ax, sl, load, s0, colour, style, critical):
    """One slice's P(clog | N) for one load: its points with their intervals, the interpolated
    curve between them, and phi_c(N) with its interval at P = 0.5."""
    keep = [k for k in range(len(sl["phi"])) if sl["phi"][k] > 0 and sl["reason"][k] is None]
    if not keep:
        return
    curve = clogmap_clog_rate.load_curve({k: np.asarray(v)[keep] if k != "reason" else None for k, v in sl.items()
                                          if k in ("p0", "p0_lo", "p0_hi", "mean", "mean_lo", "mean_hi")},
                                         load, s0)
    x = sl["phi"][keep]
    ax.errorbar(x, curve["p"], yerr=[curve["p"] - curve["p_lo"], curve["p_hi"] - curve["p"]], fmt="o", ms=3,
                color=colour, capsize=2, lw=0.8, alpha=0.8)
    xs, ps = [], []
    for a in range(len(keep) - 1):
        for t in np.linspace(0, 1, 25):
            q, s = clogmap_clog_rate.interpolated(t, sl["p0"][keep[a]], sl["p0"][keep[a + 1]], sl["mean"][keep[a]],
                                                  sl["mean"][keep[a + 1]])
            xs.append(math.exp(math.log(x[a]) + t * (math.log(x[a + 1]) - math.log(x[a]))))
            ps.append(clogmap_clog_rate.p_clog(load, q, s, s0))
    if xs:
        ax.plot(xs, ps, style, color=colour, lw=1.2)
    if np.isfinite(critical["phi_c"]):
        lo = critical["phi_c_lo"] if np.isfinite(critical["phi_c_lo"]) else x[0]
        hi = critical["phi_c_hi"] if np.isfinite(critical["phi_c_hi"]) else x[-1]
        ax.plot([lo, hi], [0.5, 0.5], style, color=colour, lw=3, alpha=0.5)
        ax.plot([critical["phi_c"]], [0.5], "x", color=colour, ms=8, mew=2)


# name -> function; one more figure kind is one more entry.
FIGURES = {
    "phase_map": phase_map,
    "throat_profiles": throat_profiles,
    "velocity_distributions": velocity_grid,
    "bond_numbers": bond_numbers,
    "discharge_curves": discharge_curves,
    "clog_probability": clog_probability,
    "boundary": boundary,
    "bond_collapse": bond_collapse,
    "bond_kappa": bond_kappa,
    "clog_rate": clog_rate,
}
SEARCH_FIGURES = ("boundary", "bond_collapse", "bond_kappa")  # the kinds a boundary search draws (no grid points)
FORMATS = ("png", "svg", "pdf")


def main(argv):
    parser = argparse.ArgumentParser(prog="clogmap plot", description=__doc__.split("\n")[0])
    parser.add_argument("dir")
    parser.add_argument("--out", default=None)
    parser.add_argument("--format", default="png", choices=FORMATS)
    parser.add_argument("--only", default=None, help="comma-separated figure kinds")
    parser.add_argument("--notes", default=None, help="write what each figure says in words to this JSON file")
    args = parser.parse_args(argv)
    h5 = os.path.join(args.dir, "results.h5")
    if not os.path.isfile(h5):
        print(f"clogmap plot: {args.dir}: not a finished sweep folder (no results.h5)")
        return 2
    out = args.out or os.path.join(args.dir, "plots")
    os.makedirs(out, exist_ok=True)
    try:
        sweep = Sweep(args.dir)
    except (OSError, KeyError, ValueError) as error:
        print(f"clogmap plot: {h5}: not a clogmap results file ({error})")
        return 2
    kinds = args.only.split(",") if args.only else list(FIGURES)
    written, skipped, notes = [], [], {}
    for name in kinds:
        sweep.notes, sweep.layout_checks = {}, []
        target = os.path.join(out, f"{name}.{args.format}")
        for fmt in FORMATS:  # a figure this sweep cannot make must not survive from an older one
            stale = os.path.join(out, f"{name}.{fmt}")
            if os.path.exists(stale):
                os.remove(stale)
        try:
            if name not in FIGURES:
                raise Missing(f"unknown figure kind (known: {', '.join(FIGURES)})")
            if sweep.points == 0 and name not in SEARCH_FIGURES:
                raise Missing("results.h5 has no grid points (/points)")
            if name in SEARCH_FIGURES and "boundary" not in sweep.spec:
                raise Missing("not a boundary search")
            fig = FIGURES[name](sweep)
        except Missing as why:
            skipped.append(f"{name} ({why})")
            notes[name] = {"skipped": str(why)}
            continue
        except Exception as error:  # one broken figure must not cost the others
            plt.close("all")
            skipped.append(f"{name} (failed: {type(error).__name__}: {error})")
            notes[name] = {"skipped": f"failed: {type(error).__name__}: {error}"}
            continue
        if args.notes and sweep.layout_checks:
            fig.canvas.draw()
            for check in sweep.layout_checks:
                check(fig)
        notes[name] = dict(sweep.notes, file=os.path.basename(target))
        tmp = os.path.join(out, f".{name}.tmp.{args.format}")
        fig.savefig(tmp, format=args.format, metadata={"Date": None} if args.format in ("svg", "pdf") else None)
        plt.close(fig)
        os.replace(tmp, target)
        written.append(os.path.basename(target))
    print(f"clogmap plot: {len(written)} figure(s) in {out}: {', '.join(written)}")
    if skipped:
        print(f"clogmap plot: skipped: {'; '.join(skipped)}")
    if args.notes:
        with open(args.notes, "w") as f:
            json.dump(notes, f, indent=1, sort_keys=True, ensure_ascii=False)
            f.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
