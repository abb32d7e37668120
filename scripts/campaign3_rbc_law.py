"""Part 5 of campaign 3 (data/campaign3/rbc_law and rbc_law_L96): the RBC law at N = 1e-3
re-measured, every run judged by the steady-state test, and at the paper's L = 96 beside
L = 48. Used by scripts/campaign3_report.py; every number from the committed result files and
from `gouge fit` over them (its intervals: coupling/analysis/fitting.hpp)."""
import os
import re
import subprocess
import tempfile
import tomllib

import matplotlib.pyplot as plt
import numpy as np

from sbc_campaign import PAPER_EQ5

PAPER_EQ8 = (0.1858, 0.224, 0.85)  # phi_qs, a, b of the paper's Eq. 8
Z95 = 1.959964
FINISHED = ("steady", "transient", "stopped")  # a run in any other state is still running


def run_gouge_fit(paths, extra=()):
    """`gouge fit` over result files (no bootstrap): the whole fit file as a dict. Exit 1 (no law
    of Eq. 5 / 8 could be fitted) still writes the file; its [laws] then lacks the laws."""
    gouge = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "build/coupling/gouge")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "fit.toml")
        done = subprocess.run([gouge, "fit", *paths, "-o", out, "--bootstrap", "0", "--quiet", *extra],
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if done.returncode not in (0, 1) or not os.path.exists(out):
            raise SystemExit(f"gouge fit over {paths} failed: {done.stderr.strip()}")
        with open(out) as f:
            text = f.read()
        fit = tomllib.loads(text)
        fit["text"] = text
        return fit


def set_inertial_number(run):
    return run["scene"]["loading"]["inertial_number"]


def law_fits(runs):
    """Eq. 5 and Eq. 8 by `gouge fit` over the steady L = 48 runs: all of them, and those at
    I (set) >= 1e-3 (below it the measured mu rises again as I falls). (label, runs, fit)."""
    steady = [r for r in runs if r["state"] == "steady" and r["L"] == 48]
    fits = []
    for label, chosen in (("every steady run", steady),
                          ("I >= 1e-3", [r for r in steady if set_inertial_number(r) >= 1e-3])):
        if len({set_inertial_number(r) for r in chosen}) >= 3:  # three parameters a law
            fits.append((label, chosen, run_gouge_fit([r["path"] for r in chosen])))
    return fits


def fitted_laws(fit):
    """Each fitted parameter of Eq. 5 and 8 as (value, 95% low, 95% high, resolved): from [laws]
    when resolved, else from the fit file's comment that gives the unresolved values."""
    laws = {}
    for key in ("mu_qs", "mu_a", "mu_b", "phi_qs", "phi_a", "phi_b"):
        if key in fit["laws"]:
            laws[key] = (fit["laws"][key], *fit["laws"][f"{key}_ci95"], True)
    for line in fit["text"].splitlines():
        if line.startswith("# not resolved"):
            for key, value, lo, hi in re.findall(r"(\w+) = ([-+.\deE]+) \[([-+.\deE]+), ([-+.\deE]+)\]", line):
                laws.setdefault(key, (float(value), float(lo), float(hi), False))
    return laws


def law_text(laws, prefix, status, chi2):
    """One law's parameters with their intervals, or why there are none."""
    if status != "converged" or f"{prefix}_qs" not in laws:
        return f"not fitted ({status})"
    parts = [f"{name} = {laws[f'{prefix}_{key}'][0]:.4g} [{laws[f'{prefix}_{key}'][1]:.4g}, "
             f"{laws[f'{prefix}_{key}'][2]:.4g}]" for key, name in (("qs", f"{prefix}_qs"), ("a", "a"), ("b", "b"))]
    resolved = all(laws[f"{prefix}_{key}"][3] for key in ("qs", "a", "b"))
    return ", ".join(parts) + f" (chi2/dof {chi2:.2f}" + ("" if resolved else "; not resolved: an interval wider "
                                                         "than twice its value") + ")"


def run_table(plan, runs, L):
    """One row per planned scene of a part: its state and measures, or "not run"."""
    lines = ["| I (set) | seed | L | state (strain) | I | mu | phi | independent samples (mu) | banded share | "
             "shear-stress fluctuation / N |", "|---|---|---|---|---|---|---|---|---|---|"]
    for i, scene in enumerate(plan):
        head = f"| {scene['loading.inertial_number']:.0e} | {scene['run.seed']} | {L} |"
        r = runs.get(i)
        if r is None:
            lines.append(head + " not run | | | | | | |")
            continue
        s = r["result"].summary
        if r["state"] not in FINISHED:
            lines.append(head + f" running (strain {r['strain']:.2f}, checkpointed) | | | | | | |")
            continue
        lines.append(head + f" {r['state']} ({r['strain']:.1f}) | {r['I']:.3g} | {r['mu']:.4f} ± {r['mu_err']:.4f} | "
                     f"{r['phi']:.5f} ± {r['phi_err']:.5f} | {s.get('independent_samples_friction_boundary', 0):.0f} | "
                     f"{s.get('banded_fraction', float('nan')):.2f} | {r['fluct']:.3g} |")
    return lines


def width_comparison(runs5a, runs5b):
    """L = 96 against L = 48 at the same I (set) and seed, both finished: differences in
    standard errors, the banded shares and the fluctuations side by side."""
    by_scene = {(set_inertial_number(r), r["seed"]): r for r in runs5a.values() if r["state"] in FINISHED}
    lines = []
    for r in sorted((q for q in runs5b.values() if q["state"] in FINISHED), key=lambda q: (set_inertial_number(q), q["seed"])):
        q = by_scene.get((set_inertial_number(r), r["seed"]))
        if q is None:
            lines.append(f"| {set_inertial_number(r):.0e} | {r['seed']} | no finished L = 48 run of this I and seed in part 5a | | | |")
            continue
        dmu = (r["mu"] - q["mu"]) / np.hypot(r["mu_err"], q["mu_err"])
        dphi = (r["phi"] - q["phi"]) / np.hypot(r["phi_err"], q["phi_err"])
        share = lambda run: run["result"].summary.get("banded_fraction", float("nan"))  # noqa: E731
        lines.append(f"| {set_inertial_number(r):.0e} | {r['seed']} | {dmu:+.1f} | {dphi:+.1f} | "
                     f"{share(q):.2f} / {share(r):.2f} | {q['fluct']:.3g} / {r['fluct']:.3g} |")
    if not lines:
        return ["No L = 96 run has finished yet."]
    return ["| I (set) | seed | mu: L96 - L48 (std errors) | phi: L96 - L48 (std errors) | banded share L48 / L96 | "
            "fluctuation / N, L48 / L96 |", "|---|---|---|---|---|---|"] + lines


def figure(runs5a, runs5b, fits, path):
    """mu(I) and phi(I): steady runs filled, transient hollow, L = 96 as squares; the fits and
    the paper's laws."""
    fig, axes = plt.subplots(1, 2, figsize=(10.5, 4.2))
    grid = np.logspace(-4.2, -0.9, 200)
    for ax, key, paper, name in ((axes[0], "mu", PAPER_EQ5, "Eq. 5"), (axes[1], "phi", PAPER_EQ8, "Eq. 8")):
        for runs, marker, L in ((runs5a, "o", 48), (runs5b, "s", 96)):
            for steady in (True, False):
                pts = [r for r in runs.values() if r["state"] in FINISHED and (r["state"] == "steady") == steady]
                if not pts:
                    continue
                ax.errorbar([r["I"] for r in pts], [r[key] for r in pts], yerr=[Z95 * r[f"{key}_err"] for r in pts],
                            fmt=marker, ms=5, color="C0" if L == 48 else "C3", mfc=None if steady else "none",
                            label=f"L = {L}, {'steady' if steady else 'transient'} ({len(pts)})")
        for (label, chosen, fit), style in zip(fits, ("-", "-.")):
            laws = fitted_laws(fit)
            status = fit["fit"]["friction_status" if key == "mu" else "porosity_status"]
            if status == "converged" and f"{key}_qs" in laws:
                qs, a, b = (laws[f"{key}_{k}"][0] for k in ("qs", "a", "b"))
                span = np.logspace(np.log10(min(r["I"] for r in chosen)), np.log10(max(r["I"] for r in chosen)), 50)
                ax.plot(span, qs + a * span ** b, style, color="0.3", lw=1.2,
                        label=f"gouge fit, {label} ({len(chosen)} runs; over their I)")
        ax.plot(grid, paper[0] + paper[1] * grid ** paper[2], "k--", lw=1, label=f"paper's {name}")
        ax.set_xscale("log")
        ax.set_xlabel("I (measured)")
        ax.set_ylabel("mu" if key == "mu" else "porosity")
        ax.set_ylim(*((0.24, 0.40) if key == "mu" else (0.180, 0.222)))
        ax.set_title(f"RBC, N = 1e-3, H = 96 (error bars 95%): {name}", fontsize=8)
        ax.legend(fontsize=6.5)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def part5_text(plan5a, runs5a, plan5b, runs5b, figure_path, fits=None):
    """`fits`: law_fits(runs5a.values()) when the caller has them already."""
    fits = law_fits(runs5a.values()) if fits is None else fits
    figure(runs5a, runs5b, fits, figure_path)
    lines = [f"### Part 5, the RBC law re-measured (N = 1e-3; figure {figure_path})", "",
             "Part 5a (L = 48) and 5b (L = 96), each run on until steady by the steady-state test or its strain cap; "
             "independent samples are those of the boundary friction (the kept samples over twice their integrated "
             "autocorrelation time); the fluctuation is the boundary shear stress's standard deviation over N (Fig. 5).",
             ""]
    lines += run_table(plan5a, runs5a, 48) + [""] + run_table(plan5b, runs5b, 96)
    low = [r for r in runs5a.values() if r["state"] == "steady" and set_inertial_number(r) <= 5e-4]
    if low:
        counts = ", ".join(f"{r['result'].summary.get('independent_samples_friction_boundary', 0):.0f}" for r in low)
        lines += ["", f"Steady runs at I (set) <= 5e-4: {len(low)}, with {counts} independent samples of mu "
                  "(target >= 20)."]
    for label, chosen, fit in fits:
        laws, info = fitted_laws(fit), fit["fit"]
        verdicts = ", ".join(f"{key} {fit['paper'][key]['verdict']}" for key in ("mu_qs", "mu_a", "mu_b", "phi_qs",
                                                                                   "phi_a", "phi_b"))
        lines += ["", f"`gouge fit` over {label} at L = 48 ({len(chosen)} steady runs, I (set) "
                  f"{min(set_inertial_number(r) for r in chosen):.0e} .. {max(set_inertial_number(r) for r in chosen):.0e}; "
                  f"95% intervals): Eq. 5 {law_text(laws, 'mu', info['friction_status'], info['chi2_dof'])}; Eq. 8 "
                  f"{law_text(laws, 'phi', info['porosity_status'], info['chi2_dof_porosity'])}. Against the paper "
                  f"(Eq. 5: {PAPER_EQ5[0]}, {PAPER_EQ5[1]}, {PAPER_EQ5[2]}; Eq. 8: {PAPER_EQ8[0]}, {PAPER_EQ8[1]}, "
                  f"{PAPER_EQ8[2]}): {verdicts}."]
    by_I = {}
    for r in runs5a.values():
        if r["state"] == "steady":
            by_I.setdefault(set_inertial_number(r), []).append(r)
    mean = lambda i, key: np.mean([r[key] if key != "banded" else r["result"].summary.get("banded_fraction", np.nan)  # noqa: E731
                                   for r in by_I[i]])
    levels = sorted(by_I)
    if len(levels) >= 3 and mean(levels[0], "mu") > mean(levels[1], "mu"):
        lines += ["", "Steady runs by I (set), means of the seeds (mu, phi, banded share): " +
                  "; ".join(f"{i:.0e} ({len(by_I[i])} runs): {mean(i, 'mu'):.4f}, {mean(i, 'phi'):.5f}, "
                            f"{mean(i, 'banded'):.2f}" for i in levels) +
                  f". Below I = {levels[1]:.0e} mu rises again as I falls, with the share of banded frames; Eq. 5 "
                  "(monotonic in I) cannot follow that, hence the second fit, above it."]
    lines += ["", "L = 96 against L = 48, the same I (set) and seed:", ""] + width_comparison(runs5a, runs5b)
    return lines
