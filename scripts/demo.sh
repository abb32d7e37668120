#!/usr/bin/env bash
# Build gouge and run the demo: a small DEM shear run that prints its result.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
build/coupling/gouge dem examples/demo.toml -o demo.h5
