#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer build (clang) of the unit tests and the fuzz
# targets in build-asan/, then the sanitized unit tests that need no long DEM run (label-free
# filter below), a fuzz smoke of each target from its seed corpus (tests/fuzz/corpus), and a
# ThreadSanitizer build (build-tsan/) of the DEM tests that run the OpenMP team on two threads.
# Usage: scripts/sanitize.sh [SECONDS_PER_TARGET]   (default 15; scripts/test.sh runs it)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-15}
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DGOUGE_SANITIZE=ON -DGOUGE_FUZZ=ON -DGOUGE_MPI=OFF -DGOUGE_PYTHON=OFF > build-asan.log 2>&1 || { cat build-asan.log; exit 1; }
cmake --build build-asan -j"$(nproc)" --target continuum_tests coupling_tests dem_tests fuzz_scene fuzz_fit_file \
  fuzz_checkpoint fuzz_result >> build-asan.log 2>&1 || { tail -40 build-asan.log; exit 1; }
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/tests/fuzz/lsan.supp  # leaks inside libhdf5 on damaged files
# The unit tests under the sanitizers: all continuum and coupling tests, and the DEM tests that
# do not prepare large samples (the rest run unsanitized in the main suite).
build-asan/tests/continuum_tests --gtest_brief=1
# (less the two long runs of both DEM engines and the verdict's DEM runs; the LAMMPS readers and the deck's step check stay;
# less EngineVersion: its checksums are those of the GCC release build, and this clang build rounds
# the sheared state differently)
build-asan/tests/coupling_tests --gtest_brief=1 --gtest_filter='-LammpsEngine.*Agree:RunVerdict.*:EngineVersion.*'
build-asan/tests/dem_tests --gtest_brief=1 \
  --gtest_filter='ContactLaw.*:SizeDistribution.*:SteadyState.*:TimeSeries.*:SteadyVerdict.*:SlabGeometry.*:NeighbourList.*:SpatialSort.*:ShearRun.EveryGrain*'
# Fuzz smoke: each target from its committed seeds for a few seconds, on a scratch copy of the
# corpus (new inputs it finds are not written into the repository).
for target in scene fit_file checkpoint result; do
  work=$(mktemp -d)
  cp -r "tests/fuzz/corpus/$target/." "$work/"
  build-asan/tests/fuzz_$target -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    "$work" 2> "$work.log" || { tail -60 "$work.log"; echo "fuzz_$target: FINDING (log above)"; exit 1; }
  echo "fuzz_$target: $(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work.log" | grep -o '[0-9]*$') inputs in ${seconds} s, no finding"
  rm -rf "$work" "$work.log"
done
# ThreadSanitizer on the DEM's OpenMP team (clang with LLVM's libomp, whose runtime TSan
# understands; GCC's libgomp is not instrumented and reports its own barriers): the tests that
# step or rebuild on two threads. Any report fails. Debian's libomp itself is not instrumented:
# ignore_noninstrumented_modules keeps its internal locks out (they were reported under load),
# while a race in gouge's own (instrumented) code is still reported: a deliberate shared += 1 in
# an omp parallel region is.
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS=-fsanitize=thread -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread -DGOUGE_MPI=OFF -DGOUGE_PYTHON=OFF \
  > build-tsan.log 2>&1 || { cat build-tsan.log; exit 1; }
cmake --build build-tsan -j"$(nproc)" --target dem_tests >> build-tsan.log 2>&1 || { tail -40 build-tsan.log; exit 1; }
TSAN_OPTIONS="halt_on_error=1 ignore_noninstrumented_modules=1" build-tsan/tests/dem_tests --gtest_brief=1 \
  --gtest_filter='ShearRun.TwoThreads*:ShearRun.AdoptedSample*:NeighbourList.SpringsSurvive*:SpatialSort.*'
echo "tsan: the two-thread DEM tests ran with no report"
