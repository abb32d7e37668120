#!/usr/bin/env bash
# `gouge sweep --mpi` under mpirun with 2 ranks: three DEM scenes ([grid] x [zip]) are each run
# exactly once across the ranks, the table lists all three, and a second launch reruns nothing.
set -eu
gouge=$1
mpiexec=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
export GOUGE_CACHE_DIR="$dir/cache"
# Containers often forbid the cross-memory attach of OpenMPI's shared-memory transport.
export OMPI_MCA_btl_vader_single_copy_mechanism=none
launch() { "$mpiexec" -n 2 --oversubscribe --allow-run-as-root --bind-to none "$gouge" sweep "$dir/d.toml" --mpi "$@"; }
printf '[layer]\nlength = 12\nthickness = 16\n[loading]\ninertial_number = 5e-2\n[run]\nstrain = 0.2\n' > "$dir/base.toml"
printf 'scene = "base.toml"\nengine = "dem"\noutput = "d"\n[grid]\n"loading.normal_stress" = [1e-4]\n[zip]\n"loading.inertial_number" = [3e-2, 6e-2, 9e-2]\n"run.strain" = [0.1, 0.2, 0.3]\n' > "$dir/d.toml"
launch > "$dir/out1" 2> "$dir/err1" || { cat "$dir/err1"; echo "FAIL: mpi sweep exited non-zero"; exit 1; }
for i in 0 1 2; do
  [[ -f "$dir/d/scene$i.done" ]] || { cat "$dir/err1"; echo "FAIL: scene$i not done"; exit 1; }
  n=$(grep -c "started scene$i\$" "$dir/err1" || true)
  [[ $n -eq 1 ]] || { cat "$dir/err1"; echo "FAIL: scene$i started $n times"; exit 1; }
done
# Both ranks took work (they start at different scenes, right after the token broadcast).
for r in 0 1; do
  grep -q "rank $r of 2 started" "$dir/err1" || { cat "$dir/err1"; echo "FAIL: rank $r ran nothing"; exit 1; }
done
# The zip axis: scene2 has inertial_number 9e-2 with strain 0.3.
grep -q '^scene2,0.0001,0.09,0.3,' "$dir/d/table.csv" || { cat "$dir/d/table.csv"; echo "FAIL: zip row"; exit 1; }
[[ $(wc -l < "$dir/d/table.csv") -eq 4 ]] || { cat "$dir/d/table.csv"; echo "FAIL: table rows"; exit 1; }
ls "$dir"/d/*.claim > /dev/null 2>&1 && { echo "FAIL: claim files left behind"; exit 1; }
launch > "$dir/out2" 2> "$dir/err2" || { cat "$dir/err2"; echo "FAIL: second launch"; exit 1; }
grep -q "started" "$dir/err2" && { cat "$dir/err2"; echo "FAIL: a finished scene was rerun"; exit 1; }
# A stale claim of a killed launch does not block a scene: remove scene1's marker, plant a claim.
rm "$dir/d/scene1.done"
touch "$dir/d/scene1.deadbeef-1.claim"
launch --quiet > /dev/null 2>&1 || { echo "FAIL: launch with a stale claim"; exit 1; }
[[ -f "$dir/d/scene1.done" ]] || { echo "FAIL: a stale claim blocked scene1"; exit 1; }
# Zip lists of different lengths are refused with exit 2.
printf 'scene = "base.toml"\nengine = "dem"\n[zip]\n"loading.inertial_number" = [3e-2, 6e-2]\n"run.strain" = [0.1]\n' > "$dir/bad.toml"
set +e
"$gouge" sweep "$dir/bad.toml" 2> "$dir/err3"
rc=$?
set -e
[[ $rc -eq 2 ]] && grep -q "zip.run.strain" "$dir/err3" || { cat "$dir/err3"; echo "FAIL: zip length mismatch (rc $rc)"; exit 1; }
echo "sweep_mpi: ok"
