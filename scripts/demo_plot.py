#!/usr/bin/python3
"""The demo's figure: the DEM run's velocity profile beside the continuum solved on the run's own
scene through the Python module: NGF with the fitted parameters of FIT.toml (gouge fit --model
ngf), NGF with its default walls, and the local mu(I) model.
Usage: PYTHONPATH=build/python /usr/bin/python3 scripts/demo_plot.py DEM.h5 OUT.png FIT.toml"""
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import gouge  # noqa: E402

dem = gouge.read(sys.argv[1])
fit_path = sys.argv[3]
fitted = gouge.solve(dem, model="ngf", laws=fit_path)
ngf, local = gouge.solve(dem, model="ngf"), gouge.solve(dem, model="local")
with open(fit_path, "rb") as f:
    fit = tomllib.load(f)
V, H = dem.wall_velocity, dem.thickness
fig, ax = plt.subplots(figsize=(4.8, 5.4))
ax.errorbar(dem.velocity_x / V, dem.y / H, xerr=dem.profiles["velocity_x_err"] / V, fmt="o", ms=4, capsize=2,
            label=f"DEM: mu = {dem.friction:.3f} +- {dem.friction_err:.3f}")
model = fit["model"]
ax.plot(fitted.velocity_x / fitted.wall_velocity, fitted.y / fitted.thickness, "-",
        label=f"NGF fitted (A {model['nonlocal_amplitude']:.2f}, walls {model['wall_fluidity_ratio_bottom']:.2f}/"
              f"{model['wall_fluidity_ratio_top']:.2f} g_loc): mu = {fitted.friction:.3f}")
ax.plot(ngf.velocity_x / ngf.wall_velocity, ngf.y / ngf.thickness, "-.", label=f"NGF, default walls: mu = {ngf.friction:.3f}")
ax.plot(local.velocity_x / local.wall_velocity, local.y / local.thickness, "--",
        label=f"local mu(I), Eq. 5: mu = {local.friction:.3f}")
ax.set(xlabel="$v_x / V$", ylabel="$y / H$", xlim=(0, 1), ylim=(0, 1),
       title=f"RBC, I = {dem.inertial_number:.2g}, H = {H:.0f}, N = {dem.normal_stress:.0e}")
ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14))
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
print(f"figure: {sys.argv[2]} (DEM profile against NGF fitted ({fit_path}), NGF with default walls and the local model)")
