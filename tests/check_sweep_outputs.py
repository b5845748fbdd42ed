#!/usr/bin/python3
"""Checks a finished sweep folder is complete and well-formed (used by `make -f Makefile.ci smoke`).

usage: /usr/bin/python3 tests/check_sweep_outputs.py DIR

Checks: every journal line has a valid CRC-32 and every task is recorded; phase_diagram.csv
has the required columns and one row per grid point with values in them (counts that add up,
a clog probability and the means every finished run defines, stds from two runs on, and each
required column filled in some row); phase_diagram.svg parses as XML; results.h5 opens with
h5py (and h5dump), has a `units` attribute on every dataset, tables of the right shapes, no
pending task and finite per-task values for every finished run. Exit status 0 when all hold,
1 otherwise.
"""
import csv
import json
import math
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
import zlib

import h5py

REQUIRED = ["repetitions", "clogged", "drained", "timeout", "unstable", "clog_probability",
            "clog_probability_lo", "clog_probability_hi", "discharged_fraction_mean",
            "flow_rate_per_s_mean", "flow_rate_per_s_std", "mean_speed_m_per_s_mean"]


def fail(message):
    print("check_sweep_outputs: FAIL: " + message)
    sys.exit(1)


def main(folder):
    spec = json.load(open(os.path.join(folder, "spec.json")))
    axes = sorted(spec["grid"])
    sizes = []
    for axis in axes:
        values = spec["grid"][axis]
        sizes.append(len(values) if isinstance(values, list) else list(values.values())[0][2])
    points = math.prod(sizes)
    repetitions = spec.get("repetitions", 16)

    lines = open(os.path.join(folder, "journal.log"), "rb").read().split(b"\n")
    if lines[-1] != b"":
        fail("journal.log does not end with a newline")
    records = []
    for n, line in enumerate(lines[:-1]):
        crc, body = line[:8], line[9:]
        if int(crc, 16) != zlib.crc32(body):
            fail("journal.log line %d: bad checksum" % (n + 1))
        records.append(json.loads(body))
    tasks = [r for r in records if "clogmap_journal" not in r]
    if len({r["id"] for r in tasks}) != points * repetitions:
        fail("journal has %d task records, expected %d" % (len(tasks), points * repetitions))

    rows = list(csv.DictReader(open(os.path.join(folder, "phase_diagram.csv"))))
    if len(rows) != points:
        fail("phase_diagram.csv has %d rows, expected %d" % (len(rows), points))
    header = list(rows[0].keys())
    if header[:len(axes)] != axes:
        fail("CSV axis columns %s, expected %s" % (header[:len(axes)], axes))
    for column in REQUIRED:
        if column not in header:
            fail("CSV lacks column " + column)
    # Defined by every finished (drained / clogged / timeout) run, so never empty where one exists.
    always = ["clog_probability", "clog_probability_lo", "clog_probability_hi", "discharged_fraction_mean",
              "mean_speed_m_per_s_mean", "packing_fraction_mean"]
    for row in rows:
        for column in ("repetitions", "clogged", "drained", "timeout", "unstable", "failed"):
            if not row[column].strip():
                fail("CSV row %s: empty %s" % (row, column))
        finished = sum(int(row[k]) for k in ("clogged", "drained", "timeout"))
        for column in always if finished else []:
            if not row[column].strip():
                fail("CSV row %s: empty %s with %d finished runs" % (row, column, finished))
            if not math.isfinite(float(row[column])):
                fail("CSV row %s: %s is not a finite number" % (row, column))
        for column in (["discharged_fraction_std", "mean_speed_m_per_s_std"] if finished >= 2 else []):
            if not row[column].strip():
                fail("CSV row %s: empty %s with %d finished runs" % (row, column, finished))
        if int(row["repetitions"]) != repetitions:
            fail("CSV row %s: repetitions %s" % (row, row["repetitions"]))
        counts = sum(int(row[k]) for k in ("clogged", "drained", "timeout", "unstable", "failed", "wall_stuck"))
        if counts != repetitions:
            fail("CSV row counts do not add up: %s" % row)
        if row["clog_probability"]:
            lo, p, hi = (float(row[k]) for k in ("clog_probability_lo", "clog_probability", "clog_probability_hi"))
            if not 0 <= lo <= p <= hi <= 1:
                fail("CSV clog probability interval out of order: %s" % row)

    for column in REQUIRED:
        if not any(row[column].strip() for row in rows):
            fail("CSV column %s is empty in every row" % column)

    svg = ET.parse(os.path.join(folder, "phase_diagram.svg")).getroot()
    if not svg.tag.endswith("svg") or len(list(svg.iter("{http://www.w3.org/2000/svg}circle"))) < 1:
        fail("phase_diagram.svg is not an SVG with points")

    h5 = os.path.join(folder, "results.h5")
    with h5py.File(h5, "r") as f:
        missing = []
        f.visititems(lambda name, obj: missing.append(name)
                     if isinstance(obj, h5py.Dataset) and "units" not in obj.attrs else None)
        if missing:
            fail("datasets without units: %s" % missing)
        if json.loads(f.attrs["spec"])["name"] != spec["name"]:
            fail("results.h5 embeds another spec")
        for key in ("software_version", "source_revision", "model_version", "spec_hash"):
            if key not in f.attrs:
                fail("results.h5 lacks attribute " + key)
        # The build's commit (CI and the tests build from a checkout), never an empty text.
        revision = f.attrs["source_revision"]
        revision = revision.decode() if isinstance(revision, bytes) else revision
        if not re.fullmatch(r"[0-9a-f]{7,40}(-dirty)?|unknown", revision):
            fail("results.h5 source_revision is %r" % revision)
        if f["points/clog_probability"].shape != (points,):
            fail("points table has shape %s" % (f["points/clog_probability"].shape,))
        if f["tasks/status"].shape != (points * repetitions,):
            fail("tasks table has shape %s" % (f["tasks/status"].shape,))
        status = [s.decode() if isinstance(s, bytes) else s for s in f["tasks/status"][()]]
        if "pending" in status:
            fail("results.h5 lists %d pending tasks" % status.count("pending"))
        finished = [i for i, s in enumerate(status) if s in ("drained", "clogged", "timeout")]
        for column in ("discharged_fraction", "mean_speed_m_per_s", "packing_fraction", "n_particles", "steps",
                       "fill_steps", "dt_s", "particle_steps", "t_drain_estimate_s", "max_time_s"):
            values = f["tasks/" + column][()]
            bad = [i for i in finished if not math.isfinite(values[i])]
            if bad:
                fail("results.h5 tasks/%s has no value for finished task(s) %s" % (column, bad))
        p = f["points/clog_probability"][()]
        runs = f["points/drained"][()] + f["points/clogged"][()] + f["points/timeout"][()]
        if any(n > 0 and not math.isfinite(v) for v, n in zip(p, runs)):
            fail("results.h5 points/clog_probability is empty at a point with finished runs")
    if subprocess.run(["h5dump", "-H", h5], stdout=subprocess.DEVNULL).returncode != 0:
        fail("h5dump cannot read results.h5")
    print("check_sweep_outputs: OK: %s: %d grid points x %d repetitions, journal, CSV, SVG and HDF5 well-formed"
          % (folder, points, repetitions))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__)
        sys.exit(2)
    main(sys.argv[1])
