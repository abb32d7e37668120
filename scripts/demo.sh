#!/usr/bin/env bash
# Build gouge and run the demo in about a minute and a half: a DEM shear run, the continuum on the same
# scene (gouge compare with the fitted NGF the repository ships: friction from the DEM, Eq. 5 and
# NGF, the profile difference, the wall tails, the regime three ways, the cost of each side), and
# one figure of the profiles (DEM, fitted NGF, NGF with its default walls, the local law).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
mkdir -p demo
build/coupling/gouge dem examples/demo.toml -o demo/dem.h5 --quiet
# NGF with the parameters the repository ships: A and each wall's fluidity ratio fitted to the
# 24 campaign-3 RBC runs (H = 96; scripts/cross_validate.py), not to this run.
echo "continuum: NGF fitted to the campaign-3 DEM runs (data/calibration/ngf_fit.toml)"
build/coupling/gouge compare demo/dem.h5 --laws data/calibration/ngf_fit.toml -o demo/compare.h5
PYTHONPATH=build/python /usr/bin/python3 scripts/demo_plot.py demo/dem.h5 demo/profile.png data/calibration/ngf_fit.toml
