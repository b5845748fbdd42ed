#!/bin/sh
# Remakes every picture of docs/gallery.md from the small runs committed beside this script:
#   docs/gallery/make.sh [BUILD_DIR]     (default build/; run from the repository root)
# runs/grid-default/ `clogmap sweep examples/grid_default.json` (results.h5, spec.json and CSV, no journal)
# runs/default/      the built-in boundary search, `clogmap sweep` (results.h5, spec.json, boundary.csv)
# runs/clog-moon/    `clogmap run` dumps of a hopper that clogs under lunar gravity (command in
#                    runs/clog-moon/COMMAND)
set -eu
build=${1:-build}
here=docs/gallery
out=$here/images
mkdir -p "$out"
"$build"/clogmap plot "$here"/runs/grid-default --out "$out"
"$build"/clogmap plot "$here"/runs/default --out "$out"/search   # own folder: plot removes the kinds a sweep cannot draw
for key in speed contacts bond; do
  "$build"/clogmap render "$here"/runs/clog-moon/end.lammpstrj --out "$out"/clog-moon-end-$key.png --color $key
done
"$build"/clogmap render "$here"/runs/clog-moon/plug_removal.lammpstrj --out "$out"/clog-moon-plug-size.png --color size
"$build"/clogmap render "$here"/runs/clog-moon --out "$out"/clog-moon.gif
