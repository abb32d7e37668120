#!/usr/bin/env bash
# Build gouge and run the demo in about a minute and a half: a DEM shear run, the continuum on the same
# scene (gouge compare: friction from the DEM, Eq. 5 and NGF, the profile difference, the wall
# tails, the regime three ways, the cost of each side), and one figure of the two profiles.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
mkdir -p demo
build/coupling/gouge dem examples/demo.toml -o demo/dem.h5 --quiet
build/coupling/gouge compare demo/dem.h5 -o demo/compare.h5
PYTHONPATH=build/python /usr/bin/python3 scripts/demo_plot.py demo/dem.h5 demo/profile.png
