#!/usr/bin/env bash
# End-to-end example: six small DEM runs (RBC, N = 1e-4, L = 48, H = 24, rough walls with
# spacing 1.5; I = 2e-3 .. 0.1, the two slowest in data/lowI) -> gouge fit -> gouge compare ->
# gouge solve -> gouge plot into docs/figures. About 20 minutes on one core (each run until steady).
# Usage: scripts/example.sh [GOUGE] [OUTDIR]   (finished runs are kept and not rerun)
set -euo pipefail
cd "$(dirname "$0")/.."
gouge=${1:-build/coupling/gouge}
out=${2:-data/example}
mkdir -p "$out" docs/figures
cat > "$out/scene.toml" <<'TOML'
[layer]
length = 48
thickness = 24
[walls]
spacing = 1.5
[loading]
mode = "rate"
normal_stress = 1e-4
inertial_number = 1e-2
[run]
strain = 10.0
until_steady = true
max_strain = 30.0
checkpoint_every = 2.0
TOML
for I in 1e-2 2e-2 5e-2 1e-1; do
  [[ -f "$out/rbc_I$I.done" ]] || { "$gouge" dem "$out/scene.toml" -o "$out/rbc_I$I.h5" --resume --quiet --set loading.inertial_number=$I && touch "$out/rbc_I$I.done"; }
done
bash data/lowI/run.sh "$(realpath "$gouge")"
"$gouge" fit "$out"/rbc_I*.h5 data/lowI/rbc_I*.h5 -o "$out/fit.toml"
"$gouge" compare "$out/rbc_I2e-2.h5" --laws "$out/fit.toml" -o "$out/compare.h5"
"$gouge" solve "$out/scene.toml" --set loading.inertial_number=2e-2 --laws "$out/fit.toml" -o "$out/solve_I2e-2.h5"
"$gouge" bench precision --output "$out/precision.csv"
"$gouge" bench stability --output "$out/stability.csv"
"$gouge" sweep examples/sweep_thickness.toml
"$gouge" plot data/lowI/rbc_I*.h5 "$out"/rbc_I*.h5 "$out/solve_I2e-2.h5" --laws "$out/fit.toml" --precision "$out/precision.csv" \
  --stability "$out/stability.csv" --sweep "$out/sweep_thickness/table.csv" --compare "$out/compare.h5" -o docs/figures
