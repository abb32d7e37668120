#!/usr/bin/python3
"""Removes the checkpoints of finished campaign runs, to keep data/ small: a checkpoint stays
while its run is unfinished (no .done marker) or was left `transient` (a longer run may extend
it); a steady or stopped run that its sweep marked done keeps its result file only (the
checkpoint stays in the history of the repository).
Usage: /usr/bin/python3 scripts/prune_checkpoints.py [DATA_DIR]   (prints what it removed)"""
import glob
import os
import sys

import h5py

root = sys.argv[1] if len(sys.argv) > 1 else "data"
removed = 0
for ckpt in sorted(glob.glob(f"{root}/**/*.h5.ckpt", recursive=True)):
    result = ckpt[:-len(".ckpt")]
    done = result[:-len(".h5")] + ".done"
    if not (os.path.exists(result) and os.path.exists(done)):
        continue
    with h5py.File(result, "r") as f:
        state = f["summary"].attrs["state"]
    state = state.decode() if isinstance(state, bytes) else state
    if state in ("steady", "stopped"):
        removed += os.path.getsize(ckpt)
        os.remove(ckpt)
        print(ckpt)
print(f"removed {removed / 1e6:.1f} MB of checkpoints", file=sys.stderr)
