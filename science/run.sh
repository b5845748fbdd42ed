#!/usr/bin/env bash
# Runs (or resumes) science sweeps into results/<name>/ and logs each call (command, wall time,
# machine, exit status) to results/<name>/runs.log: the sweep's own outputs hold no wall-clock
# data (they are bit-identical whatever ran them), so what ran them, for how long and where is
# kept beside them. Interrupt at any time; rerunning the same command resumes from the journal.
#   science/run.sh [--threads N] NAME...     NAME: a file name in science/specs/ (no .json)
# Extra environment: CLOGMAP (binary, default build/clogmap), RESULTS (default results),
# SPECS (default science/specs).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${CLOGMAP:-build/clogmap}
out_root=${RESULTS:-results}
specs=${SPECS:-science/specs}
threads=()
if [ "${1:-}" = "--threads" ]; then threads=(--threads "$2"); shift 2; fi
[ $# -gt 0 ] || { echo "usage: science/run.sh [--threads N] NAME...  (NAME: a spec in $specs/)" >&2; exit 2; }
for name in "$@"; do
  spec=$specs/$name.json
  [ -f "$spec" ] || { echo "science/run.sh: no spec $spec" >&2; exit 2; }
  out=$out_root/$name
  start=$(date +%s)
  status=0
  "$bin" sweep "$spec" --out "$out" "${threads[@]}" || status=$?
  wall=$(( $(date +%s) - start ))
  mkdir -p "$out"
  cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')
  printf '%s\t%s sweep %s --out %s %s\t%s s wall\t%s cores, %s, load %s\texit %s\n' "$(date -u +%FT%TZ)" \
    "$bin" "$spec" "$out" "${threads[*]}" "$wall" "$(nproc --all)" "$cpu" "$(cut -d' ' -f1-3 /proc/loadavg)" \
    "$status" >> "$out/runs.log"
  [ $status -eq 0 ] || exit $status
done
