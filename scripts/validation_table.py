#!/usr/bin/python3
"""Markdown table of a DEM validation campaign (scripts/validation.sh) against Eqs. 5, 6 and 8.
Usage: /usr/bin/python3 scripts/validation_table.py [data/validation]"""
import glob, os, sys
import h5py

folder = sys.argv[1] if len(sys.argv) > 1 else "data/validation"
mu = lambda I: 0.258 + 0.85 * I ** 0.81
phi = lambda I: 0.1858 + 0.224 * I ** 0.85
print("| run | state | I | mu (DEM) | mu Eq. 5 | phi (DEM) | phi Eq. 8 | slip bottom | slip top | bulk rate / (V/H) | prepared phi | transient strain | stop strain |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for path in sorted(glob.glob(os.path.join(folder, "*.h5"))):
    f = h5py.File(path, "r")
    s = f["summary"].attrs
    state = s["state"].decode() if isinstance(s["state"], bytes) else s["state"]
    I = s["inertial_number"]
    ratio = s["bulk_shear_rate"] / s["nominal_shear_rate"] if s["nominal_shear_rate"] else float("nan")
    prepared = f["series/porosity"][0]
    stop = "%.3g" % s["stop_strain"] if state == "stopped" else "-"
    mu_txt = "%.4f +- %.4f" % (s["friction"], s["friction_err"]) if s["friction_err"] > 0 else "%.4f (applied)" % s["friction"]
    print("| %s | %s | %.4g | %s | %.4f | %.4f +- %.4f | %.4f | %.3f +- %.3f | %.3f +- %.3f | %.3f | %.4f | %.2f | %s |" % (
        os.path.basename(path)[:-3], state, I, mu_txt, mu(I), s["porosity"], s["porosity_err"], phi(I),
        s["slip_bottom"], s["slip_bottom_err"], s["slip_top"], s["slip_top_err"], ratio, prepared,
        s["transient_strain"], stop))
