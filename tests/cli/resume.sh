#!/usr/bin/env bash
# `gouge dem --resume`: a finished run is extended by a larger run.strain (run-control keys may
# change), while a change of any key that shaped the stored part is refused with exit 2.
set -u
gouge=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
export GOUGE_CACHE_DIR="$dir/cache"
printf '[layer]\nlength = 12\nthickness = 16\n[loading]\ninertial_number = 5e-2\n[run]\nstrain = 0.1\ncheckpoint_every = 0.05\n' > "$dir/s.toml"
"$gouge" dem "$dir/s.toml" -o "$dir/r.h5" --quiet > /dev/null 2>&1 || { echo "FAIL: first run"; exit 1; }
strain() { /usr/bin/python3 -c "import h5py,sys; print(h5py.File(sys.argv[1])['summary'].attrs['strain'])" "$1"; }
s1=$(strain "$dir/r.h5")
out=$("$gouge" dem "$dir/s.toml" -o "$dir/r.h5" --quiet --resume --set run.strain=0.2 --set run.max_overlap=0.3 2>&1) ||
  { echo "FAIL: extension: $out"; exit 1; }
[[ "$out" == *"extending the finished run from strain"* ]] || { echo "FAIL: no extension message: $out"; exit 1; }
s2=$(strain "$dir/r.h5")
/usr/bin/python3 -c "import sys; a, b = map(float, sys.argv[1:]); sys.exit(0 if a < 0.11 and 0.2 <= b < 0.21 else 1)" "$s1" "$s2" ||
  { echo "FAIL: strain $s1 -> $s2 (want ~0.1 -> ~0.2)"; exit 1; }
# The continuum's keys do not shape a DEM run: a changed [model] or [laws] still resumes.
out=$("$gouge" dem "$dir/s.toml" -o "$dir/r.h5" --quiet --resume --set run.strain=0.25 --set model.cells=128 \
  --set model.absolute_tolerance=1e-9 --set laws.c_N=0.2 2>&1) || { echo "FAIL: a continuum key refused the resume: $out"; exit 1; }
[[ "$out" == *"extending the finished run from strain"* ]] || { echo "FAIL: no extension with continuum keys: $out"; exit 1; }
out=$("$gouge" dem "$dir/s.toml" -o "$dir/r.h5" --quiet --resume --set run.strain=0.3 --set loading.normal_stress=1e-3 2>&1)
rc=$?
[[ $rc -eq 2 && "$out" == *"scene differs"* ]] || { echo "FAIL: a physics change was not refused (rc $rc): $out"; exit 1; }
# run.until_steady across a stop: a run stopped by run.max_time and resumed without it ends
# where the unbroken run ends, with the same series bit for bit (the chunk boundaries are judged
# from the stored series, so a resumed run judges at the same samples).
printf '[layer]\nlength = 12\nthickness = 16\n[loading]\ninertial_number = 5e-2\n[run]\nstrain = 0.1\nmax_strain = 0.3\nuntil_steady = true\ncheckpoint_every = 0.05\n' > "$dir/u.toml"
"$gouge" dem "$dir/u.toml" -o "$dir/whole.h5" --quiet > /dev/null 2>&1 || { echo "FAIL: until_steady run"; exit 1; }
"$gouge" dem "$dir/u.toml" -o "$dir/part.h5" --quiet --set run.max_time=150 > /dev/null 2>&1 ||
  { echo "FAIL: until_steady run with a time limit"; exit 1; }
out=$("$gouge" dem "$dir/u.toml" -o "$dir/part.h5" --quiet --resume 2>&1) || { echo "FAIL: until_steady resume: $out"; exit 1; }
/usr/bin/python3 -c "
import h5py, sys
a, b = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
assert a['summary'].attrs['strain'] == b['summary'].attrs['strain'], (a['summary'].attrs['strain'], b['summary'].attrs['strain'])
assert a['summary'].attrs['strain'] > 0.1, a['summary'].attrs['strain']
for k in ('friction_boundary', 'porosity', 'time'):
    assert (a['series'][k][:] == b['series'][k][:]).all(), k
assert a['summary'].attrs['state'] == b['summary'].attrs['state']
" "$dir/whole.h5" "$dir/part.h5" || { echo "FAIL: until_steady resumed run differs from the unbroken one"; exit 1; }
# A run.until_steady run that ends transient at its strain cap goes on when resumed with a larger
# run.max_strain (the cap, not the verdict, ended it).
printf '[layer]\nlength = 12\nthickness = 16\n[loading]\ninertial_number = 5e-2\n[run]\nstrain = 0.1\nmax_strain = 0.12\nuntil_steady = true\ncheckpoint_every = 0.05\n' > "$dir/t.toml"
"$gouge" dem "$dir/t.toml" -o "$dir/t.h5" --quiet > /dev/null 2>&1 || { echo "FAIL: capped until_steady run"; exit 1; }
state() { /usr/bin/python3 -c "import h5py,sys; a = h5py.File(sys.argv[1])['summary'].attrs['state']; print(a.decode() if isinstance(a, bytes) else a)" "$1"; }
[[ $(state "$dir/t.h5") == transient ]] || { echo "FAIL: the capped run is not transient: $(state "$dir/t.h5")"; exit 1; }
t1=$(strain "$dir/t.h5")
out=$("$gouge" dem "$dir/t.toml" -o "$dir/t.h5" --quiet --resume --set run.max_strain=0.2 2>&1) ||
  { echo "FAIL: capped run resume: $out"; exit 1; }
[[ "$out" == *"extending the finished run from strain"* ]] || { echo "FAIL: a transient capped run was not extended: $out"; exit 1; }
t2=$(strain "$dir/t.h5")
/usr/bin/python3 -c "import sys; a, b = map(float, sys.argv[1:]); sys.exit(0 if a < 0.13 and b > a + 0.02 else 1)" "$t1" "$t2" ||
  { echo "FAIL: capped run strain $t1 -> $t2 (want it past the old cap)"; exit 1; }
echo "resume: ok ($s1 -> $s2; until_steady across a stop; a capped transient run extended $t1 -> $t2)"
