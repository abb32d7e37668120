#!/usr/bin/env bash
# `gouge bench stability --quick`: rows whose finest grid was not run say "not run" (no number
# is carried over from a coarser grid), and say which grids their outcome compares.
set -u
gouge=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$gouge" bench stability --quick --output "$dir/map.csv" > /dev/null || { echo "FAIL: bench stability"; exit 1; }
/usr/bin/python3 - "$dir/map.csv" <<'PY' || exit 1
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
transient = [r for r in rows if "transient" in r["method"]]
steady = [r for r in rows if "transient" not in r["method"]]
assert transient and steady, "both kinds of row expected"
for r in transient:
    assert r["mu_512"] == "not run" and r["band_fraction_512"] == "not run", r
    assert r["outcome"].endswith("(32->128)"), r
for r in steady:
    if r["outcome"] != "failed":
        float(r["mu_512"]); float(r["band_fraction_512"])
print("stability --quick: ok (%d transient rows not run at 512 cells)" % len(transient))
PY
