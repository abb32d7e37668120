#!/usr/bin/env bash
# A run whose layer dilates (RBC at I = 0.2 from a sample prepared at I = 1e-2): its profile
# slabs cover exactly the layer between the walls (the last slab's centre half a slab below
# the mean top wall, none beyond it), and no slab reads as empty space (porosity 1: a frozen grid
# above a compacted layer). At I = 0.2 this small layer grows a dilute zone of porosity ~0.5 at
# the bottom wall over the run (seen in its snapshots), so the bound is 0.8, not the bulk's ~0.25.
set -u
gouge=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
export GOUGE_CACHE_DIR="$dir/cache"
printf '[layer]\nlength = 16\nthickness = 16\n[loading]\ninertial_number = 0.2\n[run]\nstrain = 3\n' > "$dir/s.toml"
"$gouge" dem "$dir/s.toml" -o "$dir/r.h5" --quiet > /dev/null 2>&1 || { echo "FAIL: dem"; exit 1; }
/usr/bin/python3 - "$dir/r.h5" <<'PY'
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
H = f["summary"].attrs["thickness"]
H0 = f["series/thickness"][0]
y, phi = f["profiles/y"][:], f["profiles/porosity"][:]
width = H / len(y)
assert H > H0 + 0.2, "the layer did not dilate: H0 %.3f, H %.3f" % (H0, H)
assert abs(y[-1] + 0.5 * width - H) < 1e-9 and abs(y[0] - 0.5 * width) < 1e-9, (y[0], y[-1], H)
assert phi.max() < 0.8, "a slab reads as empty space: %s" % phi
print("dilating run: ok (H0 %.2f -> H %.2f, %d slabs up to %.2f, porosity max %.3f)" % (H0, H, len(y), y[-1] + 0.5 * width, phi.max()))
PY
