#!/usr/bin/env bash
# The law checks of physics.md 7.6-7.7: runs (or resumes) each validation sweep into
# results/validation/<name>/ and prints measured beside expected (validate/check.py).
# Long: hours of CPU on 2 cores. Interrupt at any time; rerunning resumes every sweep from its
# journal. `validate/run.sh NAME...` runs only the named sweeps (file names in validate/specs/).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${CLOGMAP:-build/clogmap}
out=${VALIDATION_OUT:-results/validation}
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(beverloo_gravity beverloo_orifice clog_noncohesive avalanche)
for name in "${names[@]}"; do
  spec=validate/specs/$name.json
  [ -f "$spec" ] || { echo "validate/run.sh: no spec $spec" >&2; exit 2; }
  start=$(date +%s)
  status=0
  "$bin" sweep "$spec" --out "$out/$name" || status=$?
  wall=$(( $(date +%s) - start ))
  # The sweep keeps no wall-clock data in its outputs (they are bit-identical whatever ran
  # them); what ran them, for how long and where is logged beside them, one line per call.
  mkdir -p "$out/$name"
  cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')
  printf '%s\t%s sweep %s --out %s\t%s s wall\t%s cores, %s\texit %s\n' "$(date -u +%FT%TZ)" "$bin" "$spec" \
    "$out/$name" "$wall" "$(nproc)" "$cpu" "$status" >> "$out/$name/runs.log"
  [ $status -eq 0 ] || exit $status
done
/usr/bin/python3 validate/check.py "$out"
