#!/usr/bin/python3
"""SciPy side of `gouge bench continuum`: the same equations on the same grid, solved the way a
competent SciPy user would, timed; gouge computes every error (against closed forms or its own
fine reference) from the numbers printed here, so both codes are measured by one yardstick.

Problem (as the C++ side): Kamrin-Koval NGF, Eq. 5 (mu_qs 0.258, a 0.85, b 0.81), N = 1e-4,
H = 96, A = 0.7, Dirichlet g_w = 1e-4 at both walls through ghost cells (g_ghost = 2 g_w - g),
finite volumes with cell-centred fluidity.
  sbc CELLS       steady SBC at mu = 0.30: Newton on F(g) = A^2 lap g - |mu - mu_s| (g - g_loc)
                  with the exact tridiagonal Jacobian and scipy.linalg.solve_banded (SciPy has
                  no banded Newton solver; this is the loop one writes), scaled residual 1e-10.
  rbc CELLS       steady RBC at V = 1e-2: scipy.optimize.brentq over mu of the discrete V(mu)
                  of the SBC solve above (the same discrete equations gouge solves for mu, g, w).
  startup RTOL    the full start-up (momentum, fluidity, porosity; RBC ramp V (1 - exp(-t/5 t_i))
                  from rest), 256 cells, as the ODE the DAE reduces to (mu_j = gammadot_j /
                  (g_j + g_floor) eliminated), scipy.integrate.solve_ivp BDF with the exact
                  jac_sparsity (grouped difference quotients and sparse LU), atol = 1e-3 rtol
                  of each variable's scale as gouge's; prints the top friction at t = 1, 10,
                  100, 1000 inertial times.
  sweep           1e4 steady SBC points over mu in [0.262, 0.40] at 256 cells (timed on a subset).
Output lines: `sbc CELLS SECONDS WALL_VELOCITY`, `rbc CELLS SECONDS FRICTION`,
`startup RTOL SECONDS MU1 MU2 MU3 MU4`, `sweep SECONDS_PER_1e4`. Median of repeats.
Runs under /usr/bin/python3 (Debian's python3-scipy)."""
import sys
import time

import numpy as np
import scipy.sparse as sp
from scipy.integrate import solve_ivp
from scipy.linalg import solve_banded
from scipy.optimize import brentq

MU_S, A_MU, B_MU = 0.258, 0.85, 0.81
PHI_QS, A_PHI, B_PHI = 0.1858, 0.224, 0.85
N, H, AMP, GW = 1e-4, 96.0, 0.7, 1e-4
RHO = 4 / np.pi
T_IN = np.sqrt(RHO / N)
RATE_IN = np.sqrt(N / RHO)


def g_loc(mu):
    mu = np.asarray(mu, dtype=float)
    excess = np.clip(mu - MU_S, 0.0, None)
    return np.where(mu > MU_S, RATE_IN * (excess / A_MU) ** (1 / B_MU) / np.maximum(mu, MU_S), 0.0)


def friction(inertial):
    return MU_S + A_MU * inertial ** B_MU


def sbc(mu, cells):
    """Steady fluidity at friction mu; returns (g, V)."""
    h = H / cells
    coop, gl = abs(mu - MU_S), float(g_loc(mu))
    d = AMP**2 / h**2
    g = np.full(cells, max(gl, 1e-3 * max(gl, GW)))
    ab = np.zeros((3, cells))
    ab[0, 1:] = d
    ab[2, :-1] = d
    ab[1, :] = -2 * d - coop
    ab[1, 0] = ab[1, -1] = -3 * d - coop  # ghost 2 g_w - g folds into the wall cells
    fscale = 1.0 / (max(gl, GW) * (d + coop + 1e-3))
    for _ in range(50):
        lap = np.empty(cells)
        lap[1:-1] = g[:-2] - 2 * g[1:-1] + g[2:]
        lap[0] = (2 * GW - g[0]) - 2 * g[0] + g[1]
        lap[-1] = g[-2] - 2 * g[-1] + (2 * GW - g[-1])
        f = d * lap - coop * (g - gl)
        if np.linalg.norm(f * fscale, np.inf) <= 1e-10:
            break
        g -= solve_banded((1, 1), ab, f)
    return g, mu * h * g.sum()


def rbc(V, cells):
    return brentq(lambda mu: sbc(mu, cells)[1] - V, 0.262, 0.6, xtol=1e-14, rtol=4 * np.finfo(float).eps)


class Startup:
    """The transient of continuum/transient_solver.cpp (RBC drive, inertia, dilatancy) as an ODE."""

    def __init__(self, cells=256, V=1e-2):
        self.n, self.V = cells, V
        h0 = H / cells
        self.solid = h0 * (1 - PHI_QS)
        self.mass = RHO * self.solid
        mu_target = friction(V / H / RATE_IN)
        self.g_scale = max(float(g_loc(mu_target)), GW, 1e-8 * RATE_IN)
        self.g_floor = 1e-12 * self.g_scale
        self.t_g, self.ramp, self.gamma_phi = T_IN, 5 * T_IN, 0.05
        self.rate_floor = 1e-9 * RATE_IN
        n = cells
        # State: v_0..v_{n-2} (faces below the top wall), g_0..g_{n-1}, phi_0..phi_{n-1}.
        self.y0 = np.concatenate([np.zeros(n - 1), np.full(n, 1e-3 * self.g_scale), np.full(n, PHI_QS)])
        self.scale = np.concatenate([np.full(n - 1, V), np.full(n, self.g_scale), np.ones(n)])
        # Sparsity: every row of cell j reads cells j-1..j+1 of every field (a superset by a
        # few entries of the exact pattern, which is what grouped differencing needs).
        cell = np.concatenate([np.arange(n - 1), np.arange(n), np.arange(n)])
        near = np.abs(cell[:, None] - cell[None, :]) <= 1
        self.sparsity = sp.csr_matrix(near)

    def fields(self, t, y):
        n = self.n
        v = np.concatenate([y[: n - 1], [self.V * (1 - np.exp(-t / self.ramp))]])
        g, phi = y[n - 1 : 2 * n - 1], y[2 * n - 1 :]
        h = self.solid / (1 - phi)
        rate = np.diff(np.concatenate([[0.0], v])) / h
        mu = rate / (g + self.g_floor)
        return v, g, phi, h, rate, mu

    def rhs(self, t, y):
        v, g, phi, h, rate, mu = self.fields(t, y)
        dv = N * (mu[1:] - mu[:-1]) / self.mass
        between = 0.5 * (h[1:] + h[:-1])
        flux = np.concatenate([[(g[0] - (2 * GW - g[0])) / h[0]], (g[1:] - g[:-1]) / between,
                               [((2 * GW - g[-1]) - g[-1]) / h[-1]]])
        lap = np.diff(flux) / h
        m = np.abs(mu)
        dg = (AMP**2 * lap - np.abs(m - MU_S) * (g - g_loc(m))) / self.t_g
        speed = np.sqrt(rate**2 + self.rate_floor**2)
        target = PHI_QS + A_PHI * (speed / RATE_IN) ** B_PHI
        dphi = speed / self.gamma_phi * (target - phi)
        return np.concatenate([dv, dg, dphi])

    def solve(self, rtol):
        times = np.array([1.0, 10.0, 100.0, 1000.0]) * T_IN
        sol = solve_ivp(self.rhs, (0.0, times[-1]), self.y0, method="BDF", t_eval=times, rtol=rtol,
                        atol=1e-3 * rtol * self.scale, jac_sparsity=self.sparsity)
        if sol.status != 0:
            return [float("nan")] * 4
        return [self.fields(t, sol.y[:, k])[5][-1] for k, t in enumerate(times)]


def median_time(fn, repeat):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.process_time()
        out = fn()
        times.append(time.process_time() - t0)
    return float(np.median(times)), out


if __name__ == "__main__":
    quick = "--quick" in sys.argv
    for cells in (16, 64, 256) if quick else (16, 32, 64, 128, 256, 512, 1024):
        t, (_, V) = median_time(lambda: sbc(0.30, cells), 3 if quick else 21)
        print("sbc", cells, t, repr(V))
        t, mu = median_time(lambda: rbc(1e-2, cells), 1 if quick else 5)
        print("rbc", cells, t, repr(mu))
    startup = Startup()
    for rtol in (1e-3, 1e-5) if quick else (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8):
        t, mus = median_time(lambda: startup.solve(rtol), 1 if quick else 3)
        print("startup", rtol, t, *[repr(m) for m in mus])
    mus = np.linspace(0.262, 0.40, 50 if quick else 500)
    t0 = time.process_time()
    for m in mus:
        sbc(m, 256)
    print("sweep", (time.process_time() - t0) / mus.size * 1e4)
    sys.stdout.flush()
