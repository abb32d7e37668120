#!/usr/bin/env bash
# DEM validation campaign of docs/validation.md: RBC at N = 1e-4 for three inertial numbers and
# two wall roughnesses, SBC above and below yield. Resumable: finished runs are skipped,
# interrupted ones continue from their checkpoints. Usage: scripts/validation.sh [GOUGE] [OUTDIR]
set -euo pipefail
gouge=${1:-build/coupling/gouge}
out=${2:-data/validation}
mkdir -p "$out"
scene="$out/scene.toml"
cat > "$scene" <<'TOML'
[layer]
length = 48
thickness = 24
[loading]
mode = "rate"
normal_stress = 1e-4
inertial_number = 1e-2
[run]
strain = 20.0
checkpoint_every = 2.0
TOML
sbc_scene="$out/scene_sbc.toml"
sed -e 's/mode = "rate"/mode = "stress"/' -e 's/inertial_number = 1e-2/stress_ratio = 0.30/' "$scene" > "$sbc_scene"
run() {  # name, scene, then --set arguments
  local name=$1 scene=$2; shift 2
  if [[ -f "$out/$name.h5" && ! -f "$out/$name.h5.ckpt" ]] || [[ -f "$out/$name.done" ]]; then return; fi
  "$gouge" dem "$scene" -o "$out/$name.h5" --resume --quiet "$@" | tee "$out/$name.txt"
  touch "$out/$name.done"
}
for spacing in 1.0 1.5; do
  for inertial in 1e-2 3e-2 1e-1; do
    run "rbc_I${inertial}_s${spacing}" "$scene" --set walls.spacing=$spacing --set loading.inertial_number=$inertial
  done
done
run sbc_mu0.30 "$sbc_scene" --set loading.stress_ratio=0.30
run sbc_mu0.24 "$sbc_scene" --set loading.stress_ratio=0.24
