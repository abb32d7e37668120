#!/usr/bin/env bash
# Long fuzz runs: each libFuzzer target (built by scripts/sanitize.sh in build-asan/) for at
# least INPUTS inputs or SECONDS seconds, whichever comes first, from a scratch copy of its seed
# corpus; prints one line per target (inputs, seconds, findings). A finding leaves its crash
# input and log in build-asan/fuzz-findings/.
# Usage: scripts/fuzz.sh [INPUTS] [SECONDS]     (default 100000 inputs, 600 s per target)
set -euo pipefail
cd "$(dirname "$0")/.."
inputs=${1:-100000}
seconds=${2:-600}
[[ -x build-asan/tests/fuzz_scene ]] || bash scripts/sanitize.sh 1 > /dev/null
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/tests/fuzz/lsan.supp  # leaks inside libhdf5 on damaged files
mkdir -p build-asan/fuzz-findings
echo "| target | inputs | seconds | findings |"
echo "|---|---|---|---|"
for target in scene fit_file checkpoint result; do
  work=$(mktemp -d)
  cp -r "tests/fuzz/corpus/$target/." "$work/"
  start=$(date +%s)
  status=0
  build-asan/tests/fuzz_$target -runs="$inputs" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="build-asan/fuzz-findings/$target-" "$work" 2> "$work.log" || status=$?
  elapsed=$(($(date +%s) - start))
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work.log" | grep -o '[0-9]*$' || echo 0)
  if ((status == 0)); then finding=0; else finding="1 (build-asan/fuzz-findings/$target.log)"; cp "$work.log" "build-asan/fuzz-findings/$target.log"; fi
  echo "| fuzz_$target | $runs | $elapsed | $finding |"
  rm -rf "$work" "$work.log"
done
