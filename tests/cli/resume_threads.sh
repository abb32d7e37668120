#!/usr/bin/env bash
# `gouge dem --resume` on another thread count: a 2-thread run killed mid-way (kill -9) resumes
# on 1 thread with every stored contact spring kept, and finishes; the cached sample is the
# same file whatever --threads the preparation ran under.
set -u
gouge=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
printf '[layer]\nlength = 24\nthickness = 12\n[loading]\ninertial_number = 5e-2\n[run]\nstrain = 3\ncheckpoint_every = 0.05\n' > "$dir/s.toml"
# The same scene prepared under 1 and under 2 threads gives byte-identical cached samples.
GOUGE_CACHE_DIR="$dir/cache1" "$gouge" dem "$dir/s.toml" -o "$dir/one.h5" --quiet --threads 1 --set run.strain=0.01 > /dev/null 2>&1 ||
  { echo "FAIL: 1-thread run"; exit 1; }
export GOUGE_CACHE_DIR="$dir/cache2"
"$gouge" dem "$dir/s.toml" -o "$dir/r.h5" --quiet --threads 2 > /dev/null 2>&1 &
pid=$!
# Kill once a checkpoint exists (the run itself would take far longer than this wait).
for _ in $(seq 600); do [[ -s "$dir/r.h5.ckpt" ]] && break; sleep 0.1; done
[[ -s "$dir/r.h5.ckpt" ]] || { kill -9 $pid; echo "FAIL: no checkpoint appeared"; exit 1; }
kill -9 $pid
wait $pid 2> /dev/null
cmp -s "$dir"/cache1/sample-*.bin "$dir"/cache2/sample-*.bin || { echo "FAIL: the sample depends on --threads"; exit 1; }
out=$("$gouge" dem "$dir/s.toml" -o "$dir/r.h5" --resume --threads 1 --set run.strain=0.3 2>&1) ||
  { echo "FAIL: resume on 1 thread: $out"; exit 1; }
kept=$(sed -n 's/.*stored with 2; \([0-9]*\) contact springs kept.*/\1/p' <<< "$out")
[[ -n "$kept" && "$kept" -gt 0 ]] || { echo "FAIL: springs not kept on resume: $out"; exit 1; }
[[ "$out" == *"state=steady"* || "$out" == *"state=transient"* ]] || { echo "FAIL: resumed run did not finish: $out"; exit 1; }
echo "resume across threads: ok ($kept springs kept)"
