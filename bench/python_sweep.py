#!/usr/bin/python3
"""A 1e4-point steady sweep from Python (gouge.sweep) beside the same sweep in C++ (`gouge bench
sweep`, run here in the same process tree one after the other) and beside SciPy on the same
problem (bench/continuum_scipy.py's Newton with solve_banded on the same 256-cell grid).
Problem: SBC, H = 96, N = 1e-4, KK-NGF, dirichlet g_w = 1e-4, stress ratio over [0.262, 0.40].
Usage: PYTHONPATH=build/python /usr/bin/python3 bench/python_sweep.py [GOUGE] [--quick]"""
import os
import subprocess
import sys
import time

import numpy as np

import gouge

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import continuum_scipy  # noqa: E402

quick = "--quick" in sys.argv
args = [a for a in sys.argv[1:] if not a.startswith("--")]
gouge_cli = args[0] if args else "build/coupling/gouge"
points = 1000 if quick else 10000
scene = {"layer": {"thickness": 96}, "loading": {"mode": "stress", "normal_stress": 1e-4}}
grid = {"loading.stress_ratio": np.linspace(0.262, 0.40, points)}

print(f"sweep of {points} steady SBC points (H = 96, N = 1e-4, KK-NGF, 256 cells)")
cpp = subprocess.run([gouge_cli, "bench", "sweep"] + (["--quick"] if quick else []), capture_output=True, text=True,
                     check=True).stdout
cpp_seconds = {}
for line in cpp.splitlines():
    if line.startswith("threads "):
        cpp_seconds[line.split()[1].rstrip(":")] = float(line.split()[2])
for threads, name in ((1, "1"), (0, "all")):
    t0 = time.perf_counter()
    out = gouge.sweep(scene, grid, threads=threads)
    seconds = time.perf_counter() - t0
    assert (out["state"] == "steady").all()
    ratio = seconds / cpp_seconds[name]
    print(f"threads {name:>3}: gouge.sweep {seconds:.4f} s, C++ {cpp_seconds[name]:.4f} s, Python / C++ = {ratio:.2f}")
subset = np.linspace(0.262, 0.40, 50 if quick else 500)
t0 = time.perf_counter()
for mu in subset:
    continuum_scipy.sbc(mu, 256)
scipy_seconds = (time.perf_counter() - t0) / subset.size * points
t0 = time.perf_counter()
gouge.sweep(scene, grid, threads=1)
gouge_one = time.perf_counter() - t0
print(f"SciPy (Newton + solve_banded, one thread, timed on {subset.size} points): {scipy_seconds:.4f} s, "
      f"SciPy / gouge.sweep(threads=1) = {scipy_seconds / gouge_one:.2f}")
_, V = continuum_scipy.sbc(0.30, 256)
r = gouge.solve(scene, set=["loading.stress_ratio=0.30"])
print(f"same answer: wall velocity at mu = 0.30, gouge {r.wall_velocity:.12g}, SciPy {V:.12g}")
