#!/usr/bin/env bash
# `--engine lammps` from the command line: a run on 2 MPI ranks whose result fit's reader,
# compare and h5py take unchanged and whose deck stays next to it; a sweep with engine =
# "lammps"; and the refusals of engine options that do not apply.
set -u
gouge=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
export GOUGE_CACHE_DIR="$dir/cache"
fail() { echo "FAIL: $*"; exit 1; }

printf '[layer]\nlength = 16\nthickness = 12\n[loading]\nnormal_stress = 1e-3\ninertial_number = 0.1\n[run]\nstrain = 0.5\n' > "$dir/s.toml"
out=$("$gouge" dem "$dir/s.toml" -o "$dir/l.h5" --engine lammps --ranks 2 --quiet 2>&1) || fail "lammps on 2 ranks: $out"
[[ "$out" == *"mpirun -n 2"* && "$out" == *"engine lammps"* && "$out" =~ state=(steady|transient) ]] ||
  fail "lammps run: $out"
[[ -f "$dir/l.lammps/in.lmp" && -f "$dir/l.lammps/data.lmp" && -f "$dir/l.lammps/log.lammps" ]] ||
  fail "the deck is not next to the result: $(ls "$dir/l.lammps")"
ls "$dir/l.lammps" | grep -q '\.dump$' && fail "frame dumps left behind without --keep-dumps"
/usr/bin/python3 - "$dir/l.h5" <<'PY' || fail "result layout of the LAMMPS run"
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
s = f["summary"].attrs
assert s["dem_engine"] in (b"lammps", "lammps"), s["dem_engine"]
assert s["threads"] == 2 and s["cpu_seconds"] > 0
assert 0.2 < s["friction"] < 0.7 and 0.1 < s["porosity"] < 0.3, (s["friction"], s["porosity"])
for name in ("y", "velocity_x", "porosity", "stress_xy"):
    v = f["profiles"][name][()]
    assert v.size > 3 and np.all(np.isfinite(v)), name
assert f["series"]["time"].size > 50 and f["snapshots"]["velocity_x"].shape[0] >= 1
y = f["profiles"]["y"][()]
assert y.min() > 0 and y.max() < s["thickness"]   # slabs only between the walls
PY
out=$("$gouge" compare "$dir/l.h5" -o "$dir/c.h5" --quiet 2>&1) || fail "compare on a LAMMPS result: $out"

# A sweep over two scenes by LAMMPS: results, done markers, table.
cat > "$dir/sweep.toml" <<'TOML'
scene = "s.toml"
engine = "lammps"
output = "runs"
processes = 2
[grid]
"loading.inertial_number" = [0.05, 0.1]
TOML
out=$("$gouge" sweep "$dir/sweep.toml" --quiet 2>&1) || fail "lammps sweep: $out"
[[ "$out" == *"2 scenes (lammps)"* ]] || fail "sweep summary: $out"
[[ $(grep -cE ',(steady|transient),' "$dir/runs/table.csv") -eq 2 ]] || fail "sweep table: $(cat "$dir/runs/table.csv")"
[[ -f "$dir/runs/scene1.lammps/in.lmp" ]] || fail "sweep deck"

# Refusals: exit 2 and a message naming the option.
expect_refusal() {
  local want=$1
  shift
  out=$("$@" 2>&1)
  rc=$?
  [[ $rc -eq 2 && "$out" == *"$want"* ]] || fail "expected exit 2 naming '$want' from $*: rc $rc: $out"
}
expect_refusal "--engine = lamps" "$gouge" dem "$dir/s.toml" -o "$dir/x.h5" --engine lamps
expect_refusal "--ranks = 2: only with --engine lammps" "$gouge" dem "$dir/s.toml" -o "$dir/x.h5" --ranks 2
expect_refusal "--ranks = 0" "$gouge" dem "$dir/s.toml" -o "$dir/x.h5" --engine lammps --ranks 0
expect_refusal "--resume: not available with --engine lammps" "$gouge" dem "$dir/s.toml" -o "$dir/x.h5" --engine lammps --resume
expect_refusal "--keep-dumps: only with --engine lammps" "$gouge" dem "$dir/s.toml" -o "$dir/x.h5" --keep-dumps
printf 'scene = "s.toml"\nengine = "dem"\nranks = 2\n[grid]\n"loading.inertial_number" = [0.1]\n' > "$dir/bad.toml"
expect_refusal 'ranks = 2: only with engine = "lammps"' "$gouge" sweep "$dir/bad.toml"
echo "lammps engine CLI: ok"
