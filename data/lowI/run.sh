#!/usr/bin/env bash
# RBC below and near I_c (L = 48, H = 24, N = 1e-4, spacing 1.5): banding and porosity inside /
# outside fast zones (paper Sect. 6, Fig. 9b). Resumable. Usage: data/lowI/run.sh [GOUGE]
set -euo pipefail
cd "$(dirname "$0")"
gouge=${1:-../../build/coupling/gouge}
for I in 2e-3 5e-3; do
  [[ -f "rbc_I$I.done" ]] && continue
  "$gouge" dem ../example/scene.toml -o "rbc_I$I.h5" --resume --quiet --set loading.inertial_number=$I --set run.strain=6 --set run.max_strain=12 \
    --set run.snapshot_every=0.05 && touch "rbc_I$I.done"
done
