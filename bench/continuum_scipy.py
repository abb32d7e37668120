#!/usr/bin/python3
"""SciPy baseline for `gouge bench continuum`: what a user would write instead.

The same problems as the C++ benchmark (Kamrin-Koval NGF, Eq. 5, N = 1e-4, H = 96, A = 0.7,
Dirichlet g_w = 1e-4 at both walls, 256 nodes/cells):
  sbc      steady SBC at mu = 0.30 by solve_bvp
  rbc      steady RBC at V = 1e-2 by brentq over solve_bvp (mu unknown)
  startup  fluidity start-up alone (uniform mu = 0.30, quasistatic momentum) by solve_ivp BDF
  sweep    SBC points over mu in [0.262, 0.40]: timed on a subset, reported per 1e4 points
Prints one line per problem: name, median seconds per solve.
Runs under /usr/bin/python3 (Debian's python3-scipy)."""
import sys, time
import numpy as np
from scipy.integrate import solve_bvp, solve_ivp
from scipy.optimize import brentq

MU_S, A_MU, B_MU = 0.258, 0.85, 0.81
N, H, AMP, GW = 1e-4, 96.0, 0.7, 1e-4
RHO = 4 / np.pi
CELLS = 256

def g_loc(mu):
    return np.sqrt(N / RHO) * ((mu - MU_S) / A_MU) ** (1 / B_MU) / mu if mu > MU_S else 0.0

def sbc(mu, guess=None):
    coop, gl = abs(mu - MU_S), g_loc(mu)
    y = np.linspace(0, H, CELLS)
    def f(yy, u):
        return np.vstack([u[1], coop * (u[0] - gl) / AMP**2])
    def bc(a, b):
        return np.array([a[0] - GW, b[0] - GW])
    u0 = np.zeros((2, y.size)); u0[0] = gl if guess is None else guess
    sol = solve_bvp(f, bc, y, u0, tol=1e-8, max_nodes=100000)
    return sol, mu * np.trapz(sol.sol(y)[0], y)

def rbc(V):
    return brentq(lambda mu: sbc(mu)[1] - V, 0.262, 0.6, xtol=1e-10)  # above the minimum of V(mu)

def startup(mu=0.30):
    h = H / CELLS; gl = g_loc(mu); coop = abs(mu - MU_S)
    t_g = np.sqrt(RHO / N)
    def rhs(t, g):
        ghost_lo, ghost_hi = 2 * GW - g[0], 2 * GW - g[-1]
        gp = np.concatenate(([ghost_lo], g, [ghost_hi]))
        lap = (gp[:-2] - 2 * g + gp[2:]) / h**2
        return (AMP**2 * lap - coop * (g - gl)) / t_g
    sol = solve_ivp(rhs, (0, 2e3 * t_g), np.full(CELLS, 1e-3 * gl), method="BDF", rtol=1e-6, atol=1e-12)
    return sol

def median_time(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter(); fn(); times.append(time.perf_counter() - t0)
    return float(np.median(times))

if __name__ == "__main__":
    quick = "--quick" in sys.argv
    print("sbc", median_time(lambda: sbc(0.30), 3 if quick else 11))
    print("rbc", median_time(lambda: rbc(1e-2), 1 if quick else 5))
    print("startup", median_time(startup, 1 if quick else 5))
    mus = np.linspace(0.262, 0.40, 50 if quick else 200)
    t0 = time.perf_counter()
    for m in mus: sbc(m)
    print("sweep", (time.perf_counter() - t0) / mus.size * 1e4)
