#!/usr/bin/env bash
# The README's promise: h5py can read the result file while the run goes on (it is replaced
# atomically at every checkpoint). A run with frequent checkpoints is read in a loop until it
# ends: every read that finds the file sees a complete result whose strain never goes back.
set -u
gouge=$1
dir=$(mktemp -d)
trap 'kill "$pid" 2> /dev/null; rm -rf "$dir"' EXIT
export GOUGE_CACHE_DIR="$dir/cache"
printf '[layer]\nlength = 12\nthickness = 12\n[loading]\ninertial_number = 5e-2\n[run]\nstrain = 0.6\ncheckpoint_every = 0.01\n' > "$dir/s.toml"
"$gouge" dem "$dir/s.toml" -o "$dir/r.h5" --quiet > /dev/null 2>&1 &
pid=$!
/usr/bin/python3 - "$dir/r.h5" "$pid" <<'PY' || { echo "FAIL: a read during the run failed"; exit 1; }
import os, sys, time
import h5py
path, pid = sys.argv[1], int(sys.argv[2])
reads, last = 0, -1.0
def running():  # the run's process exists and has not exited (a zombie until the shell waits)
    try:
        return open(f"/proc/{pid}/stat").read().split()[2] != "Z"
    except FileNotFoundError:
        return False
while running():
    if os.path.exists(path):
        with h5py.File(path, "r") as f:
            strain = float(f["summary"].attrs["strain"])
            n = f["series/time"].size
            assert f["profiles/velocity_x"].size > 0 and f["series/friction_boundary"].size == n
        assert strain >= last, (strain, last)
        last, reads = strain, reads + 1
    time.sleep(0.01)
assert reads >= 5, f"only {reads} reads while the run went on"
print(f"{reads} complete reads during the run, last at strain {last:.3f}")
PY
wait "$pid" || { echo "FAIL: the run failed"; exit 1; }
echo "read while running: ok"
