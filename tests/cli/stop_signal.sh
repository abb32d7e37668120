#!/usr/bin/env bash
# SIGTERM stops a long run cleanly: `gouge dem` writes a checkpoint at that step and its result,
# names them and exits 3; `--resume` then ends exactly where an unbroken run ends (series bit for
# bit). A sweep given SIGTERM forwards it to its runs, exits 3, and a rerun finishes them.
set -u
gouge=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
export GOUGE_CACHE_DIR="$dir/cache"
fail() { echo "FAIL: $*"; exit 1; }
# I = 1e-3 on a 12 x 10 layer: 2.4 strains is ~3.2e6 steps of ~120 grains (several seconds even
# for an engine at 1e8 particle-steps/s: 0.6 strain once ended inside the 1.5 s below), checkpoints
# only at the end; the signal comes 1 s in (a signal while the sample loads stops the run at its
# first steps).
printf '[layer]\nlength = 12\nthickness = 10\n[loading]\ninertial_number = 1e-3\n[run]\nstrain = 2.4\ncheckpoint_every = 10\n' > "$dir/s.toml"
"$gouge" dem "$dir/s.toml" -o "$dir/whole.h5" --quiet > /dev/null 2>&1 || fail "unbroken run"  # prepares the sample
"$gouge" dem "$dir/s.toml" -o "$dir/part.h5" --quiet > /dev/null 2> "$dir/err" &
pid=$!
sleep 1
kill -TERM "$pid"
wait "$pid"
rc=$?
[[ $rc -eq 3 ]] || fail "exit status $rc after SIGTERM (want 3): $(cat "$dir/err")"
grep -q "stopped by SIGTERM" "$dir/err" || fail "no stop message: $(cat "$dir/err")"
[[ -f "$dir/part.h5.ckpt" && -f "$dir/part.h5" ]] || fail "no checkpoint or result after SIGTERM"
"$gouge" dem "$dir/s.toml" -o "$dir/part.h5" --quiet --resume > /dev/null 2>&1 || fail "resume after SIGTERM"
/usr/bin/python3 -c "
import h5py, sys
a, b = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
for k in ('time', 'friction_boundary', 'porosity', 'top_velocity_x'):
    assert (a['series'][k][:] == b['series'][k][:]).all(), k
assert a['summary'].attrs['steps'] == b['summary'].attrs['steps']
" "$dir/whole.h5" "$dir/part.h5" || fail "the resumed run differs from the unbroken one"

printf 'scene = "s.toml"\nengine = "dem"\noutput = "sw"\nprocesses = 1\n[grid]\n"run.seed" = [1]\n' > "$dir/sw.toml"
"$gouge" sweep "$dir/sw.toml" --quiet > /dev/null 2> "$dir/sweep_err" &
pid=$!
# The signal goes 1 s after the sweep's run has started (its child process exists).
for _ in $(seq 100); do pgrep -P "$pid" > /dev/null && break; sleep 0.05; done
sleep 1
kill -TERM "$pid"
wait "$pid"
rc=$?
[[ $rc -eq 3 ]] || fail "sweep exit status $rc after SIGTERM (want 3): $(cat "$dir/sweep_err")"
grep -q "rerun the sweep to resume" "$dir/sweep_err" || fail "no sweep stop message: $(cat "$dir/sweep_err")"
[[ -f "$dir/sw/scene0.done" ]] && fail "a stopped scene was marked done"
"$gouge" sweep "$dir/sw.toml" --quiet > /dev/null 2>&1 || fail "sweep rerun"
[[ -f "$dir/sw/scene0.done" ]] || fail "the resumed scene is not done"
# SIGTERM during the sample's preparation (a 24 x 24 layer, ~4.5e5 preparation steps, several
# seconds): the run stops within a second or two (the preparation asks every <= 1000 steps),
# exits 3 saying so, and leaves no half-made sample in the cache.
printf '[layer]\nlength = 24\nthickness = 24\n[loading]\ninertial_number = 1e-2\n[run]\nstrain = 0.1\n' > "$dir/p.toml"
export GOUGE_CACHE_DIR="$dir/cache_prep"
"$gouge" dem "$dir/p.toml" -o "$dir/prep.h5" > /dev/null 2> "$dir/prep_err" &
pid=$!
sleep 1
kill -TERM "$pid"
start=$(date +%s%N)
wait "$pid"
rc=$?
took_ms=$((($(date +%s%N) - start) / 1000000))
[[ $rc -eq 3 ]] || fail "exit status $rc after SIGTERM during preparation (want 3): $(cat "$dir/prep_err")"
grep -q "while preparing the sample" "$dir/prep_err" || fail "no preparation stop message: $(cat "$dir/prep_err")"
((took_ms < 3000)) || fail "the preparation took $took_ms ms to stop after SIGTERM"
[[ -z "$(ls -A "$dir/cache_prep" 2>/dev/null)" ]] || fail "a sample was cached after a stopped preparation"
[[ -e "$dir/prep.h5" ]] && fail "a result was written after a stopped preparation"
echo "stop_signal: ok"
