#!/usr/bin/env bash
# ParaView reads gouge's XDMF trajectory and renders it: a short run's -traj.xdmf through
# scripts/render_trajectory.py under pvpython (headless, a virtual X server), the PNG checked:
# the grains are drawn (a few thousand non-white pixels) and coloured by v_x, the top wall's
# side warmer (redder) than the bottom's. Skipped (77) where pvpython or xvfb-run is missing
# (`scripts/setup.sh --viewer` installs them).
set -u
gouge=$1
source_dir=$2
command -v pvpython > /dev/null && command -v xvfb-run > /dev/null || { echo "paraview_render: no pvpython/xvfb-run"; exit 77; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
export GOUGE_CACHE_DIR="$dir/cache"
fail() { echo "FAIL: $*"; exit 1; }
printf '[layer]\nlength = 24\nthickness = 12\n[loading]\nmode = "rate"\nnormal_stress = 1e-3\ninertial_number = 0.05\n[run]\nstrain = 0.3\nseed = 3\ntrajectory_every = 0.1\n' > "$dir/s.toml"
"$gouge" dem "$dir/s.toml" -o "$dir/t.h5" --quiet > /dev/null 2>&1 || fail "gouge dem"
[[ -f "$dir/t-traj.xdmf" ]] || fail "no XDMF beside the trajectory"
# pvpython itself aborts now and then at start-up under a loaded machine (SIGABRT in its X
# set-up, ~1 s in, before reading anything; once in several full test runs here): one retry,
# the first failure printed.
render() {
  timeout 300 xvfb-run -a pvpython "$source_dir/scripts/render_trajectory.py" "$dir/t-traj.xdmf" "$dir/t.png" \
    > "$dir/out" 2>&1
}
if ! render; then
  echo "paraview_render: pvpython failed once, retrying: $(tail -3 "$dir/out")"
  render || fail "pvpython: $(tail -5 "$dir/out")"
fi
frames=$(/usr/bin/python3 -c "import h5py, sys; print(h5py.File(sys.argv[1])['particles/all/position/value'].shape[0])" \
  "$dir/t-traj.h5") || fail "reading the H5MD frames"
((frames >= 3)) || fail "only $frames frames in the trajectory"
grep -q "of $frames written" "$dir/out" || fail "ParaView did not see the trajectory's $frames frames: $(cat "$dir/out")"
/usr/bin/python3 - "$dir/t.png" <<'PY' || fail "the rendered image"
import sys
import matplotlib.image as image
import numpy as np
rgb = image.imread(sys.argv[1])[..., :3]
ink = np.any(rgb < 0.9, axis=2)  # not the white background
rows = np.where(ink[:, : int(0.8 * rgb.shape[1])].any(axis=1))[0]  # left of the colour bar
assert ink.sum() > 5000, f"only {ink.sum()} drawn pixels"
top, bottom = rows.min(), rows.max()
band = max(3, (bottom - top) // 6)
def redness(r0, r1):
    part = rgb[r0:r1, : int(0.8 * rgb.shape[1])]
    mask = np.any(part < 0.9, axis=2)
    return float((part[..., 0] - part[..., 2])[mask].mean())
upper, lower = redness(top, top + band), redness(bottom - band, bottom)
assert upper > lower + 0.3, f"not coloured by v_x: top {upper:.2f}, bottom {lower:.2f} (red - blue)"
print(f"paraview image: {ink.sum()} drawn pixels, red - blue top {upper:.2f}, bottom {lower:.2f}")
PY
echo "paraview_render: ok"
