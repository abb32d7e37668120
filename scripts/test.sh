#!/usr/bin/env bash
# Build gouge with warnings as errors and run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
GOUGE_WERROR=ON bash scripts/build.sh
cd build && ctest --output-on-failure -j2 --timeout 600
