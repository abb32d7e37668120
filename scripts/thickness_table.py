#!/usr/bin/python3
"""Fig. 8 as a table: DEM SBC runs over thickness against Eq. 6 and the NGF continuum with the
parameters fitted to the same runs. Runs `gouge fit` on the runs and `gouge compare --laws` on
each, then prints a markdown table.
Usage: /usr/bin/python3 scripts/thickness_table.py [RUNS_DIR] [GOUGE]"""
import glob, os, subprocess, sys, tempfile
import h5py
import numpy as np

runs_dir = sys.argv[1] if len(sys.argv) > 1 else "data/superseded/thickness/runs"
gouge = sys.argv[2] if len(sys.argv) > 2 else "build/coupling/gouge"
paths = sorted(glob.glob(os.path.join(runs_dir, "scene*.h5")), key=lambda p: int(os.path.basename(p)[5:-3]))
tmp = tempfile.mkdtemp()
fit_path = os.path.join(runs_dir, "..", "fit.toml")
subprocess.run([gouge, "fit", *paths, "-o", fit_path], check=True, stdout=sys.stderr)
rows = []
for p in paths:
    f = h5py.File(p, "r")
    s = dict(f["summary"].attrs)
    state = s["state"].decode() if isinstance(s["state"], bytes) else s["state"]
    scene = f["scene"].attrs["toml"]
    scene = scene.decode() if isinstance(scene, bytes) else scene
    H = float([l for l in scene.splitlines() if l.strip().startswith("thickness")][0].split("=")[1])
    if state == "stopped":
        rows.append((H, s["friction"], state, None, None, None, None, None, None))
        continue
    def compare(*extra):
        cmp_path = os.path.join(tmp, os.path.basename(p))
        subprocess.run([gouge, "compare", p, "--laws", fit_path, "-o", cmp_path, *extra], check=True, capture_output=True)
        return dict(h5py.File(cmp_path, "r")["comparison"].attrs)
    c = compare()
    c6 = compare("--set", "model.local_law=eq6")
    rho = 4 / np.pi
    I_loc = s["bulk_shear_rate"] / np.sqrt(s["normal_stress"] / rho)
    mq, a, b = 0.258, 0.85, 0.81
    mu = s["friction"]
    eq6 = ((mu - mq) / a) ** (1 / b) * (1 + 0.17 * s["normal_stress"] ** 0.3 / (mu - mq))
    rows.append((H, mu, state, s["inertial_number"], s.get("inertial_number_err", 0.0), I_loc, eq6,
                 (c["inertial_model"], c6["inertial_model"]),
                 (c["tail_reference_bottom"], c["tail_reference_top"], c["tail_model_bottom"])))
print("| H | mu | state | I (DEM) | I_loc centre (DEM) | I Eq. 6 | I NGF, Eq. 5 local | I NGF, Eq. 6 local | tails DEM bottom / top, NGF (d) |")
print("|---|---|---|---|---|---|---|---|---|")
for H, mu, state, I, Ie, Il, e6, Im, tails in sorted(rows):
    if I is None:
        print("| %g | %.3f | %s | - | - | - | - | - | - |" % (H, mu, state))
        continue
    err = "%.4f +- %.4f" % (I, Ie) if Ie > 0 else "%.4f" % I
    print("| %g | %.3f | %s | %s | %.4f | %.4f | %.4f | %.4f | %.1f / %.1f, %.1f |" % (
        H, mu, state, err, Il, e6, Im[0], Im[1], tails[0], tails[1], tails[2]))
