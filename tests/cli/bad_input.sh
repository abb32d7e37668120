#!/usr/bin/env bash
# The command line's contract for bad input: exit status 2 and a message naming the key.
set -u
gouge=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail=0
expect() {  # expected status, text the message must contain, command...
  local status=$1 text=$2; shift 2
  local out
  out=$("$@" 2>&1); local rc=$?
  if [[ $rc -ne $status || "$out" != *"$text"* ]]; then
    echo "FAIL: $* -> status $rc (want $status), output: $out"; fail=1
  else
    echo "ok: $* -> $rc ($text)"
  fi
}
printf '[loading]\nnormal_stress = -1\n' > "$dir/neg.toml"
printf '[run]\nstrain = 1\n[grains]\nbogus = 2\n' > "$dir/unknown.toml"
expect 2 "loading.normal_stress" "$gouge" dem "$dir/neg.toml" -o "$dir/x.h5" --quiet
expect 2 "unknown key grains.bogus" "$gouge" dem "$dir/unknown.toml" -o "$dir/x.h5" --quiet
expect 2 "scene file not found" "$gouge" dem "$dir/missing.toml" -o "$dir/x.h5" --quiet
expect 2 "run.strain" "$gouge" dem "$dir/neg.toml" --set loading.normal_stress=1e-4 --set run.strain=0 -o "$dir/x.h5" --quiet
expect 2 "--threads" "$gouge" dem "$dir/neg.toml" --set loading.normal_stress=1e-4 --threads 0 -o "$dir/x.h5" --quiet
expect 2 "--kernel = sse: allowed auto, scalar or avx512" "$gouge" dem "$dir/neg.toml" --set loading.normal_stress=1e-4 --kernel sse -o "$dir/x.h5" --quiet
expect 2 "" "$gouge" no-such-verb
[[ -f "$dir/x.h5" ]] && { echo "FAIL: a refused run wrote a result file"; fail=1; }
# A numerical blow-up (overlap above run.max_overlap) stops with the step and exits 1.
printf '[layer]\nlength = 12\nthickness = 16\n[loading]\ninertial_number = 0.05\n[run]\nstrain = 0.5\nmax_overlap = 1e-4\n' > "$dir/blow.toml"
expect 1 "blow-up at step" "$gouge" dem "$dir/blow.toml" -o "$dir/b.h5" --quiet --cache "$dir/cache"
# A result file that is not ours is refused by fit and compare with exit 2.
echo "not hdf5" > "$dir/foreign.h5"
expect 2 "not an HDF5 file" "$gouge" fit "$dir/foreign.h5"
expect 2 "not an HDF5 file" "$gouge" compare "$dir/missing.h5"
# compare --set names the unknown key of the stored scene.
printf '[loading]\nmode = "stress"\nnormal_stress = 1e-3\nstress_ratio = 0.3\n[model]\ncells = 32\n' > "$dir/sbc.toml"
"$gouge" solve "$dir/sbc.toml" -o "$dir/sbc.h5" > /dev/null 2>&1
expect 2 "unknown key model.bogus" "$gouge" compare "$dir/sbc.h5" --set model.bogus=1
expect 0 "SBC: I reference" "$gouge" compare "$dir/sbc.h5" --set model.cells=64
# The common flags: --quiet on every subcommand; --threads and -o where they apply, elsewhere
# refused with a hint (exit 2), not CLI11's bare "extra arguments".
expect 0 "velocity profile" "$gouge" compare "$dir/sbc.h5" --quiet
expect 2 "applies to gouge dem" "$gouge" compare "$dir/sbc.h5" --threads 2
expect 2 "applies to gouge dem" "$gouge" fit "$dir/sbc.h5" --threads 2
expect 2 "output\` key names" "$gouge" sweep "$dir/sbc.toml" -o "$dir/out"
expect 0 "quartz" "$gouge" units --quiet
# Non-finite values are refused naming the key, and a leaking wall spacing names its range.
expect 2 "grains.size_width = inf: expected a finite number" "$gouge" dem "$dir/sbc.toml" --set grains.size_width=inf
expect 2 "walls.spacing = 1.7: allowed range [0.5, 1.52]" "$gouge" dem "$dir/sbc.toml" --set walls.spacing=1.7
# Messages built only when a value fails (a passing scene builds none): the bound's and a wall key's
expect 2 "run.time_step = 5: allowed range (0, 0.823232] (velocity-Verlet stability bound" "$gouge" dem "$dir/sbc.toml" --set run.time_step=5
expect 2 "model.bottom.wall_fluidity = -1: allowed range >= 0" "$gouge" solve "$dir/sbc.toml" -o "$dir/w.h5" --set model.bottom.wall_fluidity=-1
# A damaged file on which the HDF5 library itself crashes (found by fuzz_result) is refused by name.
damaged=$(ls "$(dirname "$0")"/../fuzz/corpus/result/hdf5-crash-*.h5 | head -1)
expect 2 "a damaged HDF5 file" "$gouge" fit "$damaged"
expect 2 "a damaged HDF5 file" "$gouge" compare "$damaged"
# A dataset whose damaged type claims 1.9 GB per element (found by fuzz_result: reading it took
# 17 s and gigabytes) is refused by name before anything is allocated.
giant="$(dirname "$0")/../fuzz/corpus/result/giant-element-type.h5"
expect 2 "dataset /profiles/stress_xy: not stored as numbers of at most 8 bytes" "$gouge" compare "$giant"
exit $fail
