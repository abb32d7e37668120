#!/usr/bin/env bash
# `gouge fit --model ngf` on committed DEM runs (RBC, H = 96, N = 1e-4, I = 0.02 / 0.04 / 0.075,
# two seeds each): a fit file whose [model] holds A and each wall's ratio with 95% intervals,
# the cost printed, and `compare --laws` with it closer to the DEM's velocity profile than the
# default NGF; `compare --model auto` says which evidence it chose by, also for the SBC run
# whose own thickness ends the evidence's range (a range written rounded left it outside); a bad
# --model is refused naming the allowed values.
set -u
gouge=$1
data=$2/data/campaign3/rbc_equal_N
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
runs=("$data"/scene{2,3,10,11,18,19}.h5)
"$gouge" fit "${runs[@]}" --model ngf -o "$dir/ngf.toml" --bootstrap 10 > "$dir/out" 2>&1 || fail "fit: $(cat "$dir/out")"
grep -q "continuum solves" "$dir/out" || fail "no cost printed: $(cat "$dir/out")"
for key in nonlocal_amplitude wall_fluidity_ratio_bottom wall_fluidity_ratio_top; do
  grep -q "^$key = " "$dir/ngf.toml" || fail "no $key in the fit file"
  grep -q "^${key}_ci95 = \[" "$dir/ngf.toml" || fail "no ${key}_ci95 in the fit file"
  grep -q "^${key}_ci95_bootstrap = \[" "$dir/ngf.toml" || fail "no ${key}_ci95_bootstrap in the fit file"
done
rms() { "$gouge" compare "$data/scene10.h5" "$@" 2>&1 | sed -n 's/.*RMS(v\/V) difference \([0-9.e-]*\) .*/\1/p'; }
fitted=$(rms --laws "$dir/ngf.toml")
default=$(rms)
[[ -n "$fitted" && -n "$default" ]] || fail "compare printed no profile RMS"
/usr/bin/python3 -c "import sys; f, d = map(float, sys.argv[1:]); sys.exit(0 if f < 0.5 * d else 1)" "$fitted" "$default" \
  || fail "the fitted NGF is not closer to the DEM profile: RMS $fitted against the default's $default"
for run in "$data/scene10.h5" "$2/data/sbc_H96/runs/scene16.h5"; do
  "$gouge" compare "$run" --model auto -o "$dir/auto.h5" > "$dir/auto" 2>&1 || fail "compare --model auto: $(cat "$dir/auto")"
  grep -q "model chosen by auto: cross-validated" "$dir/auto" || fail "auto on $run: $(cat "$dir/auto")"
  /usr/bin/python3 -c "import h5py, sys; sys.exit(0 if 'cross-validated' in str(h5py.File(sys.argv[1])['comparison'].attrs['model_reason']) else 1)" \
    "$dir/auto.h5" || fail "no model_reason in the comparison of $run"
done
"$gouge" fit "${runs[0]}" --model nonsense -o "$dir/x.toml" > "$dir/bad" 2>&1
rc=$?
[[ $rc -eq 2 ]] || fail "--model nonsense: exit $rc (want 2)"
grep -q "allowed laws or ngf" "$dir/bad" || fail "--model nonsense: $(cat "$dir/bad")"
echo "fit_ngf: ok (profile RMS $fitted fitted, $default default)"
