#!/usr/bin/env bash
# The continuum work-precision benchmark (gouge beside SciPy, same equations and grid) into
# data/bench/continuum.txt, the table docs/continuum.md discusses.
# Usage: scripts/bench_continuum.sh [GOUGE]   (~1 min; needs /usr/bin/python3 with python3-scipy)
set -euo pipefail
cd "$(dirname "$0")/.."
gouge=${1:-build/coupling/gouge}
mkdir -p data/bench
"$gouge" bench continuum > data/bench/continuum.txt.tmp
mv data/bench/continuum.txt.tmp data/bench/continuum.txt
cat data/bench/continuum.txt
