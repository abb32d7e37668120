#!/usr/bin/env bash
# A full disk loses nothing: a write that fails (here on a small tmpfs) exits 1 with a message
# naming the file, leaves the previous result and checkpoint as they were, and no temporary
# file behind; no crash on the way out. Needs root for the mount (skipped, exit 77, otherwise).
set -u
gouge=$1
disk=$(mktemp -d) logs=$(mktemp -d)
trap 'umount "$disk" 2>/dev/null; rm -rf "$disk" "$logs"' EXIT
mount -t tmpfs -o size=1m tmpfs "$disk" 2>/dev/null || { echo "skipped: cannot mount a tmpfs here"; exit 77; }
fail=0
check() { if ! eval "$1"; then echo "FAIL: $2"; fail=1; else echo "ok: $2"; fi; }
scene="$disk/scene.toml"
printf '[layer]\nlength = 12\nthickness = 10\n[loading]\nmode = "rate"\nnormal_stress = 1e-3\ninertial_number = 0.05\n[run]\nstrain = 0.5\nseed = 3\n' > "$scene"
"$gouge" dem "$scene" -o "$disk/r.h5" --quiet > "$logs/first.log" 2>&1
check '[[ $? -eq 0 && -f "$disk/r.h5" && -f "$disk/r.h5.ckpt" ]]' "a run that fits the disk writes its result and checkpoint"
before=$(md5sum "$disk/r.h5" "$disk/r.h5.ckpt")
# Fill the disk, then extend the run: its next checkpoint or result cannot be written.
dd if=/dev/zero of="$disk/filler" bs=4k > /dev/null 2>&1
"$gouge" dem "$scene" -o "$disk/r.h5" --quiet --resume --set run.strain=1.0 > "$logs/second.log" 2>&1
status=$?
check '[[ $status -eq 1 ]]' "the failed write exits 1 (got $status)"
check 'grep -q "$disk/r.h5.*cannot be written (.*No space left on device" "$logs/second.log"' \
  "the message names the file and the reason: $(tail -1 "$logs/second.log")"
check '[[ $(grep -c . "$logs/second.log") -le 4 ]]' "no error stack ($(grep -c . "$logs/second.log") lines)"
check '[[ "$(md5sum "$disk/r.h5" "$disk/r.h5.ckpt")" == "$before" ]]' "the previous result and checkpoint are unchanged"
check '[[ -z "$(ls "$disk" | grep tmp)" ]]' "no temporary file left ($(ls "$disk" | tr '\n' ' '))"
# gouge judge rewrites a result in place: on a full disk the old file stays.
"$gouge" judge "$disk/r.h5" --quiet > "$logs/judge.log" 2>&1
status=$?
check '[[ $status -eq 1 ]] && grep -q "cannot be written" "$logs/judge.log"' "gouge judge on a full disk exits 1 naming the file (got $status: $(tail -1 "$logs/judge.log"))"
check '[[ "$(md5sum "$disk/r.h5" "$disk/r.h5.ckpt")" == "$before" && -z "$(ls "$disk" | grep -E "tmp|judge")" ]]' \
  "and leaves the result as it was, with no temporary file"
# A trajectory (appended in place, frame by frame) on a disk that fills: one message naming it.
rm -f "$disk"/*
umount "$disk" && mount -t tmpfs -o size=200k tmpfs "$disk"
printf '[layer]\nlength = 12\nthickness = 10\n[loading]\nmode = "rate"\nnormal_stress = 1e-3\ninertial_number = 0.05\n[run]\nstrain = 2\nseed = 3\ntrajectory_every = 0.01\n' > "$disk/scene.toml"
"$gouge" dem "$disk/scene.toml" -o "$disk/t.h5" --quiet > "$logs/trajectory.log" 2>&1
status=$?
check '[[ $status -eq 1 ]] && grep -q "$disk/t-traj.*cannot be written" "$logs/trajectory.log"' \
  "a trajectory on a full disk exits 1 naming its file (got $status: $(tail -1 "$logs/trajectory.log"))"
check '[[ $(grep -c . "$logs/trajectory.log") -le 3 ]]' "with no HDF5 error stack ($(grep -c . "$logs/trajectory.log") lines)"
exit $fail
