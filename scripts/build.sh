#!/usr/bin/env bash
# Configure and build gouge in build/ (Release; warnings are errors when GOUGE_WERROR=ON).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh "$@"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DGOUGE_WERROR="${GOUGE_WERROR:-OFF}" > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build -j"$(nproc)" >> build.log 2>&1 || { tail -50 build.log; exit 1; }
