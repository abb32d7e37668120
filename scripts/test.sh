#!/usr/bin/env bash
# Build gouge with warnings as errors, check the formatting (.clang-format), run the whole
# test suite, then the sanitized unit tests and a 10 s fuzz smoke per target
# (scripts/sanitize.sh; `GOUGE_FAST=1 scripts/test.sh` skips that part).
set -euo pipefail
cd "$(dirname "$0")/.."
GOUGE_WERROR=ON bash scripts/build.sh
find dem continuum coupling common tests \( -name '*.cpp' -o -name '*.hpp' \) -print0 |
  xargs -0 clang-format --dry-run --Werror
(cd build && ctest --output-on-failure --no-tests=error -j2 --timeout 600)
if [[ "${GOUGE_FAST:-0}" != 1 ]]; then bash scripts/sanitize.sh 10; fi
