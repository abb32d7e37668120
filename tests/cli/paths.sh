#!/usr/bin/env bash
# Success and failure paths of the command line not covered elsewhere: `gouge units` against
# the paper's SI figures, a corrupt checkpoint on --resume, `solve --transient`, `fit
# --bootstrap`, and `plot` with --laws, --sweep and --stability.
set -u
gouge=$1
source_dir=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
export GOUGE_CACHE_DIR="$dir/cache"
fail() { echo "FAIL: $*"; exit 1; }

# Units (Sect. 3): d = 1 mm, E = 6e10 Pa, rho = 6 m / (pi d^3) = 2640 kg/m^3 give a velocity
# unit of 6.6e3 m/s (the paper: V = 1e-5 .. 1e-3 is 6.6e-2 .. 1 m/s) and a stress unit of 6e10 Pa
# (N = 1e-7 .. 1e-3 is 6e3 .. 6e7 Pa).
out=$("$gouge" units) || fail "units: exit $?"
/usr/bin/python3 - "$out" <<'PY' || fail "units: $out"
import re, sys
text = sys.argv[1]
velocity = float(re.search(r"velocity unit ([0-9.e+-]+) m/s", text).group(1))
stress = float(re.search(r"stress unit ([0-9.e+-]+) Pa", text).group(1))
assert abs(velocity * 1e-5 - 6.6e-2) < 0.01 * 6.6e-2, velocity
assert abs(stress - 6e10) < 1e-6 * 6e10, stress
PY

# A corrupt checkpoint: refused by name with exit 1, and neither the result nor the checkpoint
# is overwritten.
printf '[layer]\nlength = 12\nthickness = 16\n[loading]\ninertial_number = 5e-2\n[run]\nstrain = 0.1\ncheckpoint_every = 0.05\n' > "$dir/s.toml"
"$gouge" dem "$dir/s.toml" -o "$dir/r.h5" --quiet > /dev/null 2>&1 || fail "first run"
/usr/bin/python3 -c "
import sys; p = sys.argv[1]; d = bytearray(open(p, 'rb').read()); d[len(d) // 2:len(d) // 2 + 64] = b'\xff' * 64
open(p, 'wb').write(d)" "$dir/r.h5.ckpt"
before=$(md5sum < "$dir/r.h5"; md5sum < "$dir/r.h5.ckpt")
out=$("$gouge" dem "$dir/s.toml" -o "$dir/r.h5" --quiet --resume --set run.strain=0.2 2>&1)
rc=$?
[[ $rc -eq 1 && "$out" == *"r.h5.ckpt: checkpoint checksum mismatch"* ]] || fail "corrupt checkpoint (rc $rc): $out"
after=$(md5sum < "$dir/r.h5"; md5sum < "$dir/r.h5.ckpt")
[[ "$before" == "$after" ]] || fail "a refused resume changed the result or the checkpoint"

# A blow-up (here forced by a resume with a tiny run.max_overlap, which a resume may change)
# exits 1, says where the last checkpoint is, and leaves that checkpoint as it was.
"$gouge" dem "$dir/s.toml" -o "$dir/b.h5" --quiet > /dev/null 2>&1 || fail "run before the blow-up"
kept=$(md5sum < "$dir/b.h5.ckpt")
out=$("$gouge" dem "$dir/s.toml" -o "$dir/b.h5" --quiet --resume --set run.strain=0.2 --set run.max_overlap=1e-6 2>&1)
rc=$?
[[ $rc -eq 1 && "$out" == *"numerical blow-up"*"last checkpoint kept in $dir/b.h5.ckpt"* ]] || fail "blow-up (rc $rc): $out"
[[ "$(md5sum < "$dir/b.h5.ckpt")" == "$kept" ]] || fail "the blow-up changed the checkpoint"

# solve --transient: a steady or transient state with its series.
printf '[layer]\nthickness = 24\n[loading]\ninertial_number = 2e-2\n[model]\ncells = 48\n' > "$dir/c.toml"
"$gouge" solve "$dir/c.toml" --transient -o "$dir/t.h5" --quiet > "$dir/t.txt" || fail "solve --transient: exit $?"
grep -Eq "state=(steady|transient)" "$dir/t.txt" || fail "solve --transient: $(cat "$dir/t.txt")"
/usr/bin/python3 -c "
import h5py, sys; f = h5py.File(sys.argv[1]); n = f['series/time'].size
assert n > 10 and f['series/friction_boundary'].size == n, n" "$dir/t.h5" || fail "solve --transient: no series"

# fit --bootstrap over the reference RBC runs (campaign 3: 24 steady runs, I = 0.02..0.075): the
# three intervals of each parameter of the law they resolve (Eq. 8; Eq. 5's amplitude is not
# resolved over so short a range of I, and is then kept out of [laws]), the quoted interval never
# narrower than the stated-error one.
"$gouge" fit "$source_dir"/data/campaign3/rbc_equal_N/*.h5 --bootstrap 50 -o "$dir/fit.toml" > /dev/null 2>&1 || fail "fit --bootstrap"
/usr/bin/python3 -c "
import tomllib, sys; laws = tomllib.load(open(sys.argv[1], 'rb'))['laws']
assert 'mu_a' not in laws, 'an unresolved Eq. 5 was written into [laws]'
for k in ('phi_qs', 'phi_a', 'phi_b'):
    lo, hi = laws[k + '_ci95']; assert lo <= laws[k] <= hi, (k, lo, laws[k], hi)
    slo, shi = laws[k + '_ci95_stated']; assert hi - lo >= shi - slo, (k, lo, hi, slo, shi)
    blo, bhi = laws[k + '_ci95_bootstrap']; assert blo < bhi, (k, blo, bhi)" "$dir/fit.toml" || fail "fit --bootstrap intervals"

# plot with the fitted laws, a thickness sweep and a stability map.
"$gouge" plot "$source_dir"/data/example/rbc_I*.h5 --laws "$source_dir/data/example/fit.toml" \
  --sweep "$source_dir/data/example/sweep_thickness/table.csv" --stability "$source_dir/data/example/stability.csv" \
  -o "$dir/fig" > /dev/null 2>&1 || fail "plot --laws --sweep --stability"
for png in friction.png stability_map.png thickness_dependence.png; do
  [[ -s "$dir/fig/$png" ]] || fail "plot: no $png (made: $(ls "$dir/fig" | tr '\n' ' '))"
done
echo "paths: ok"
