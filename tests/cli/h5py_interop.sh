#!/usr/bin/env bash
# Files from other tools: a result file rewritten by h5py (variable-length UTF-8 strings, integer
# attributes) is read by `gouge compare` and `gouge fit`; one missing a required attribute is
# refused with exit 2 naming it, without HDF5's error stack.
set -u
gouge=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
export GOUGE_CACHE_DIR="$dir/cache"
printf '[layer]\nlength = 12\nthickness = 10\n[loading]\ninertial_number = 5e-2\n[run]\nstrain = 0.2\n[model]\ncells = 32\n' > "$dir/s.toml"
"$gouge" dem "$dir/s.toml" -o "$dir/gouge.h5" --quiet > /dev/null 2>&1 || { echo "FAIL: dem"; exit 1; }
/usr/bin/python3 - "$dir" <<'PY' || { echo "FAIL: h5py rewrite"; exit 1; }
import sys, h5py
d = sys.argv[1]
src = h5py.File(d + "/gouge.h5", "r")
def rewrite(path, drop=None):
    with h5py.File(path, "w") as dst:
        def copy(name, obj):
            if isinstance(obj, h5py.Dataset):
                dst.create_dataset(name, data=obj[()])
            else:
                dst.require_group(name)
            for k, v in obj.attrs.items():
                if (name, k) == drop:
                    continue
                if isinstance(v, bytes):
                    v = v.decode()          # str: h5py writes variable-length UTF-8
                elif k == "steps":
                    v = int(v)              # an integer attribute
                if k == "state":
                    v = "steady"            # the other tool calls its (short) run steady

                dst[name].attrs[k] = v
        src.visititems(copy)
rewrite(d + "/h5py.h5")
rewrite(d + "/missing.h5", drop=("summary", "thickness"))
assert h5py.check_string_dtype(h5py.File(d + "/h5py.h5")["scene"].attrs.get_id("toml").dtype).length is None
PY
out=$("$gouge" compare "$dir/h5py.h5" 2>&1) || { echo "FAIL: compare on an h5py file: $out"; exit 1; }
[[ "$out" == *"velocity profile"* ]] || { echo "FAIL: compare printed: $out"; exit 1; }
out=$("$gouge" fit "$dir/h5py.h5" -o "$dir/fit.toml" 2>&1)
[[ "$out" != *"H5Aread"* && "$out" == *"runs=1"* ]] || { echo "FAIL: fit on an h5py file: $out"; exit 1; }
for cmd in compare fit; do
  out=$("$gouge" $cmd "$dir/missing.h5" -o "$dir/x" 2>&1)
  rc=$?
  [[ $rc -eq 2 && "$out" == *"missing.h5"* && "$out" == *"thickness"* && "$out" != *"HDF5-DIAG"* ]] ||
    { echo "FAIL: $cmd on a file without /summary thickness (rc $rc): $out"; exit 1; }
done
echo "h5py interop: ok"
