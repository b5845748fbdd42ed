#!/bin/bash
# In-process A/B of two commits' engines (method: bench/HISTORY.md): both are compiled into
# one binary with their top namespace renamed, built on the same filled state (a cache file of
# bench_throughput: /tmp/clogmap_bench_cache/fill_*.txt), and stepped in alternating bursts.
#
#   bench/ab/run.sh [--json] COMMIT_A COMMIT_B STATE_FILE [ROUNDS BURST WARMUP] [-- key=value ...]
#   e.g. bench/ab/run.sh 06f6e93 HEAD /tmp/clogmap_bench_cache/fill_fast_*.txt 20 2000 20000 \
#          -- preset=fast particles.count=1500 seed=1 material.cohesion_N_per_m=0.01
#
# The key=value list must describe the config the state was filled with (preset, count, seed);
# cohesion and damping may differ, as in bench_throughput's rows. --json adds one JSON line of
# the figures. Needs g++ and nlohmann json.
set -euo pipefail
JSON=
[ "${1:-}" = "--json" ] && { JSON=--json; shift; }
[ $# -ge 3 ] || { sed -n 2,11p "$0" >&2; exit 2; }
A=$1; B=$2; STATE=$3; shift 3
ROUNDS=20; BURST=2000; WARMUP=20000
if [ $# -ge 3 ] && [ "$1" != "--" ]; then ROUNDS=$1; BURST=$2; WARMUP=$3; shift 3; fi
[ "${1:-}" = "--" ] && shift
[ -f "$STATE" ] || { echo "STATE_FILE: no such file: $STATE" >&2; exit 2; }
REPO=$(git -C "$(dirname "$0")" rev-parse --show-toplevel)
HERE=$REPO/bench/ab
WORK=$(mktemp -d /tmp/clogmap_ab.XXXXXX)
trap 'git -C "$REPO" worktree remove --force "$WORK/A" >/dev/null 2>&1 || true;
      git -C "$REPO" worktree remove --force "$WORK/B" >/dev/null 2>&1 || true; rm -rf "$WORK"' EXIT
FLAGS=(-O3 -DNDEBUG -std=c++20 -fno-math-errno -ffp-contract=off -fopenmp-simd)
for side in A B; do
  commit=$([ $side = A ] && echo "$A" || echo "$B")
  git -C "$REPO" worktree add --detach "$WORK/$side" "$commit" >/dev/null 2>&1 ||
    { echo "cannot check out $commit" >&2; exit 2; }
  mkdir -p "$WORK/obj$side"
  for f in "$WORK/$side"/engine/*.cpp "$WORK/$side"/config/*.cpp "$HERE/side.cpp"; do
    echo "$side $f $WORK/obj$side/$(basename "$(dirname "$f")")_$(basename "$f" .cpp).o"
  done
done >"$WORK/sources"
# side, source, object: each tree's own headers first (then this tree's, for a header an older
# tree lacks), its namespace renamed
printf '#!/bin/bash\nexec g++ %s -I"%s/$1" -I"%s" -Dclogmap=clogmap_$1 -DSIDE=$1 -c "$2" -o "$3"\n' "${FLAGS[*]}" "$WORK" "$REPO" >"$WORK/cc"
chmod +x "$WORK/cc"
xargs -P "$(nproc)" -L1 "$WORK/cc" <"$WORK/sources"
g++ "${FLAGS[@]}" -c "$HERE/main.cpp" -o "$WORK/main.o"
g++ -o "$WORK/ab" "$WORK/main.o" "$WORK"/objA/*.o "$WORK"/objB/*.o
echo "A = $(git -C "$REPO" rev-parse --short "$A"), B = $(git -C "$REPO" rev-parse --short "$B"), state $STATE, $*"
"$WORK/ab" $JSON "$STATE" "$ROUNDS" "$BURST" "$WARMUP" "$@"
