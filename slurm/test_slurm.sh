#!/usr/bin/env bash
# The sweep on a real SLURM: starts a one-machine cluster (slurm/local_cluster.sh), runs the
# smoke sweep (examples/smoke.json) as a 4-shard array plus the merge job and compares the
# merged results.h5, phase_diagram.csv and phase_diagram.svg byte for byte with a
# single-process run; then, in a fresh folder, cancels one array task mid-run (scancel),
# checks that the merge job reports that shard unfinished, resubmits (only that shard runs,
# resuming from its journal) and compares again. Stops only the daemons it started.
#
#   slurm/test_slurm.sh [BUILD_DIR] [REFERENCE_DIR]
#
# REFERENCE_DIR: a finished single-process smoke sweep (`make -f Makefile.ci smoke` leaves one
# in BUILD_DIR/smoke); without it the script runs one first. Needs root, slurm-wlm and munge.
set -euo pipefail
cd "$(dirname "$0")/.."
build=$(realpath "${1:-build}")
reference=${2:-}
clogmap=$build/clogmap
spec=$PWD/examples/smoke.json
started=$(date +%s)
work=$(mktemp -d -t clogmap-slurm-test-XXXXXX)
state=$work/cluster
chmod 755 "$work"  # munged runs as its own user and must reach its folder

cleanup() {
  slurm/local_cluster.sh stop "$state" || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "slurm test: FAIL: $*" >&2
  for log in "$work"/*/slurm/logs/*.out; do
    [[ -f $log ]] && { echo "--- $log" >&2; tail -n 5 "$log" >&2; }
  done
  exit 1
}
elapsed() { echo "$(( $(date +%s) - started )) s"; }

SLURM_CONF=$(slurm/local_cluster.sh start "$state")
export SLURM_CONF
echo "slurm test: cluster up after $(elapsed)"

if [[ -z $reference ]]; then
  reference=$work/single
  "$clogmap" sweep "$spec" --out "$reference" --threads 2 --quiet
  echo "slurm test: single-process reference after $(elapsed)"
fi

# Waits until the queue is empty (array tasks and merge job done, in whatever state).
wait_idle() {
  for _ in $(seq 900); do
    [[ -z $(squeue --noheader --format=%i) ]] && return 0
    sleep 1
  done
  fail "jobs still queued after 15 minutes"
}

same_as_reference() {
  for file in results.h5 phase_diagram.csv phase_diagram.svg; do
    cmp "$reference/$file" "$1/$file" || fail "$1/$file differs from the single-process run"
  done
}

# 1. The whole array and the merge.
"$clogmap" slurm "$spec" --out "$work/a" --shards 4 --submit >"$work/a.jobs"
grep -q '^array job [0-9]*: shards 1-4$' "$work/a.jobs" || fail "first submission: $(cat "$work/a.jobs")"
wait_idle
same_as_reference "$work/a"
echo "slurm test: 4-shard array + merge identical to the single-process run after $(elapsed)"

# 2. Cancel one array task mid-run: once its shard has journalled one of its two tasks.
"$clogmap" slurm "$spec" --out "$work/b" --shards 4 --submit >"$work/b.jobs"
array=$(sed -n 's/^array job \([0-9]*\): .*/\1/p' "$work/b.jobs")
[[ -n $array ]] || fail "second submission: $(cat "$work/b.jobs")"
victim=
for _ in $(seq 1200); do
  for k in 1 2 3 4; do
    journal=$work/b/shard-$k-of-4/journal.log
    [[ -f $journal ]] || continue
    # header + one record = 2 lines; the shard's second task is still running.
    if [[ $(wc -l <"$journal") -eq 2 && $(squeue --noheader --job="${array}_$k" --format=%T 2>/dev/null) == RUNNING ]]; then
      victim=$k
      break 2
    fi
  done
  sleep 0.5
done
[[ -n $victim ]] || fail "no shard reached its first record while running"
scancel "${array}_$victim"
echo "slurm test: cancelled array task ${array}_$victim (shard $victim) mid-run after $(elapsed)"
wait_idle
[[ ! -e $work/b/results.h5 ]] || fail "the merge wrote results although shard $victim was cancelled"
grep -q "unfinished shards: $victim;" "$work/b/slurm/logs/merge.out" || fail "the merge job did not report shard $victim"

# 3. Resubmit: only the cancelled shard runs, and only its unfinished task.
"$clogmap" slurm "$spec" --out "$work/b" --shards 4 --submit >"$work/b2.jobs"
grep -q "^array job [0-9]*: shards $victim\$" "$work/b2.jobs" || fail "resubmission: $(cat "$work/b2.jobs")"
wait_idle
grep -q "1 ran now, 1 already in the journal" "$work/b/slurm/logs/shard-$victim-of-4.out" ||
  fail "the resubmitted shard did not resume from its journal"
same_as_reference "$work/b"
echo "slurm test: cancelled + resubmitted (shard $victim only) identical again after $(elapsed)"
echo "slurm test: OK in $(elapsed)"
