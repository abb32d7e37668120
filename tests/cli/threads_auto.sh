#!/usr/bin/env bash
# `gouge dem --threads auto` computes what a run given the count it chose computes, bit for bit
# (it decides before the settling under N, which then steps on that count too): the result
# files' summaries are equal for every quantity but the timings. Before, auto settled on one
# thread and sheared on the chosen count: a third result, equal to neither.
set -u
gouge=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
export GOUGE_CACHE_DIR="$dir/cache"
printf '[layer]\nlength = 48\nthickness = 24\n[loading]\ninertial_number = 1e-2\n[run]\nstrain = 0.05\n' > "$dir/s.toml"
out=$("$gouge" dem "$dir/s.toml" -o "$dir/auto.h5" --threads auto 2>&1) || { echo "FAIL: auto run: $out"; exit 1; }
chosen=$(sed -n 's/^threads auto: \([0-9]*\) .*/\1/p' <<< "$out")
[[ -n "$chosen" ]] || { echo "FAIL: auto printed no choice: $out"; exit 1; }
"$gouge" dem "$dir/s.toml" -o "$dir/given.h5" --threads "$chosen" --quiet > /dev/null 2>&1 || { echo "FAIL: run on $chosen"; exit 1; }
/usr/bin/python3 - "$dir/auto.h5" "$dir/given.h5" <<'PY' || exit 1
import sys
import h5py
timing = {"cpu_seconds", "wall_seconds", "threads"}
a, b = (dict(h5py.File(p)["summary"].attrs) for p in sys.argv[1:])
differ = [k for k in a if k not in timing and str(a[k]) != str(b.get(k))]
if differ:
    sys.exit(f"FAIL: auto and its chosen count differ in {differ[:5]}")
print(f"threads auto: ok (the same summary as its chosen count, {len(a) - len(timing & set(a))} quantities)")
PY
