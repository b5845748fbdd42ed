#!/usr/bin/env bash
# The law checks of docs/model.md §7.6-7.7: runs (or resumes) each validation sweep into
# results/validation/<name>/ (science/run.sh: logged to its runs.log) and prints measured
# beside expected (validate/check.py). Long: hours of CPU on 2 cores. Interrupt at any time;
# rerunning resumes every sweep from its journal. `validate/run.sh NAME...` runs only the
# named sweeps (file names in validate/specs/). They are deliberate: science/run.sh starts each
# with --yes, past the cost gate of `clogmap sweep`.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${VALIDATION_OUT:-results/validation}
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(beverloo_gravity beverloo_orifice clog_noncohesive avalanche avalanche_first dt_convergence dt_convergence_quarter)
RESULTS=$out SPECS=validate/specs science/run.sh "${names[@]}"
/usr/bin/python3 validate/check.py "$out"
