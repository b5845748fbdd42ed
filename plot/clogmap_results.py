"""One reader of a clogmap sweep folder, for the figures, the law checks, the science scripts and
notebooks: results.h5 into numpy arrays (pandas DataFrames on request), each dataset's units as
the file states them, runs.log and journal.log, and the clog probability's Wilson interval
exactly as the sweep computes it.

    import sys; sys.path.insert(0, "plot")   # the folder holding this file
    from clogmap_results import Results, wilson
    r = Results("results/fig10_grid")
    p = r.data["points/clog_probability"]     # numpy arrays, keyed by their path in results.h5
    r.units("points/clog_time_s_mean")        # "s": the dataset's own units attribute
    points = r.frame("points")                # a pandas DataFrame, one row per grid point

It sits in plot/ because that folder is what travels with the binary (`clogmap plot` runs
plot/*.py found beside it), so the figures import it from their own folder; validate/ and
science/ put plot/ on sys.path. Needs h5py and numpy; pandas only for frame(). The layout of
the file is schemas/results.md.
"""
import functools
import json
import math
import os
import zlib

import h5py
import numpy as np

G = 9.8  # m/s^2: the unit of gravity_G (results.h5 writes it "G (9.8 m/s^2)")
# The two-sided 95 % normal quantile, as sweep/aggregate.hpp's kWilsonZ95 (not the rounded 1.96),
# so that wilson() reproduces /points/clog_probability_lo and _hi bit for bit.
Z95 = 1.959963984540054
# The run statuses that decide whether a point clogs: P_clog = clogged / (runs of these).
COUNTED_STATUSES = ("drained", "clogged", "timeout", "wall_stuck")

# The tables frame() and table() build: name -> (group, which of its datasets are columns). A
# dataset is a column when it is one-dimensional, under the group and accepted by the test; the
# others (per-bin axes, a ragged list and its offsets, the other tables' columns) are read into
# Results.data only. Every column of a table must have the same length.
TABLES = {
    "points": ("points", lambda name: name not in ("throat_profile/x_m", "throat_profile/x_over_D",
                                                   "bond_number/bin_edges")),
    "tasks": ("tasks", lambda name: not name.startswith("exit_times")),
    # A grid sweep's boundary fit, one row per slice; a boundary search's, one row per outer point.
    "boundary": ("boundary", lambda name: "/" not in name and not name.startswith(("run_", "crossing_"))),
    "boundary_runs": ("boundary", lambda name: name.startswith("run_")),  # a search: one row per run
    "crossings": ("boundary", lambda name: name.startswith("crossing_")),  # a grid sweep's P = 0.5 crossings
    "law": ("boundary/law", lambda name: True),  # a search's fitted power law, one row per slice
    # A recirculating grid sweep's clog rate, one row per grid point (arch_grains is one value).
    "clog_rate": ("clog_rate", lambda name: name != "arch_grains"),
}


# The settings the similarity numbers kappa = E / (rho g <R>) and Bo = phi / (rho g <R>^2) read
# (docs/model.md §8), by their run-config paths: a boundary search whose outer axes are among them
# moves along kappa alone, every other number of the law held fixed.
SIMILARITY_AXES = ("gravity_G", "material.youngs_modulus_Pa", "particles.density_kg_m3")
COHESION_AXIS = "material.cohesion_N_per_m"


class Missing(LookupError):
    """The folder does not hold what was asked for."""


def wilson(k, n, z=Z95):
    """The Wilson score interval (lo, hi) of k successes in n > 0 trials, as sweep/aggregate.cpp's
    wilson_interval computes it, operation for operation: clamped to [0, 1], lo exactly 0 at
    k = 0 and hi exactly 1 at k = n."""
    if n <= 0:
        raise ValueError(f"wilson: {n} trials (needs at least one)")
    nn = float(n)
    p = k / nn
    z2 = z * z
    centre = (p + z2 / (2 * nn)) / (1 + z2 / nn)
    half = z * math.sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn)) / (1 + z2 / nn)
    return (0.0 if k == 0 else max(0.0, centre - half), 1.0 if k == n else min(1.0, centre + half))


def read_runs_log(folder):
    """DIR/runs.log as science/run.sh and validate/run.sh write it (results.h5 itself holds no
    wall-clock data): {command, run_time, wall_s, calls, killed, machine}, or None without one. A
    call logs "started" when it begins and its exit status when it ends; a call killed outright
    leaves only the first, and no wall time. run_time: what the recorded runs cost, summed from
    the journal when the last call ended (`clogmap status`), or None in logs older than that."""
    path = os.path.join(folder, "runs.log")
    if not os.path.isfile(path):
        return None
    lines = [line.rstrip("\n").split("\t") for line in open(path) if line.count("\t") >= 4]
    calls = [c for c in lines if c[4] != "started"]
    if not calls:
        return None
    killed, open_call = 0, False
    for c in lines:
        killed += 1 if open_call and c[4] == "started" else 0
        open_call = c[4] == "started"
    words = calls[-1][1].split()
    # The last ending line's sixth field, when it has one: the recorded runs' summed wall time.
    run_time = calls[-1][5] if len(calls[-1]) > 5 and calls[-1][5] else None
    return {"command": " ".join(["clogmap"] + words[1:]) if words else "", "run_time": run_time,
            "wall_s": sum(float(c[2].split()[0]) for c in calls if c[2].split()[0].replace(".", "", 1).isdigit()),
            "calls": len(calls), "killed": killed + (1 if open_call else 0),
            "machine": calls[-1][3].split(", load")[0]}


def read_journal(folder):
    """The task records of DIR/journal.log, in file order, as dicts (`id`, `index`, `point`,
    `repetition`, `seed`, `status`, `error`, `result`; schemas/results.md). A line whose
    checksum or JSON is bad (a write torn by a kill) is left out, as the sweep itself leaves it
    out; so is the header line."""
    records = []
    with open(os.path.join(folder, "journal.log"), "rb") as f:
        for line in f:
            line = line.rstrip(b"\n")
            if len(line) < 10 or line[8:9] != b" ":
                continue
            body = line[9:]
            try:
                if int(line[:8], 16) != zlib.crc32(body):
                    continue
                record = json.loads(body)
            except ValueError:
                continue
            if isinstance(record, dict) and "clogmap_journal" not in record:
                records.append(record)
    return records


@functools.lru_cache(maxsize=None)
def run_schema():
    """schemas/run.schema.json: the run config's defaults. Read only when a file lacks
    base_config, so that a copy of plot/ without schemas/ reads every newer file."""
    with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "schemas", "run.schema.json")) as f:
        return json.load(f)


def _column(dataset):
    if h5py.check_string_dtype(dataset.dtype) is not None:
        return np.array(dataset.asstr()[()], dtype=object)
    return dataset[()]


class Results:
    """A finished sweep folder: results.h5 read into numpy arrays, with its attributes.

    data: {path: array} for every dataset ("points/clog_probability", "tasks/status", ...);
      strings as object arrays of str, missing values NaN.
    attrs: the file's root attributes; spec and base_config (None in files written before it)
      parsed from their JSON; name (spec_name), model_version, spec_hash, material (None before
      it), size_number_fractions (a size table's, else None).
    axes: the grid's axis paths in grid order; grid: {axis: its values}.
    group_attrs: {group path: its attributes} ("boundary": axis, axis_units, ...).
    """

    def __init__(self, folder):
        self.folder = folder
        with h5py.File(os.path.join(folder, "results.h5"), "r") as f:
            self.attrs = dict(f.attrs)
            self.name = str(f.attrs["spec_name"])
            self.spec = json.loads(f.attrs["spec"])
            self.model_version = str(f.attrs["model_version"])
            self.spec_hash = str(f.attrs["spec_hash"])
            self.base_config = json.loads(f.attrs["base_config"]) if "base_config" in f.attrs else None
            self.material = str(f.attrs["material"]) if "material" in f.attrs else None
            self.size_number_fractions = (json.loads(f.attrs["base_size_number_fractions"])
                                          if "base_size_number_fractions" in f.attrs else None)
            self.axes = json.loads(f["grid"].attrs["axes"]) if "grid" in f else []
            self.grid = {a: _column(f["grid"][a]) for a in self.axes}
            self.data, self._units, self.group_attrs = {}, {}, {}

            def visit(name, obj):
                if isinstance(obj, h5py.Dataset):
                    self.data[name] = _column(obj)
                    if "units" in obj.attrs:
                        self._units[name] = str(obj.attrs["units"])
                else:
                    self.group_attrs[name] = dict(obj.attrs)
            f.visititems(visit)

    def units(self, name):
        """The units attribute of dataset `name` as results.h5 writes it: "m/s", "N/m",
        "G (9.8 m/s^2)", "1" for counts and dimensionless numbers, "none" for strings."""
        if name not in self._units:
            raise Missing(f"results.h5 has no /{name} with units")
        return self._units[name]

    def axis_units(self, path):
        """The units of a setting the sweep varies (a grid axis or the boundary search's axis)."""
        for name in (f"grid/{path}", f"points/{path}", f"tasks/{path}", f"boundary/{path}"):
            if name in self._units:
                return self._units[name]
        boundary = self.group_attrs.get("boundary", {})
        if boundary.get("axis") == path and "axis_units" in boundary:
            return str(boundary["axis_units"])
        raise Missing(f"results.h5 has no units for {path}")

    def has(self, *names):
        return all(n in self.data for n in names)

    def need(self, *names):
        for n in names:
            if n not in self.data:
                raise Missing(f"results.h5 has no /{n}")

    def table(self, name):
        """A table of TABLES as {column: 1-D array}, columns named by their path within the group
        ("clog_probability", "throat_profile/column_runs"); {} when the file has none."""
        group, is_column = TABLES[name]
        prefix = group + "/"
        columns = {}
        for path, values in self.data.items():
            if path.startswith(prefix) and np.ndim(values) == 1 and is_column(path[len(prefix):]):
                columns[path[len(prefix):]] = values
        lengths = {len(v) for v in columns.values()}
        if len(lengths) > 1:
            raise ValueError(f"results.h5: the {name} columns differ in length: {sorted(lengths)}")
        return columns

    def frame(self, name):
        """table(name) as a pandas DataFrame (row i: point, task, run or slice i); the columns'
        units in frame.attrs["units"]."""
        import pandas  # only here: everything else works without pandas

        group = TABLES[name][0]
        columns = self.table(name)
        out = pandas.DataFrame(columns)
        out.attrs["units"] = {c: self._units.get(f"{group}/{c}", "") for c in columns}
        return out

    def clog_rate(self):
        """The /clog_rate table of a recirculating grid sweep (schemas/results.md "Clog rate"), one
        row per grid point in the order of /points: {"axes": the grid's axis paths, whose values
        are columns too; "arch_grains": s0 (an int); "columns": {name: 1-D array} (the axis
        values, runs, clogs, exposure_grains, mean_size, mean_size_lo, mean_size_hi, arches,
        decided, p0, p0_lo, p0_hi, ...; NaN where the file has none, as mean_size without a
        clog); "units": {name: the dataset's units attribute}; "descriptions": the group's
        attributes in words (mean_size, p0)}. Missing in a file without one (no run
        recirculated)."""
        if "clog_rate" not in self.group_attrs:
            raise Missing("results.h5 has no /clog_rate (no grid point's runs recirculate)")
        self.need("clog_rate/arch_grains")
        columns = self.table("clog_rate")
        missing = [a for a in self.axes if a not in columns]
        if missing:
            raise Missing(f"/clog_rate lacks the axis columns {', '.join(missing)}")
        return {"axes": list(self.axes), "arch_grains": int(self.data["clog_rate/arch_grains"][0]),
                "columns": columns, "units": {c: self._units.get(f"clog_rate/{c}", "") for c in columns},
                "descriptions": {k: str(v) for k, v in self.group_attrs["clog_rate"].items()}}

    def task_axis(self, axis):
        """The value of a grid axis for every task."""
        return self.data[f"points/{axis}"][self.data["tasks/point"].astype(int)]

    def exit_times(self):
        """Every task's exit times since plug removal [s], one array per task; None in a file
        without them."""
        if "tasks/exit_times_s" not in self.data:
            return None
        times, offset = self.data["tasks/exit_times_s"], self.data["tasks/exit_times_offset"]
        return [times[offset[t]:offset[t + 1]] for t in range(len(offset) - 1)]

    def base_setting(self, *path):
        """A run-config setting every run shares (gravity_G, particles.density_kg_m3, ...): from
        results.h5's resolved base; a file written before it carried one: the spec's base, else the
        schema's default (the fast preset's)."""
        if self.base_config is not None:
            return functools.reduce(lambda node, key: node[key], path, self.base_config)
        node, schema = self.spec.get("base", {}), run_schema()
        for key in path:
            node, schema = node.get(key, {}) if isinstance(node, dict) else {}, schema["properties"][key]
        return node if not isinstance(node, dict) else schema["default"]

    def mean_radius_m(self):
        """<R>, the number-weighted mean radius of the sweep's sizes: of a size table, from the
        number fractions the engine draws from (a mass or cumulative table converted, results.h5's
        base_size_number_fractions)."""
        base = self.spec.get("base", {})
        if self.base_config is None and base.get("preset", "fast") != "fast" and \
                not base.get("particles", {}).get("diameter"):
            raise Missing("the sizes are the paper preset's and this results.h5 predates base_config: "
                          "resume the folder to rewrite it")
        distribution = self.base_setting("particles", "diameter", "distribution")
        if distribution in ("uniform_diameter", "uniform_radius"):  # one distribution (docs/model.md §1)
            return 0.25 * (self.base_setting("particles", "diameter", "min_m") +
                           self.base_setting("particles", "diameter", "max_m"))
        if distribution == "monodisperse":
            return 0.5 * self.base_setting("particles", "diameter", "median_m")
        if distribution == "table":
            rows = self.size_number_fractions
            if not rows:
                raise Missing("a size table's number fractions are not in this results.h5 (it predates "
                              "base_size_number_fractions): resume the folder to rewrite it")
            return 0.5 * sum(d * n for d, n in rows) / sum(n for _, n in rows)
        raise Missing(f"<R> is not computed for {distribution} sizes")

    def similarity_points(self):
        """A boundary search over cohesion, in similarity numbers, one entry per outer point:
        {"varying": the outer axes (of SIMILARITY_AXES), "mean_radius_m": <R>, and arrays
        "gravity_G", "material.youngs_modulus_Pa", "particles.density_kg_m3" (each an outer axis's
        values or the base's at every point), "kappa" = E / (rho g <R>), "weight_N_per_m" =
        rho g <R>^2, "bond", "bond_lo", "bond_hi" = phi_c and its 95 % interval / rho g <R>^2 (NaN
        where results.h5 has NaN: no critical value, an end beyond the searched range)}, g in m/s^2
        as the engine's gravity_m_per_s2 (gravity_G x G) and <R> from mean_radius_m(), as
        sweep/law.cpp's stiffness_number reads a config. Missing when the search is not over cohesion or an outer
        axis is not one of SIMILARITY_AXES: its points would then differ in more than kappa."""
        if "boundary" not in self.spec:
            raise Missing("not a boundary search")
        if self.spec["boundary"].get("axis") != COHESION_AXIS:
            axis = self.spec["boundary"].get("axis")
            raise Missing(f"needs a search over {COHESION_AXIS} (this one is over {axis})")
        self.need("boundary/critical", "boundary/critical_lo", "boundary/critical_hi")
        others = [a for a in self.axes if a not in SIMILARITY_AXES]
        if others:
            raise Missing(f"the outer axes {', '.join(others)} are not gravity_G, material.youngs_modulus_Pa or "
                          "particles.density_kg_m3: the points differ in more than kappa = E / (rho g <R>)")
        if not self.axes:
            raise Missing("no outer axis: the search has one point, at one kappa")
        self.need(*(f"boundary/{a}" for a in self.axes))
        critical = {s: np.asarray(self.data[f"boundary/critical{s}"], float) for s in ("", "_lo", "_hi")}
        radius = self.mean_radius_m()
        out = {"varying": list(self.axes), "mean_radius_m": radius}
        for key in SIMILARITY_AXES:
            out[key] = (np.asarray(self.data[f"boundary/{key}"], float) if key in self.axes else
                        np.full(len(critical[""]), float(self.base_setting(*key.split(".")))))
        weight = out["particles.density_kg_m3"] * out["gravity_G"] * G  # rho g [N/m^3]
        out["kappa"] = out["material.youngs_modulus_Pa"] / (weight * radius)
        out["weight_N_per_m"] = weight * radius ** 2  # rho g <R>^2: the cohesion of Bo = 1
        for s, name in (("", "bond"), ("_lo", "bond_lo"), ("_hi", "bond_hi")):
            out[name] = critical[s] / out["weight_N_per_m"]
        return out

    def runs_log(self):
        return read_runs_log(self.folder)

    def journal(self):
        return read_journal(self.folder)
