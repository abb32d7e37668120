#!/usr/bin/env bash
# The DEM campaigns behind docs/validation.md's sections (walls, RBC and SBC at the paper's
# scale, system size) and docs/lammps.md's
# two-engine table, then their tables and figures. Resumable: finished scenes are never
# rerun (their results are committed under data/), so on a fresh clone this only redraws.
# Usage: scripts/campaigns.sh [GOUGE]        (all three from scratch: ~1.5 h on one core)
set -euo pipefail
cd "$(dirname "$0")/.."
gouge=${1:-build/coupling/gouge}
# Cost estimates (one core, ~2e7 particle-steps/s; particle-steps per strain ~ grains x H / (V dt)):
cat >&2 <<'EST'
campaign estimates on one core from scratch (finished scenes, committed under data/, are skipped;
unfinished ones resume from their committed checkpoints):
  data/walls           12 RBC runs, H = 48, 10 strains                        ~0.5 h
  data/rbc_H96 high    10 RBC runs, H = 96, N = 1e-4 and 1e-3, I = 3e-3..0.1  ~0.3 h
  data/rbc_H96 mid      4 RBC runs, H = 96, N = 1e-4 and 1e-3, I = 2e-3, 5e-3     ~0.4 h
  data/rbc_H96 low     12 RBC runs, H = 96, N = 1e-3, I = 1e-4..1e-3, 3 seeds ~2.1 h
  data/rbc_H96 width    2 RBC runs, H = 96, L = 96, N = 1e-3, I = 1e-3, 3e-2     ~0.5 h
  data/sbc_yield       15 SBC runs, H = 48, N = 1e-3, mu = 0.26-0.28, 5 seeds    <= 1 h
  data/sbc_H96         20 SBC runs, H = 96, N = 1e-6..1e-3, mu = 0.27-0.40       ~1.5 h
                       (measured: N = 1e-6, mu = 0.27 alone 1.0 h, I = 3e-3; the cost goes as 1 / (I sqrt(N)))
  data/sbc_thickness   10 SBC runs, H = 24, 48 (L = 48) and 5 at H = 192 (L = 96), N = 1e-3  ~1 h
  data/engines_rbc      3 RBC runs by gouge and by LAMMPS, H = 32, N = 1e-3               ~0.3 h
  data/system_size     4 RBC runs (spacing 1.5)                                   ~0.3 h
  (data/superseded/: older campaigns, not rerun; data/superseded/README.md)
EST
for s in data/walls/sweep.toml data/rbc_H96/sweep_high.toml data/rbc_H96/sweep_mid.toml data/rbc_H96/sweep_low.toml data/rbc_H96/sweep_width.toml \
  data/sbc_yield/sweep.toml data/sbc_H96/sweep.toml data/sbc_thickness/h192.toml data/sbc_thickness/thin.toml \
  data/engines_rbc/gouge.toml data/engines_rbc/lammps.toml data/system_size/sweep.toml; do
  "$gouge" sweep "$s" --quiet
done
/usr/bin/python3 scripts/walls_table.py data/walls/runs > data/walls/table.md
# RBC at H = 96: fits, regime, Figs. 2, 6, 7, 9b and the RBC section of docs/validation.md.
PYTHONPATH=build/python /usr/bin/python3 scripts/rbc_campaign.py "$gouge" > /dev/null
# SBC with the calibrated walls: Figs. 3, 4, 5, 8, c_N, the loop; the SBC section of docs/validation.md.
PYTHONPATH=build/python /usr/bin/python3 scripts/sbc_campaign.py "$gouge" > /dev/null
# Both DEM engines on three RBC points (docs/lammps.md).
/usr/bin/python3 scripts/engines_table.py > /dev/null
"$gouge" plot data/system_size/runs/scene*.h5 --precision data/example/precision.csv -o docs/figures/system_size
# The reference statistics after judging every result again (docs/validation.md, stats section).
/usr/bin/python3 scripts/stats_report.py "$gouge"
