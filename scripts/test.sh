#!/usr/bin/env bash
# Build gouge with warnings as errors, check the formatting (.clang-format) and run the whole
# test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
GOUGE_WERROR=ON bash scripts/build.sh
find dem continuum coupling common tests \( -name '*.cpp' -o -name '*.hpp' \) -print0 |
  xargs -0 clang-format --dry-run --Werror
cd build && ctest --output-on-failure --no-tests=error -j2 --timeout 600
