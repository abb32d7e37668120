#!/usr/bin/env bash
# `gouge sweep`: a continuum grid in-process and a two-scene DEM campaign on two local
# processes; a second call reruns nothing (every scene has its .done marker).
set -eu
gouge=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
export GOUGE_CACHE_DIR="$dir/cache"
printf '[layer]\nlength = 12\nthickness = 16\n[loading]\ninertial_number = 5e-2\n[run]\nstrain = 0.2\n' > "$dir/base.toml"
printf 'scene = "base.toml"\nengine = "continuum"\noutput = "c"\n[grid]\n"loading.inertial_number" = [1e-2, 1e-1]\n"loading.normal_stress" = [1e-5, 1e-4]\n' > "$dir/c.toml"
"$gouge" sweep "$dir/c.toml"
[[ $(wc -l < "$dir/c/table.csv") -eq 5 ]] || { echo "FAIL: continuum table"; exit 1; }
grep -q failed "$dir/c/table.csv" && { echo "FAIL: a continuum scene failed"; exit 1; }
printf 'scene = "base.toml"\nengine = "dem"\noutput = "d"\nprocesses = 2\n[grid]\n"loading.inertial_number" = [3e-2, 6e-2]\n' > "$dir/d.toml"
"$gouge" sweep "$dir/d.toml" --quiet
[[ -f "$dir/d/scene0.done" && -f "$dir/d/scene1.done" ]] || { echo "FAIL: DEM scenes not done"; exit 1; }
before=$(stat -c %Y "$dir/d/scene0.h5")
sleep 1
"$gouge" sweep "$dir/d.toml" --quiet
[[ $(stat -c %Y "$dir/d/scene0.h5") == "$before" ]] || { echo "FAIL: a finished scene was rerun"; exit 1; }
[[ $(wc -l < "$dir/d/table.csv") -eq 3 ]] || { echo "FAIL: DEM table"; exit 1; }
# The figures of those results (python3-matplotlib under /usr/bin/python3).
"$gouge" solve "$dir/base.toml" -o "$dir/solve.h5" > /dev/null
"$gouge" bench precision --quick --output "$dir/p.csv" > /dev/null
"$gouge" compare "$dir/d/scene0.h5" -o "$dir/cmp.h5" > /dev/null
"$gouge" plot "$dir"/d/scene*.h5 "$dir/solve.h5" --precision "$dir/p.csv" --compare "$dir/cmp.h5" -o "$dir/fig"
for f in velocity_profiles friction porosity porosity_profiles fluctuations com_velocity work_precision; do
  [[ -s "$dir/fig/$f.png" ]] || { echo "FAIL: $f.png missing"; exit 1; }
done
echo "sweep: ok"
