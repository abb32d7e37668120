#!/usr/bin/python3
"""The SBC campaigns with the calibrated walls: near yield at H = 48 (data/sbc_yield, Fig. 4),
SBC at H = 96 over N and mu (data/sbc_H96, Fig. 3 and c_N of Eq. 6 against gouge's own RBC
law from data/rbc_H96), the boundary shear-stress fluctuations of both (Fig. 5), and the
DEM-continuum loop (`gouge fit` -> `gouge compare --laws` on every campaign scene). All from the
committed result files.

Usage (from the repository root, after a build):
  PYTHONPATH=build/python /usr/bin/python3 scripts/sbc_campaign.py [GOUGE]
Writes data/sbc_H96/fit.toml, data/sbc_H96/table.md, data/sbc_H96/loop.md,
docs/figures/sbc/*.png and the text between the sbc-campaign markers of docs/validation.md.
A scene without a finished result is listed as "not run" (or with its state) and left out."""
import glob
import math
import os
import re
import subprocess
import sys
import tempfile
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import gouge  # noqa: E402
from doc_section import replace_section  # noqa: E402
import h5py  # noqa: E402

GOUGE = sys.argv[1] if len(sys.argv) > 1 else "build/coupling/gouge"
FIGURES = "docs/figures/sbc"
RHO = 4 / math.pi
PAPER_CN = (0.17, 0.03)
PAPER_EQ5 = (0.258, 0.85, 0.81)


def scene_number(path):
    return int(re.search(r"scene(\d+)\.h5$", path).group(1))


def load(pattern):
    runs = []
    # A run's trajectory (sceneK-traj.h5, run.trajectory_every > 0) matches the pattern too.
    results = [p for p in glob.glob(pattern) if re.search(r"scene\d+\.h5$", p)]
    for path in sorted(results, key=scene_number):
        r = gouge.read(path)
        scene = tomllib.loads(r.scene)
        s = r.summary
        runs.append(dict(path=path, result=r, scene=scene, state=r.state, N=scene["loading"]["normal_stress"],
                         mode=scene["loading"].get("mode", "rate"), mu=r.friction,
                         mu_err=s.get("friction_err", np.nan), I=r.inertial_number,
                         I_err=s.get("inertial_number_err", np.nan), phi=s["porosity"],
                         phi_err=s.get("porosity_err", np.nan), H=s["thickness"], L=scene["layer"]["length"],
                         seed=scene["run"].get("seed", 1), fluct=s.get("shear_stress_fluctuation", np.nan),
                         strain=s.get("strain", np.nan), cpu=s.get("cpu_seconds", np.nan)))
    return runs


def planned(sweep):
    """Scenes a sweep file names: list of dicts of swept values."""
    with open(sweep, "rb") as f:
        plan = tomllib.load(f)
    axes = plan.get("zip", {})
    n = len(next(iter(axes.values()))) if axes else 0
    return [{k: v[i] for k, v in axes.items()} for i in range(n)]


def fit_c_n(points, law, k=0.3):
    """gouge fit's weighted linear fit of c_N (coupling/analysis/fitting.cpp), redone here to
    give chi2/dof and the fit's sensitivity to the RBC law. points: (mu, N, I, I_err)."""
    mu_qs, a, b = law
    szz = szr = 0.0
    rows = []
    for mu, N, I, e in points:
        if mu <= mu_qs:
            continue
        e = max(e, 0.005 * I)
        i0 = ((mu - mu_qs) / a) ** (1 / b)
        z = i0 * N ** k / (mu - mu_qs)
        szz += z * z / e ** 2
        szr += z * (I - i0) / e ** 2
        rows.append((z, I - i0, e))
    if len(rows) < 2:
        return None
    c = szr / szz
    chi2 = sum(((r - c * z) / e) ** 2 for z, r, e in rows) / (len(rows) - 1)
    return c, chi2, len(rows)


def gouge_fit(paths, out):
    text = subprocess.run([GOUGE, "fit", *paths, "-o", out], capture_output=True, text=True)
    if text.returncode not in (0, 1):  # 1: written, but no law could be fitted
        raise SystemExit(f"gouge fit failed: {text.stderr}")
    with open(out, "rb") as f:
        return tomllib.load(f)


def eq5(I, law):
    return law[0] + law[1] * np.power(I, law[2])


def eq6_inertial(mu, N, law, c_n, k=0.3):
    """Eq. 6 as gouge fits it: I = I0(mu) (1 + c_N N^k / (mu - mu_qs)), I0 the inverse of Eq. 5."""
    mu_qs, a, b = law
    i0 = np.power(np.maximum(mu - mu_qs, 1e-12) / a, 1 / b)
    return i0 * (1 + c_n * N ** k / (mu - mu_qs))


# ---------------------------------------------------------------- Fig. 4: near yield
def near_yield():
    runs = load("data/sbc_yield/runs/scene*.h5")
    rows = ["| mu | seed | state | strain reached | I (mean of the kept part) |", "|---|---|---|---|---|"]
    by_mu = {}
    for r in runs:
        mu = r["scene"]["loading"]["stress_ratio"]
        flowed = r["state"] in ("steady", "transient")
        by_mu.setdefault(mu, []).append(r["state"])
        rows.append(f"| {mu:.2f} | {r['seed']} | {r['state']} | {r['strain']:.2f} | {r['I']:.3g} |")
    fig, axes = plt.subplots(1, len(by_mu), figsize=(4.2 * len(by_mu), 3.6), sharey=True, squeeze=False)
    colours = plt.cm.viridis(np.linspace(0, 0.85, 5))
    for ax, mu in zip(axes[0], sorted(by_mu)):
        for r in [q for q in runs if q["scene"]["loading"]["stress_ratio"] == mu]:
            s = r["result"].series
            t_i = math.sqrt(RHO / r["N"])
            inertial = np.abs(s["top_velocity_x"]) / (s["thickness"] * math.sqrt(r["N"] / RHO))
            style = "--" if r["state"] == "stopped" else "-"
            ax.semilogy(s["time"] / t_i, np.maximum(inertial, 1e-6), style, color=colours[(r["seed"] - 1) % 5],
                        label=f"seed {r['seed']} ({r['state']})")
        ax.set_title(f"SBC mu = tau/N = {mu:.2f}")
        ax.set_xlabel("time / inertial time d sqrt(rho/N)")
        ax.set_ylim(1e-6, 3e-2)
        ax.legend(fontsize=7, loc="lower left")
    axes[0][0].set_ylabel("I from the top wall's velocity")
    fig.suptitle("Near yield, H = 48, N = 1e-3, calibrated walls: flow or stop by sample (Fig. 4)", fontsize=9)
    fig.tight_layout()
    fig.savefig(f"{FIGURES}/fig4_flow_or_stop.png", dpi=120)
    plt.close(fig)
    summary = []
    for mu in sorted(by_mu):
        states = by_mu[mu]
        stopped = sum(s == "stopped" for s in states)
        strains = [r["strain"] for r in runs if r["scene"]["loading"]["stress_ratio"] == mu and r["state"] != "stopped"]
        summary.append((mu, len(states), stopped, len(states) - stopped, min(strains) if strains else None))
    return "\n".join(rows), summary


# ---------------------------------------------------------------- Fig. 3 and c_N
def sbc_h96(fit_law):
    runs = load("data/sbc_H96/runs/scene*.h5")
    plan = planned("data/sbc_H96/sweep.toml")
    by_index = {scene_number(r["path"]): r for r in runs}
    rows = ["| scene | N | mu | state | strain | I (DEM) | Eq. 6, paper (c_N 0.17, Eq. 5 of the paper) "
            "| Eq. 6, gouge's RBC law and fitted c_N | phi |", "|---|---|---|---|---|---|---|---|---|"]
    law = (fit_law["mu_qs"], fit_law["mu_a"], fit_law["mu_b"])
    c_n = fit_law.get("c_N")
    for i, p in enumerate(plan):
        N, mu = p["loading.normal_stress"], p["loading.stress_ratio"]
        paper = eq6_inertial(mu, N, PAPER_EQ5, PAPER_CN[0])
        ours = f"{eq6_inertial(mu, N, law, c_n):.4g}" if c_n is not None else "c_N not fitted"
        r = by_index.get(i)
        if r is None:
            rows.append(f"| scene{i} | {N:g} | {mu:.2f} | not run | | | {paper:.4g} | {ours} | |")
            continue
        done = r["state"] in ("steady", "transient", "stopped")
        I_text = f"{r['I']:.4g} ± {r['I_err']:.2g}" if done else "(running)"
        rows.append(f"| scene{i} | {N:g} | {mu:.2f} | {r['state']} | {r['strain']:.2f} | {I_text} | {paper:.4g} | "
                    f"{ours} | {r['phi']:.4f} |")
    return "\n".join(rows), runs


def figure_fig3(sbc_runs, rbc_runs, fit_law, fitted=True):
    law = (fit_law["mu_qs"], fit_law["mu_a"], fit_law["mu_b"])
    c_n = fit_law.get("c_N")
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    Ns = sorted({r["N"] for r in sbc_runs})
    colours = dict(zip(Ns, plt.cm.plasma(np.linspace(0, 0.8, max(len(Ns), 1)))))
    rbc = [r for r in rbc_runs if r["state"] == "steady" and r["L"] == 48]
    ax.errorbar([r["I"] for r in rbc], [r["mu"] for r in rbc], yerr=[r["mu_err"] for r in rbc], fmt="o", ms=4,
                color="0.4", mfc="none", label="RBC, H = 96 (data/rbc_H96)", zorder=2)
    grid = np.logspace(-4, -0.7, 200)
    ax.plot(grid, eq5(grid, law), "k-", lw=1,
            label="Eq. 5 fitted to the RBC runs" if fitted else "Eq. 5, reference law (the RBC runs do not resolve it)")
    mus = np.linspace(law[0] + 1e-3, 0.42, 200)
    for N in Ns:
        for state, face in (("steady", None), ("transient", "none")):
            pts = [r for r in sbc_runs if r["N"] == N and r["state"] == state]
            if not pts:
                continue
            ax.errorbar([r["I"] for r in pts], [r["mu"] for r in pts], xerr=[r["I_err"] for r in pts], fmt="s", ms=5,
                        color=colours[N], mfc=face, label=f"SBC, N = {N:g}" + (" (transient)" if face else ""),
                        zorder=3)
        if c_n is not None:
            ax.plot(eq6_inertial(mus, N, law, c_n), mus, "--", color=colours[N], lw=1)
    ax.set_xscale("log")
    ax.set_xlim(5e-5, 0.2)
    ax.set_ylim(0.24, 0.42)
    ax.set_xlabel("I")
    ax.set_ylabel("mu (SBC: tau/N applied; RBC: measured)")
    title = "SBC at H = 96 against gouge's RBC law (Fig. 3)"
    if c_n is not None:
        title += f"; dashed: Eq. 6, c_N = {c_n:.3f}"
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(f"{FIGURES}/fig3_sbc_friction.png", dpi=120)
    plt.close(fig)


# ---------------------------------------------------------------- Fig. 5: fluctuations
def fluctuations(rbc_runs, sbc_runs, yield_runs):
    rbc = [r for r in rbc_runs if r["state"] == "steady" and np.isfinite(r["fluct"])]
    sbc = [r for r in sbc_runs + yield_runs if r["state"] in ("steady", "transient") and np.isfinite(r["fluct"])]
    fig, ax = plt.subplots(figsize=(9.0, 4.4))
    Ns = sorted({r["N"] for r in rbc + sbc})
    colours = dict(zip(Ns, plt.cm.plasma(np.linspace(0, 0.8, max(len(Ns), 1)))))
    for N in Ns:
        pts = [r for r in rbc if r["N"] == N and r["L"] == 48]
        if pts:
            ax.loglog([r["I"] for r in pts], [r["fluct"] for r in pts], "o", color=colours[N],
                      label=f"RBC, L = 48, N = {N:g}")
        pts = [r for r in rbc if r["N"] == N and r["L"] == 96]
        if pts:
            ax.loglog([r["I"] for r in pts], [r["fluct"] for r in pts], "o", mfc="none", color=colours[N],
                      label=f"RBC, L = 96, N = {N:g}")
        pts = [r for r in sbc if r["N"] == N]
        if pts:
            ax.loglog([r["I"] for r in pts], [r["fluct"] for r in pts], "s", color=colours[N],
                      label=f"SBC, L = 48, N = {N:g}")
    low = {}
    for target in (1e-4, 1e-3):
        v = [r["fluct"] for r in rbc if abs(r["I"] / target - 1) < 0.05 and r["L"] == 48]
        low[target] = (float(np.mean(v)), float(np.std(v, ddof=1)) if len(v) > 1 else float("nan"), len(v))
    plateau = low
    slope = {}
    for N in Ns:
        high = [r for r in rbc if r["I"] >= 0.99e-2 and r["L"] == 48 and r["N"] == N]
        if len(high) < 3:
            continue
        x, y = np.log([r["I"] for r in high]), np.log([r["fluct"] for r in high])
        A = np.vstack([x, np.ones_like(x)]).T
        coef, *_ = np.linalg.lstsq(A, y, rcond=None)
        resid = y - A @ coef
        cov = np.linalg.inv(A.T @ A) * (resid @ resid) / max(len(x) - 2, 1)
        slope[N] = (float(coef[0]), float(math.sqrt(cov[0, 0])), len(high))
        grid = np.logspace(-2, -0.95, 20)
        ax.loglog(grid, np.exp(coef[1]) * grid ** coef[0], "-", color=colours[N], lw=1,
                  label=f"RBC N = {N:g}: I^{coef[0]:.2f} (I >= 1e-2)")
    ax.set_xlabel("I")
    ax.set_ylabel("std(sigma_xy(H)) / N")
    ax.set_title("Boundary shear-stress fluctuations, H = 96 (SBC near yield: H = 48) (Fig. 5)", fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    fig.tight_layout()
    fig.savefig(f"{FIGURES}/fig5_fluctuations.png", dpi=120)
    plt.close(fig)
    # L scaling: L = 96 against L = 48 at the same I and N.
    pairs = []
    for w in [r for r in rbc if r["L"] == 96]:
        for n in [r for r in rbc if r["L"] == 48 and r["N"] == w["N"] and abs(r["I"] / w["I"] - 1) < 0.02]:
            pairs.append((w["I"], w["N"], n["fluct"], w["fluct"]))
    return plateau, slope, pairs, len(rbc), len(sbc)


# ---------------------------------------------------------------- Fig. 8: thickness
def central_rate(r):
    """The shear rate at H/2 (the paper's I_loc): the mean of the profile's slabs nearest H/2."""
    y, rate = r["result"].profiles["y"], r["result"].profiles["shear_rate"]
    if len(y) < 4:
        return float("nan")
    k = np.argsort(np.abs(y - 0.5 * r["H"]))[:2]
    return float(np.mean(rate[k]))


def thickness(sbc_runs, fit_law):
    runs = [r for r in sbc_runs if r["N"] == 1e-3]
    runs += load("data/sbc_thickness/runs_thin/scene*.h5") + load("data/sbc_thickness/runs_h192/scene*.h5")
    law = (fit_law["mu_qs"], fit_law["mu_a"], fit_law["mu_b"])
    c_n = fit_law.get("c_N")
    plan_H = {24: 48, 48: 48, 96: 48, 192: 96}
    mus = [0.27, 0.29, 0.32, 0.36, 0.40]
    cell = {}
    for r in runs:
        H0 = r["scene"]["layer"]["thickness"]
        cell[(H0, round(r["mu"], 3))] = r
    head = "| mu | " + " | ".join(f"H = {H} (L = {L})" for H, L in plan_H.items()) + " | Eq. 6 (gouge's law, c_N) |"
    rows = [head, "|---" * (len(plan_H) + 2) + "|"]
    loc_rows = ["| H | mu | state | I | I_loc = gammadot(H/2) d / sqrt(N/rho) | I from the middle-half slope |",
                "|---|---|---|---|---|---|"]
    for mu in mus:
        line = f"| {mu:.2f} |"
        for H in plan_H:
            r = cell.get((H, mu))
            if r is None:
                line += " not run |"
            elif r["state"] in ("running",):
                line += f" (running, strain {r['strain']:.1f}) |"
            elif r["state"] == "stopped":
                line += " stopped |"
            else:
                mark = "*" if r["state"] == "transient" else ""
                line += f" {r['I']:.4f}{mark} |"
                scale = math.sqrt(r["N"] / RHO)
                loc_rows.append(f"| {H} | {mu:.2f} | {r['state']} | {r['I']:.4f} | {central_rate(r) / scale:.4f} | "
                                f"{r['result'].summary.get('bulk_shear_rate', float('nan')) / scale:.4f} |")
        eq6 = f"{eq6_inertial(mu, 1e-3, law, c_n):.4f}" if c_n is not None else "c_N not fitted"
        rows.append(line + f" {eq6} |")
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), sharey=True)
    colours = dict(zip(plan_H, plt.cm.viridis(np.linspace(0, 0.85, len(plan_H)))))
    for H in plan_H:
        pts = [cell[(H, mu)] for mu in mus if (H, mu) in cell and cell[(H, mu)]["state"] in ("steady", "transient")]
        if not pts:
            continue
        scale = math.sqrt(1e-3 / RHO)
        axes[0].plot([r["I"] for r in pts], [r["mu"] for r in pts], "o-", color=colours[H], label=f"H = {H}")
        axes[1].plot([central_rate(r) / scale for r in pts], [r["mu"] for r in pts], "o-", color=colours[H],
                     label=f"H = {H}")
    grid = np.linspace(law[0] + 2e-3, 0.41, 100)
    for ax in axes:
        if c_n is not None:
            ax.plot(eq6_inertial(grid, 1e-3, law, c_n), grid, "k--", lw=1, label="Eq. 6 (gouge's law, fitted c_N)")
        ax.set_xscale("log")
        ax.set_xlim(5e-3, 0.3)
        ax.legend(fontsize=7, loc="upper left")
    axes[0].set_xlabel("I = V d / (H sqrt(N/rho))")
    axes[1].set_xlabel("I_loc from the shear rate at H/2")
    axes[0].set_ylabel("mu = tau / N")
    fig.suptitle("SBC over thickness, N = 1e-3, calibrated walls (Fig. 8); * transient runs included", fontsize=9)
    fig.tight_layout()
    fig.savefig(f"{FIGURES}/fig8_thickness.png", dpi=120)
    plt.close(fig)
    return "\n".join(rows), "\n".join(loc_rows), runs


def thick_verdict(runs):
    """Relative I of each H against H = 96 at the same mu (N = 1e-3), over runs that flowed."""
    cell = {}
    for r in runs:
        if r["N"] == 1e-3 and r["state"] in ("steady", "transient"):
            cell[(r["scene"]["layer"]["thickness"], round(r["mu"], 3))] = r["I"]
    lines = []
    for H in (24, 48, 192):
        ratios = [(mu, cell[(H, mu)] / cell[(96, mu)]) for (h, mu) in sorted(cell) if h == H and (96, mu) in cell]
        if ratios:
            lines.append(f"- H = {H} against H = 96: I ratio " + ", ".join(f"{q:.2f} at mu = {mu:.2f}"
                                                                            for mu, q in ratios) + ".")
    dev = [abs(cell[(h, mu)] / cell[(96, mu)] - 1) for (h, mu) in cell if h != 96 and (96, mu) in cell]
    if lines:
        lines.append(f"  Largest departure from H = 96: {100 * max(dev):.0f}% over {len(dev)} pairs. The paper (Fig. "
                     "8a): thin layers flow faster at a given mu, most near mu_qs, and the H dependence fades once "
                     "the layer holds a bulk between its tails.")
    return lines


def figure_tails(runs, mu_qs):
    """The excess shear rate over the middle-half rate against the distance from each wall."""
    pts = [r for r in runs if r["state"] == "steady" and r["mode"] == "stress" and r["N"] == 1e-3
           and r["scene"]["layer"]["thickness"] >= 96]
    if not pts:
        return 0
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.0), sharey=True)
    cmap = plt.cm.viridis
    excess = [r["mu"] - mu_qs for r in pts]
    lo, hi = min(excess), max(excess)
    for r in pts:
        y, rate = r["result"].profiles["y"], r["result"].profiles["shear_rate"]
        bulk = r["result"].summary.get("bulk_shear_rate", float("nan"))
        if not (bulk > 0):
            continue
        colour = cmap(0.85 * (r["mu"] - mu_qs - lo) / max(hi - lo, 1e-9))
        H0 = r["scene"]["layer"]["thickness"]
        style = "-" if H0 > 150 else "--"
        for ax, distance, sel in ((axes[0], y, y < 0.5 * r["H"]), (axes[1], r["H"] - y, y > 0.5 * r["H"])):
            d = distance[sel]
            e = (rate[sel] - bulk) / bulk
            order = np.argsort(d)
            ax.semilogy(d[order], np.maximum(e[order], 1e-3), style, color=colour, lw=1,
                        label=f"H = {H0:g}, mu = {r['mu']:.2f}")
    for ax, wall in zip(axes, ("bottom", "top")):
        ax.set_xlabel(f"distance from the {wall} wall (d)")
        ax.set_xlim(0, 60)
        ax.set_ylim(1e-3, 10)
    axes[0].set_ylabel("(shear rate - middle-half rate) / middle-half rate")
    axes[1].legend(fontsize=6.5, loc="upper right", ncol=2)
    fig.suptitle("SBC boundary tails, N = 1e-3, H = 96 (dashed) and 192 (solid), steady runs; values below 1e-3 "
                 "drawn at 1e-3", fontsize=9)
    fig.tight_layout()
    fig.savefig(f"{FIGURES}/tails.png", dpi=120)
    plt.close(fig)
    return len(pts)


# gouge's default laws (the paper's Eq. 5 and Eq. 8, continuum/laws.hpp)
DEFAULT_LAWS = {"mu_qs": 0.258, "mu_a": 0.85, "mu_b": 0.81, "phi_qs": 0.1858, "phi_a": 0.224, "phi_b": 0.85}


# ---------------------------------------------------------------- the loop
CALIBRATION = "data/calibration/ngf_fit.toml"

def loop(runs, fit_path):
    rows = ["| scene | BC | N | I (DEM) | model | mu or I error | profile RMS(v/V) | tails DEM b/t (d) | "
            "tails model b/t (d) | regime: DEM / I vs I_c / localizing | CPU s DEM / model |",
            "|---|---|---|---|---|---|---|---|---|---|---|"]
    tally = {}
    with tempfile.TemporaryDirectory() as tmp:
        # The fit file's [laws] only: its [model] (NGF from the tail fits) is a parametrisation the
        # cross-validation does not know; local, NGF default and auto here run as they were
        # cross-validated (scripts/cross_validate.py), so auto's evidence speaks of these rows.
        laws_only = f"{tmp}/laws.toml"
        with open(fit_path, "rb") as f:
            fitted_laws = tomllib.load(f).get("laws", {})
        with open(laws_only, "w") as f:
            f.write("[laws]\n" + "".join(f"{k} = {v!r}\n" for k, v in fitted_laws.items()
                                         if isinstance(v, (int, float))))
        for r in runs:
            if r["state"] not in ("steady",):
                continue
            name = os.path.relpath(r["path"], "data")
            for model in ("local", "ngf", "ngf_fitted", "auto"):
                out = f"{tmp}/c.h5"
                # ngf_fitted: NGF with the parameters the repository ships (data/calibration/ngf_fit.toml:
                # A and each wall's ratio fitted to the 24 campaign-3 RBC runs, the reference laws).
                laws = CALIBRATION if model == "ngf_fitted" else laws_only
                kind = "ngf" if model == "ngf_fitted" else model
                run = subprocess.run([GOUGE, "compare", r["path"], "--laws", laws, "--model", kind, "-o", out,
                                      "--quiet"], capture_output=True, text=True)
                if run.returncode != 0:
                    rows.append(f"| {name} | {r['mode']} | {r['N']:g} | {r['I']:.3g} | {model} | failed: "
                                f"{run.stderr.strip()[:60]} | | | | | |")
                    continue
                with h5py.File(out, "r") as f:
                    attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f["comparison"].attrs.items()}
                text = {k: v for k, v in attrs.items() if isinstance(v, str)}
                get = lambda k: float(attrs.get(k, float("nan")))  # noqa: E731
                if r["mode"] == "rate":
                    err = get("friction_model") - get("friction_reference")
                    err_text = f"mu {err:+.4f}"
                else:
                    err = get("inertial_model") / get("inertial_reference") - 1
                    err_text = f"I {100 * err:+.0f}%"
                used = "ngf fitted" if model == "ngf_fitted" else text.get("model", model)
                if model == "auto" and "ngf_fitted" in text.get("model_reason", "").split(": ")[-1]:
                    used = "ngf fitted"
                if model == "auto":
                    used = f"auto: {used}"
                regimes = (text.get("regime_reference"), text.get("regime_criterion"), text.get("regime_localizing"))
                tally.setdefault((r["mode"], model), []).append((abs(err), get("profile_rms"), regimes))

                def tails(prefix):
                    # a tail not fitted (or longer than the layer) is shown as "-"
                    def one(w):
                        v = get(f"{prefix}_{w}")
                        return f"{v:.2g}" if 0 < v <= r["H"] else "-"
                    return "/".join(one(w) for w in ("bottom", "top"))
                regime = f"{text.get('regime_reference', '?')} / {text.get('regime_criterion', '?')} / " \
                         f"{text.get('regime_localizing', '?')}"
                rows.append(f"| {name} | {r['mode']} | {r['N']:g} | {r['I']:.3g} | {used} | {err_text} | "
                            f"{get('profile_rms'):.3f} | {tails('tail_reference')} | {tails('tail_model')} | {regime} | "
                            f"{get('cpu_reference'):.0f} / {get('cpu_model'):.2g} |")
    return "\n".join(rows), tally


def main():
    os.makedirs(FIGURES, exist_ok=True)
    rbc_runs = []
    for group in ("runs_high", "runs_mid", "runs_low", "runs_width"):
        rbc_runs += load(f"data/rbc_H96/{group}/scene*.h5")
    yield_table, yield_summary = near_yield()
    sbc_runs = load("data/sbc_H96/runs/scene*.h5")
    steady_sbc = [r["path"] for r in sbc_runs if r["state"] == "steady"]
    rbc48 = [r["path"] for r in rbc_runs if r["L"] == 48]
    thick_paths = [r["path"] for r in load("data/sbc_thickness/runs_*/scene*.h5") if r["state"] == "steady"]
    # c_N at H = 96 (the RBC runs and the H = 96 SBC runs); the tails over every thickness too.
    fit = gouge_fit(rbc48 + steady_sbc, "data/sbc_H96/fit.toml")
    fit_tails = gouge_fit(rbc48 + steady_sbc + thick_paths, "data/sbc_thickness/fit.toml")
    # A law the runs do not resolve is not in the fit file's [laws] (gouge fit writes it as a
    # comment): the reference law (gouge's defaults, the paper's Eq. 5 and 8) stands in, and the
    # text says so.
    law = dict(fit["laws"])
    defaulted = [k for k in DEFAULT_LAWS if k not in law]
    law = {**DEFAULT_LAWS, **law}
    sbc_table, _ = sbc_h96(law)
    figure_fig3(sbc_runs, rbc_runs, law, fitted="mu_qs" not in defaulted)
    yield_runs = load("data/sbc_yield/runs/scene*.h5")
    plateau, slope, pairs, n_rbc, n_sbc = fluctuations(rbc_runs, sbc_runs, yield_runs)
    thick_table, loc_table, thick_runs = thickness(sbc_runs, law)
    # and the SBC runs of campaign 3 (dense samples, H = 96; the NGF fit saw none of them)
    campaign3_sbc = load("data/campaign3/sbc_high_N/scene*.h5") + load("data/campaign3/sbc_small_N/scene*.h5")
    loop_runs = ([r for r in rbc_runs if r["L"] == 48] + sbc_runs + [r for r in thick_runs if r not in sbc_runs]
                 + campaign3_sbc)
    loop_table, tally = loop(loop_runs, "data/sbc_H96/fit.toml")
    with open("data/sbc_H96/table.md", "w") as f:
        f.write("# SBC, H = 96 (generated by scripts/sbc_campaign.py)\n\n" + sbc_table + "\n")
    with open("data/sbc_H96/loop.md", "w") as f:
        f.write("# DEM against the continuum on every campaign scene (generated by scripts/sbc_campaign.py)\n\n"
                + loop_table + "\n")

    out = ["<!-- sbc-campaign:begin (generated by scripts/sbc_campaign.py; do not edit) -->",
           "## SBC with the calibrated walls (data/sbc_yield, data/sbc_H96)", ""]
    out.append("### Near yield (Fig. 4; H = 48, L = 48, N = 1e-3, from rest)")
    out.append("")
    for mu, n, stopped, flowed, _ in yield_summary:
        out.append(f"- mu = {mu:.2f}: {stopped} of {n} samples stopped, {flowed} flowed.")
    stopping = [mu for mu, n, stopped, flowed, _ in yield_summary if stopped]
    out.append("")
    out.append("Verdict: the paper has samples stopping up to mu ~ 0.28; here samples stop "
               + (f"at mu = {', '.join(f'{m:.2f}' for m in stopping)} only" if stopping else "at none of these mu")
               + f", within the flowing runs' {min(f[4] for f in yield_summary if f[4] is not None):.1f} strains "
               "or more (a longer run could still stop a flowing sample).")
    out += ["", "Figure: docs/figures/sbc/fig4_flow_or_stop.png. Every run:", "", yield_table, ""]
    out.append("### SBC at H = 96 and c_N of Eq. 6 against gouge's own RBC law (Fig. 3)")
    out.append("")
    cn = law.get("c_N")
    if cn is not None:
        ci = law.get("c_N_ci95", [float("nan")] * 2)
        overlap = ci[0] <= PAPER_CN[0] + PAPER_CN[1] and ci[1] >= PAPER_CN[0] - PAPER_CN[1]
        eq5_source = "not resolved by them, the reference law" if "mu_qs" in defaulted else "fitted"
        out.append(f"`gouge fit` on the {sum(r['state'] == 'steady' for r in rbc_runs if r['L'] == 48)} steady RBC runs of data/rbc_H96 (L = 48; Eq. 5 {eq5_source}: mu_qs "
                   f"{law['mu_qs']:.4f}, a {law['mu_a']:.3f}, b {law['mu_b']:.3f}) and the {len(steady_sbc)} steady "
                   f"SBC runs: c_N = {cn:.3f} [{ci[0]:.3f}, {ci[1]:.3f}] (95%), paper {PAPER_CN[0]} ± {PAPER_CN[1]}: "
                   f"{'overlaps' if overlap else 'does not overlap'} (data/sbc_H96/fit.toml).")
        pts = [(r["mu"], r["N"], r["I"], r["I_err"]) for r in sbc_runs if r["state"] == "steady"]
        base = fit_c_n(pts, (law["mu_qs"], law["mu_a"], law["mu_b"]))
        lo_hi = [fit_c_n(pts, (m, law["mu_a"], law["mu_b"])) for m in law.get("mu_qs_ci95", [])]
        if base:
            text = (f"The interval counts the SBC points' errors with the RBC law held fixed: the same fit gives "
                    f"chi2/dof = {base[1]:.1f} over {base[2]} points")
            if all(lo_hi):
                text += (f", and c_N = {lo_hi[0][0]:.3f} .. {lo_hi[1][0]:.3f} with mu_qs at the ends of its own "
                         f"interval ({law['mu_qs_ci95'][0]:.4f}, {law['mu_qs_ci95'][1]:.4f})")
            if all(lo_hi):
                spread = abs(lo_hi[1][0] - lo_hi[0][0])
                text += (": the RBC law's uncertainty moves c_N more than the SBC points' errors do"
                         if spread > ci[1] - ci[0] else ": the SBC points' errors dominate")
            out.append("")
            out.append(text + ".")
            if base[1] > 3:
                out.append("")
                out.append(f"Verdict: Eq. 6 with one c_N and N^0.3 does not describe these runs (chi2/dof "
                           f"{base[1]:.0f}); the per-N values below show how the shift over gouge's RBC law "
                           "changes with N.")
        per_N = []
        for N in sorted({p[1] for p in pts}):
            f = fit_c_n([p for p in pts if p[1] == N], (law["mu_qs"], law["mu_a"], law["mu_b"]))
            if f:
                per_N.append(f"{f[0]:.3f} at N = {N:g} ({f[2]} runs)")
        if per_N:
            out.append("")
            out.append("c_N at each N alone (same law): " + ", ".join(per_N) + ".")
    else:
        out.append(f"c_N: not fitted ({len(steady_sbc)} steady SBC runs so far; "
                   f"status {fit['fit'].get('c_N_status', '?')}).")
    out += ["", "Figure: docs/figures/sbc/fig3_sbc_friction.png. Every scene of the sweep "
            "(data/sbc_H96/table.md):", "", sbc_table, ""]
    out.append("### Boundary shear-stress fluctuations (Fig. 5)")
    out.append("")
    out.append("std(sigma_xy(H))/N is the standard deviation of the instantaneous shear stress on the top wall "
               "(its contact force / L) over the samples after the MSER cut: every 0.005 strain under RBC, every "
               "0.5 inertial times under SBC.")
    for target, (mean, sd, n) in sorted(plateau.items()):
        out.append(f"- RBC at I = {target:g} (L = 48, N = 1e-3, {n} runs): {mean:.4f} ± {sd:.4f} (SD over runs).")
    lowest = plateau[min(plateau)]
    highest = plateau[max(plateau)]
    falls = lowest[0] + 2 * math.hypot(lowest[1], highest[1]) < highest[0]
    out.append(f"  The paper's RBC plateau at low I is ~2e-2: at I = {min(plateau):g} gouge's is {lowest[0] / 0.02:.1f}x "
               "that, and from I = " + f"{max(plateau):g} down it " + ("still falls (by more than twice the "
               "combined spread) rather than levelling off." if falls else "levels off within the spread."))
    for N, (b, e, n) in sorted(slope.items()):
        out.append(f"- RBC at I >= 1e-2, N = {N:g} ({n} runs): growth as I^{b:.2f} ± {e:.2f} (least squares in "
                   "log-log, standard error); the paper ~I^0.7.")
    for I, N, f48, f96 in pairs:
        out.append(f"- L = 96 against L = 48 at I = {I:.3g}, N = {N:g}: {f96:.4f} against {f48:.4f}, ratio "
                   f"{f96 / f48:.2f} (1/sqrt(2) = 0.71 if the wall averages independent stretches).")
    sbc_f = [r for r in sbc_runs + yield_runs if r["state"] in ("steady", "transient") and np.isfinite(r["fluct"])]
    ref = sorted((r["I"], r["fluct"]) for r in rbc_runs if r["state"] == "steady" and r["L"] == 48 and r["N"] == 1e-3)
    if sbc_f and len(ref) > 3:
        xs, ys = np.log([q[0] for q in ref]), np.log([q[1] for q in ref])
        ratios = [r["fluct"] / math.exp(np.interp(math.log(r["I"]), xs, ys)) for r in sbc_f if r["N"] == 1e-3
                  and ref[0][0] <= r["I"] <= ref[-1][0]]
        if ratios:
            out.append(f"- SBC against RBC at the same I (N = 1e-3; RBC interpolated in log-log): SBC / RBC = "
                       f"{np.median(ratios):.2f} (median of {len(ratios)} runs, range {min(ratios):.2f}-"
                       f"{max(ratios):.2f}); the paper finds SBC below RBC and SBC flow ceasing once the "
                       "fluctuations fall below ~1e-2, near I ~ 1e-3.")
    both = {}
    for r in rbc_runs:
        if r["state"] == "steady" and r["L"] == 48 and r["I"] >= 0.99e-2:
            both.setdefault(round(math.log10(r["I"]), 1), {})[r["N"]] = r["fluct"]
    pairs_N = [(k, v[1e-4], v[1e-3]) for k, v in sorted(both.items()) if 1e-4 in v and 1e-3 in v]
    if pairs_N:
        out.append("- RBC, N = 1e-4 against 1e-3 at the same I: " + ", ".join(
            f"{a:.3f} / {b:.3f} at I = {10 ** k:.2g}" for k, a, b in pairs_N) +
            " (the paper: the fluctuations fall with N at fixed I).")
    if sbc_f:
        out.append(f"- SBC ({len(sbc_f)} runs): " + ", ".join(f"{r['fluct']:.3f} at I = {r['I']:.2g}"
                                                            for r in sorted(sbc_f, key=lambda q: q['I'])) + ".")
    out += ["", "Figure: docs/figures/sbc/fig5_fluctuations.png.", ""]
    out.append("### Thickness (Fig. 8) and the boundary tails")
    out.append("")
    out.append("I at given mu (N = 1e-3; H = 96 from data/sbc_H96, the others data/sbc_thickness; * transient):")
    out += ["", thick_table, ""]
    out += thick_verdict(thick_runs)
    out += ["", "I_loc as the paper defines it beside the middle-half slope:", "", loc_table, ""]
    tails = fit_tails["fit"]
    if tails.get("tail_scaling_status") == "converged":
        e = tails["tail_exponent_err"]
        lo, hi = tails.get("tail_friction_excess_range", [float("nan")] * 2)
        out.append(f"Tails (`gouge fit` over the RBC runs of data/rbc_H96 and every steady SBC run above, "
                   f"data/sbc_thickness/fit.toml): at each wall the shear rate is fitted as a bulk level plus an "
                   f"exponential over the half of the layer nearer that wall, both together and with the "
                   f"profile's errors, with no cut on the decay length; {tails['tails']} tails "
                   f"({tails.get('tails_resolved', 0)} resolved), mu - mu_qs from {lo:.3g} to {hi:.3g}. "
                   f"xi = A (mu - mu_qs)^-alpha fits alpha = {tails['tail_exponent']:.2f} "
                   f"[{tails['tail_exponent'] - 1.96 * e:.2f}, {tails['tail_exponent'] + 1.96 * e:.2f}] (95%): "
                   f"{tails.get('tail_exponent_verdict', '')}; the paper 0.4-0.5.")
    else:
        out.append(f"Tails: the scaling fit did not converge ({tails.get('tails', 0)} tails).")
    n_tails = figure_tails(thick_runs, law["mu_qs"])
    out += ["", f"Figures: docs/figures/sbc/fig8_thickness.png; docs/figures/sbc/tails.png (the excess shear rate "
            f"of the {n_tails} steady SBC runs at N = 1e-3, H = 96 and 192, against the distance from each wall)." if n_tails else
            "Figure: docs/figures/sbc/fig8_thickness.png.", ""]
    out.append("### The loop: `gouge fit` -> `gouge compare --laws` on every steady campaign scene")
    out.append("")
    out.append("Laws: data/sbc_H96/fit.toml's [laws] (above; a law it does not resolve is left at the reference's; "
               "its [model], NGF from the tail fits, is not used). Models: the local law, NGF with its defaults, NGF fitted (data/calibration/ngf_fit.toml: A and each wall's "
               "fluidity ratio fitted to the 24 campaign-3 RBC runs, with the reference laws; those runs are not in "
               "this loop), and `--model auto` (the cheapest that meets its accuracy target). Errors: RBC mu (model - DEM), SBC I (model / DEM - 1); RMS of the "
               "velocity profile over V. Medians over the scenes:")
    out.append("")
    out.append("| BC | model | scenes | median abs. mu or I error | within 0.005 in mu / 10% in I | median "
               "profile RMS | RMS <= 0.05 |")
    out.append("|---|---|---|---|---|---|---|")
    for (mode, model), vals in sorted(tally.items()):
        e = np.median([v[0] for v in vals])
        rms = np.median([v[1] for v in vals])
        good = sum(v[0] <= (0.005 if mode == "rate" else 0.10) for v in vals)
        flat = sum(v[1] <= 0.05 for v in vals)
        out.append(f"| {mode} | {model} | {len(vals)} | {e:.3g} | {good} | {rms:.3f} | {flat} |")
    for mode in sorted({m for m, _ in tally}):
        models = {model: vals for (m, model), vals in tally.items() if m == mode}
        singles = [k for k in models if k != "auto"]
        med = {k: (np.median([v[0] for v in models[k]]), np.median([v[1] for v in models[k]])) for k in models}
        best_rms = min(singles, key=lambda k: med[k][1])
        best_err = min(singles, key=lambda k: med[k][0])
        out.append("")
        text = (f"{'RBC' if mode == 'rate' else 'SBC'}: of the single models, the smallest median profile RMS comes "
                f"from {best_rms}, the smallest median {'mu' if mode == 'rate' else 'I'} error from {best_err}.")
        if "auto" in med:
            a = med["auto"]
            text += (f" auto: RMS {a[1]:.3f} against {med[best_rms][1]:.3f} "
                     f"({'as accurate or better' if a[1] <= med[best_rms][1] else 'worse'}), error {a[0]:.3g} against "
                     f"{med[best_err][0]:.3g} ({'as accurate or better' if a[0] <= med[best_err][0] else 'worse'}).")
        out.append(text)
    regime = [v[2] for (mode, model), vals in tally.items() if model == "local" for v in vals if mode == "rate"]
    if regime:
        crit = sum(a == b for a, b, _ in regime)
        locz = sum(a == c for a, _, c in regime)
        out += ["", f"Regime, RBC ({len(regime)} scenes): the DEM's own (banded frames > 50%) and the criterion I < "
                f"I_c agree on {crit}; the DEM's and the localizing model's on {locz}."]
    out += ["", "Every scene: data/sbc_H96/loop.md.", "", "<!-- sbc-campaign:end -->", ""]
    text = "\n".join(out)
    replace_section("docs/validation.md", "sbc-campaign", text)
    print(text)


if __name__ == "__main__":
    main()
