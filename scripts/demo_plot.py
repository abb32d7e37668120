#!/usr/bin/python3
"""The demo's figure: the DEM run's velocity profile beside the continuum (NGF and the local
mu(I) model) solved on the run's own scene, through the Python module.
Usage: PYTHONPATH=build/python /usr/bin/python3 scripts/demo_plot.py DEM.h5 OUT.png"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import gouge  # noqa: E402

dem = gouge.read(sys.argv[1])
ngf, local = gouge.solve(dem, model="ngf"), gouge.solve(dem, model="local")
V, H = dem.wall_velocity, dem.thickness
fig, ax = plt.subplots(figsize=(4.8, 4.2))
ax.errorbar(dem.velocity_x / V, dem.y / H, xerr=dem.profiles["velocity_x_err"] / V, fmt="o", ms=4, capsize=2,
            label=f"DEM: mu = {dem.friction:.3f} +- {dem.friction_err:.3f}")
ax.plot(ngf.velocity_x / ngf.wall_velocity, ngf.y / ngf.thickness, "-", label=f"NGF: mu = {ngf.friction:.3f}")
ax.plot(local.velocity_x / local.wall_velocity, local.y / local.thickness, "--",
        label=f"local mu(I), Eq. 5: mu = {local.friction:.3f}")
ax.set(xlabel="$v_x / V$", ylabel="$y / H$", xlim=(0, 1), ylim=(0, 1),
       title=f"RBC, I = {dem.inertial_number:.2g}, H = {H:.0f}, N = {dem.normal_stress:.0e}")
ax.legend(fontsize=8, loc="upper left")
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
print(f"figure: {sys.argv[2]} (DEM profile against NGF and the local model)")
