#!/usr/bin/python3
"""The RBC campaign at H = 96 (data/rbc_H96): fits, regime measures, the paper's Figs. 2, 6, 7
and 9b, and the RBC section of docs/validation.md, all from the committed result files.

Usage (from the repository root, after a build):
  PYTHONPATH=build/python /usr/bin/python3 scripts/rbc_campaign.py [GOUGE]
Writes data/rbc_H96/fit.toml and fit_N1e-3.toml (`gouge fit`), data/rbc_H96/table.md,
docs/figures/rbc_H96/*.png, and the text between the rbc-campaign markers of
docs/validation.md. A run that is not steady is listed with its state and left out of fits."""
import glob
import os
import re
import subprocess
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import gouge  # noqa: E402
from doc_section import replace_section  # noqa: E402

ROOT = "data/rbc_H96"
FIGURES = "docs/figures/rbc_H96"
GOUGE = sys.argv[1] if len(sys.argv) > 1 else "build/coupling/gouge"
PAPER = {"mu_qs": (0.258, 0.002), "mu_a": (0.85, 0.05), "mu_b": (0.81, 0.04), "phi_qs": (0.1858, 0.0004),
         "phi_a": (0.224, 0.004), "phi_b": (0.85, 0.02), "critical_porosity_excess": (3.2e-3, 0.7e-3)}
PAPER_IC = (6e-3, 1e-3)


def scene_number(path):
    return int(re.search(r"scene(\d+)\.h5$", path).group(1))


def load_runs():
    runs = []
    for group in ("runs_high", "runs_mid", "runs_low", "runs_width"):
        for path in sorted(glob.glob(f"{ROOT}/{group}/scene*.h5"), key=scene_number):
            r = gouge.read(path)
            scene = tomllib.loads(r.scene)
            run = dict(path=path, group=group, name=f"{group}/scene{scene_number(path)}", result=r,
                       N=scene["loading"]["normal_stress"], I_set=scene["loading"].get("inertial_number", np.nan),
                       seed=scene["run"]["seed"], L=scene["layer"]["length"], state=r.state,
                       I=r.inertial_number, mu=r.friction, mu_err=r.summary.get("friction_err", np.nan),
                       phi=r.summary["porosity"], phi_err=r.summary.get("porosity_err", np.nan),
                       cpu=r.summary.get("cpu_seconds", np.nan), strain=scene["run"]["strain"])
            loc = gouge.localization(r) if r.snapshot_velocity is not None else None
            if r.state == "running":  # an unfinished run: listed, not measured
                loc = None
            run["loc"] = loc
            run["banded"] = loc["banded_fraction"] if loc else np.nan
            run["frames"] = loc["frames"] if loc else 0
            com = r.series["com_velocity_x"]
            half = com[len(com) // 2:]  # the second half: past the start-up transient
            run["com_spread"] = np.std(half) / r.wall_velocity
            runs.append(run)
    return runs


def fit(paths, out):
    text = subprocess.run([GOUGE, "fit", *paths, "-o", out], capture_output=True, text=True)
    if text.returncode not in (0, 1):  # 1: written, but no law could be fitted (too few steady runs)
        raise SystemExit(f"gouge fit failed: {text.stderr}")
    with open(out, "rb") as f:
        return tomllib.load(f)


def fmt(x, digits=4):
    return "not run" if x is None or (isinstance(x, float) and not np.isfinite(x)) else f"{x:.{digits}g}"


def table(runs):
    lines = ["| run | N | I (set) | seed | L | strain | state | I | mu | phi | banded frames | COM spread / V | CPU s |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in runs:
        banded = f"{r['banded']:.2f} of {r['frames']}" if r["frames"] else "no snapshots"
        lines.append(f"| {r['name']} | {r['N']:.0e} | {r['I_set']:.0e} | {r['seed']} | {r['L']:.0f} | {r['strain']:g} | "
                     f"{r['state']} | {r['I']:.3e} | {r['mu']:.4f} +- {r['mu_err']:.4f} | "
                     f"{r['phi']:.5f} +- {r['phi_err']:.5f} | {banded} | {r['com_spread']:.3f} | {r['cpu']:.0f} |")
    return "\n".join(lines) + "\n"


def steady(runs, **where):
    return [r for r in runs if r["state"] == "steady" and all(r[k] == v for k, v in where.items())]


def eq5(I, law):
    return law["mu_qs"] + law["mu_a"] * I ** law["mu_b"]


def eq8(I, law):
    return law["phi_qs"] + law["phi_a"] * I ** law["phi_b"]


def figure_profiles(runs):
    """Fig. 2a-d: instantaneous profiles and COM velocity at the low and the high end."""
    low = min((r for r in runs if r["frames"] and r["group"] == "runs_low"), key=lambda r: (r["I"], r["seed"]))
    high = [r for r in runs if r["frames"] and r["N"] == low["N"] and abs(r["I_set"] - 1e-2) < 1e-9 and r["L"] == 48][0]
    fig, axes = plt.subplots(2, 2, figsize=(9, 7.5))
    for col, r in enumerate((low, high)):
        res = r["result"]
        V, H = res.wall_velocity, res.thickness
        frames = res.snapshot_velocity
        ax = axes[0, col]
        picks = np.linspace(0, len(frames) - 1, 6).astype(int)
        for n, k in enumerate(picks):
            ax.plot(frames[k] / V, res.y / H, lw=1, label="instantaneous (6 frames)" if n == 0 else None)
        ax.plot(res.velocity_x / V, res.y / H, "k--", lw=1.5, label=f"time average ({r['strain']:g} strains)")
        ax.set(xlabel="$v_x / V$", ylabel="$y / H$", ylim=(0, 1),
               title=f"({'ab'[col]}) RBC, I = {r['I']:.1e}, N = {r['N']:.0e}, H = 96")
        ax.legend(loc="upper left", fontsize=7)
        if col == 1:
            inset = ax.inset_axes([0.66, 0.14, 0.31, 0.36])
            inset.plot(res.shear_rate * H / V, res.y / H, "k-", lw=1)
            inset.set_title(r"$\dot\gamma H / V$ against $y/H$", fontsize=6)
            inset.tick_params(labelsize=6)
        ax = axes[1, col]
        t, com = res.series["time"], res.series["com_velocity_x"]
        strain = res.series["strain"]
        ax.plot(strain, com / V, lw=0.7)
        ax.axhline(0.5, color="k", ls="--", lw=1)
        ax.set(xlabel="strain (top-wall displacement / H)", ylabel="centre-of-mass $v_x / V$",
               title=f"({'cd'[col]}) I = {r['I']:.1e}: spread / V = {r['com_spread']:.3f}")
    fig.tight_layout()
    fig.savefig(f"{FIGURES}/fig2_profiles_com.png", dpi=110)
    plt.close(fig)
    return low, high


def figure_law(runs, law, key, label, fname, equation, paper_law):
    """Fig. 2e (friction) or Fig. 6 (porosity) against I, by N, with the fit and the paper's law."""
    fig, ax = plt.subplots(figsize=(6, 4.5))
    inset = ax.inset_axes([0.12, 0.5, 0.38, 0.42])
    markers = {1e-4: "o", 1e-3: "s"}
    for N in sorted({r["N"] for r in runs}):
        sel = steady(runs, N=N, L=48)
        x = np.array([r["I"] for r in sel])
        y = np.array([r[key] for r in sel])
        e = np.array([r[key + "_err"] for r in sel])
        for a in (ax, inset):
            a.errorbar(x, y, e, fmt=markers.get(N, "^"), ms=4, capsize=2, label=f"N = {N:.0e} ({len(sel)} runs)")
    grid = np.logspace(-4, -1, 100)
    # A law the steady runs do not resolve is not in the fit file's [laws]: no gouge curve then.
    resolved = all(f"{key}_{p}" in law for p in ("qs", "a", "b"))
    for a in (ax, inset):
        a.plot(grid, equation(grid, paper_law), "k--", lw=1, label=f"{label}, paper")
        if resolved:
            a.plot(grid, equation(grid, law), "r-", lw=1, label=f"{label}, gouge fit (both N)")
    if not resolved:
        ax.set_title(f"{label}: not resolved by the steady runs (no gouge fit drawn)", fontsize=8)
    ax.set_xscale("log")
    ax.set(xlabel="inertial number I", ylabel=key.replace("mu", "friction mu").replace("phi", "porosity phi"),
           xlim=(6e-5, 0.15))
    inset.set_xlim(0, 0.1)
    inset.tick_params(labelsize=7)
    inset.set_title("linear scale", fontsize=7)
    ax.legend(loc="lower right", fontsize=7)
    fig.tight_layout()
    fig.savefig(f"{FIGURES}/{fname}", dpi=110)
    plt.close(fig)


def figure_porosity_profiles(runs):
    """Fig. 7's RBC half: porosity profiles at the lowest I (one per seed) and a distributed control."""
    fig, ax = plt.subplots(figsize=(4.5, 6))
    lowest = min(r["I_set"] for r in runs if r["group"] == "runs_low")
    for r in steady(runs, group="runs_low"):
        if r["I_set"] == lowest:
            res = r["result"]
            ax.plot(res.porosity, res.y / res.thickness, lw=1,
                    label=f"I = {r['I']:.1e}, seed {r['seed']}: phi = {r['phi']:.4f}")
    control = [r for r in steady(runs, N=1e-3, L=48) if abs(r["I_set"] - 3e-2) < 1e-9]
    for r in control:
        res = r["result"]
        ax.plot(res.porosity, res.y / res.thickness, "k:", lw=1, label=f"I = {r['I']:.1e}: phi = {r['phi']:.4f}")
    ax.set(xlabel="porosity (slab)", ylabel="$y / H$", ylim=(0, 1), title="RBC, H = 96, N = 1e-3")
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.12))
    fig.tight_layout()
    fig.savefig(f"{FIGURES}/fig7_porosity_profiles.png", dpi=110)
    plt.close(fig)


def figure_band_porosity(runs, law, excess):
    """Fig. 9b: porosity inside and outside the fast zones against I, with Eq. 8 and phi_c."""
    fig, ax = plt.subplots(figsize=(6, 4.5))
    sel = [r for r in steady(runs, L=48) if r["loc"]]
    I = np.array([r["I"] for r in sel])
    ax.plot(I, [r["loc"]["porosity_inside"] for r in sel], "*", ms=7, label="inside fast zones")
    ax.plot(I, [r["loc"]["porosity_outside"] for r in sel], "o", mfc="none", label="outside fast zones")
    grid = np.logspace(-4, -1, 100)
    if all(k in law for k in ("phi_qs", "phi_a", "phi_b")):
        ax.plot(grid, eq8(grid, law), "k--", lw=1, label="Eq. 8, gouge fit")
        ax.axhline(law["phi_qs"] + excess, color="r", lw=1, label=f"phi_c = phi_qs + {excess:.4f} (gouge fit)")
    ax.axvline(6.75e-3, color="0.4", lw=1, ls=":", label="I_c = 6.75e-3 (the paper's laws, Eq. 11-12)")
    ax.axvline(1e-3, color="0.4", lw=1, ls="-.", label="I = 1e-3 (the band runs of Sect. 6 below it)")
    ax.set_xscale("log")
    ax.set(xlabel="inertial number I", ylabel="porosity", xlim=(6e-5, 0.15))
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(f"{FIGURES}/fig9b_band_porosity.png", dpi=110)
    plt.close(fig)


def figure_regime(runs, ic):
    fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.8))
    for N, m, size in ((1e-3, "s", 7), (1e-4, "o", 5)):
        sel = [r for r in runs if r["N"] == N and r["frames"] and r["L"] == 48]
        label = f"N = {N:.0e} ({len(sel)} runs)"
        left.plot([r["I"] for r in sel], [r["banded"] for r in sel], m, ms=size, mfc="none", label=label)
        right.plot([r["I"] for r in sel], [r["com_spread"] for r in sel], m, ms=size, mfc="none", label=label)
    for ax in (left, right):
        ax.set_xscale("log")
        if ic > 0:
            ax.axvline(ic, color="r", lw=1, label=f"I_c = {ic:.2g} (gouge fit)")
        else:  # Eq. 8 or the excess not resolved: the paper's laws' I_c instead
            ax.axvline(PAPER_IC[0], color="r", lw=1, ls="--", label=f"I_c = {PAPER_IC[0]:.2g} (the paper's; gouge's not fitted)")
        ax.set_xlabel("inertial number I")
        ax.set_xlim(6e-5, 0.15)
        ax.legend(fontsize=7)
    left.axhline(0.8, color="0.4", lw=0.8, ls=":", label="targets: >= 0.8 below I = 1e-3, <= 0.1 from 1e-2")
    left.axhline(0.1, color="0.4", lw=0.8, ls=":")
    left.legend(fontsize=7, loc="upper right")
    left.set(ylabel="share of frames banded", ylim=(-0.03, 1.4), yticks=[0, 0.2, 0.4, 0.6, 0.8, 1.0],
             title="80% of the jump within 0.6 H, below the null")
    right.set(ylabel="std of COM velocity / V", title="COM velocity spread (2nd half of each run)")
    fig.tight_layout()
    fig.savefig(f"{FIGURES}/regime.png", dpi=110)
    plt.close(fig)


def section(runs, fit_all, fit_N3, ic_fit):
    law, f = fit_all["laws"], fit_all["fit"]
    used = steady(runs, L=48)
    replicates = f.get("replicate_groups", 0)
    lines = ["<!-- rbc-campaign:begin (generated by scripts/rbc_campaign.py; do not edit by hand) -->",
             "## RBC at the paper's scale (data/rbc_H96)",
             f"{len(runs)} RBC runs at H = 96 (walls.spacing 1.2): L = 48 unless stated, N = 1e-4 and 1e-3, "
             f"I = 1e-4 .. 0.1; below I = 1e-3 three seeds per point. {len(used)} steady runs at L = 48 enter the "
             f"fits; the others are listed with their state in data/rbc_H96/table.md. Errors: each run's "
             f"standard error (integrated autocorrelation time) plus, in quadrature, the sample-to-sample scatter of the {replicates} replicate "
             f"groups ({f.get('replicate_runs', 0)} runs; friction {f.get('sample_scatter_friction', 0):.4f}, "
             f"porosity {f.get('sample_scatter_porosity', 0):.5f}). Intervals are 95%.",
             "",
             "| quantity | paper | gouge, both N | gouge, N = 1e-3 only | verdict |", "|---|---|---|---|---|"]
    for key in ("mu_qs", "mu_a", "mu_b", "phi_qs", "phi_a", "phi_b", "critical_porosity_excess"):
        p = PAPER[key]
        a = law.get(key)
        ci = law.get(key + "_ci95")
        b = fit_N3["laws"].get(key)
        cib = fit_N3["laws"].get(key + "_ci95")
        # gouge fit's own verdict (fit file [paper]): consistent only when the misfit-scaled
        # interval overlaps the paper's and is at most 3x as wide.
        judged = fit_all.get("paper", {}).get(key, {})
        verdict = f"{judged.get('verdict', 'not fitted')} ({judged.get('width_ratio', 0):.1f}x the paper's width)" \
            if a is not None else "not fitted"
        both = f"{a:.4g} [{ci[0]:.4g}, {ci[1]:.4g}]" if a is not None else "not fitted"
        only = f"{b:.4g} [{cib[0]:.4g}, {cib[1]:.4g}]" if b is not None else "not fitted"
        lines.append(f"| {key} | {p[0]:g} +- {p[1]:g} | {both} | {only} | {verdict} |")
    ic, ic_ci = f.get("critical_inertial_number"), f.get("critical_inertial_number_ci95", [np.nan, np.nan])
    ic_verdict = "consistent" if ic_ci[0] <= PAPER_IC[0] + PAPER_IC[1] and ic_ci[1] >= PAPER_IC[0] - PAPER_IC[1] else \
        "differs"
    ic_n3 = fit_N3["fit"].get("critical_inertial_number")
    if ic:  # 0 or absent: Eq. 8 or the excess not resolved
        lines.append(f"| I_c (Eq. 11) | 6e-3 +- 1e-3 | {ic:.3g} [{ic_ci[0]:.3g}, {ic_ci[1]:.3g}] | "
                     f"{f'{ic_n3:.3g}' if ic_n3 else 'not fitted'} | {ic_verdict} |")
    else:
        lines.append("| I_c (Eq. 11) | 6e-3 +- 1e-3 | not fitted | not fitted | not fitted |")
    lines += ["", f"Fit quality: chi2/dof {f['chi2_dof']:.2f} (friction) and {f['chi2_dof_porosity']:.2f} (porosity) "
              f"over both N; {fit_N3['fit']['chi2_dof']:.2f} and {fit_N3['fit']['chi2_dof_porosity']:.2f} at N = 1e-3 "
              "alone."]
    # N dependence at matched I.
    pairs = []
    for r in steady(runs, N=1e-4, L=48):
        twin = [q for q in steady(runs, N=1e-3, L=48) if abs(q["I_set"] - r["I_set"]) < 1e-12]
        if twin:
            q = twin[0]
            pairs.append((r["I_set"], r["mu"] - q["mu"], np.hypot(r["mu_err"], q["mu_err"]), r["phi"] - q["phi"],
                          np.hypot(r["phi_err"], q["phi_err"])))
    if pairs:
        lines += ["", "**Normal stress.** The paper finds mu(I) independent of N. At matched I (seed 1 each):",
                  "", "| I | mu(1e-4) - mu(1e-3) | phi(1e-4) - phi(1e-3) |", "|---|---|---|"]
        for I, dmu, emu, dphi, ephi in sorted(pairs):
            lines.append(f"| {I:.0e} | {dmu:+.4f} +- {emu:.4f} | {dphi:+.5f} +- {ephi:.5f} |")
        def combined(values, errors):
            w = 1 / np.asarray(errors) ** 2
            return float(np.sum(w * values) / np.sum(w)), float(1 / np.sqrt(np.sum(w)))
        dmu, emu = combined([p[1] for p in pairs], [p[2] for p in pairs])
        dphi, ephi = combined([p[3] for p in pairs], [p[4] for p in pairs])
        def reading(d, e):
            z = abs(d) / e
            return (f"{d:+.4g} +- {e:.2g} ({z:.1f} standard errors: "
                    + ("an N dependence" if z > 3 else "suggestive, not conclusive" if z > 2 else "no resolved N dependence")
                    + ")")
        lines += ["", f"Weighted over the matched I: mu(1e-4) - mu(1e-3) = {reading(dmu, emu)}; "
                  f"phi(1e-4) - phi(1e-3) = {reading(dphi, ephi)}. Batch errors only here (one sample per N at "
                  "these I). A lower porosity at the higher N is expected from the contacts' overlap, "
                  "delta/d ~ N (Sect. 3): Eq. 8 fitted over both N does not model it, which is part of its "
                  "chi2/dof."]
    # Regime.
    lines += ["", "**Localized and distributed shear** (docs/figures/rbc_H96/regime.png, fig2_profiles_com.png). "
              "Two measures per run: the share of snapshot frames banded (the narrowest window holding 80% of "
              "the velocity jump is below 0.6 H and below the white-noise null's 5th percentile; "
              "coupling/analysis/localization.hpp), and the spread of the centre-of-mass velocity over V in the second "
              "half of the run (bands that migrate move the centre of mass). Band width: the 80% window of the "
              "banded frames (the paper: bands about 20 d thick); centre spread: the std of their centres.", "",
              "| I (set) | runs | banded share (min .. max) | COM spread / V (min .. max) | band width of banded frames, median (d) | band-centre spread (d) |",
              "|---|---|---|---|---|---|"]
    for I in sorted({r["I_set"] for r in runs if r["L"] == 48}):
        sel = [r for r in runs if r["I_set"] == I and r["L"] == 48 and r["frames"]]
        if not sel:
            continue
        b = [r["banded"] for r in sel]
        c = [r["com_spread"] for r in sel]
        widths, spreads = [], []
        for r in sel:
            if not r["loc"]:
                continue
            index, H = np.asarray(r["loc"]["index"]), r["result"].thickness
            banded = index < min(r["loc"]["null_threshold"], r["loc"]["banded_index"])
            widths.extend(index[banded] * H)
            if banded.sum() > 1:
                spreads.append(r["loc"]["centre_spread"])
        width = f"{np.median(widths):.0f} ({len(widths)} frames)" if widths else "no banded frame"
        spread = f"{min(spreads):.0f} .. {max(spreads):.0f}" if spreads else "-"
        lines.append(f"| {I:.0e} | {len(sel)} | {min(b):.2f} .. {max(b):.2f} | {min(c):.3f} .. {max(c):.3f} | "
                     f"{width} | {spread} |")
    below = [r for r in runs if r["I_set"] < 1e-3 and r["L"] == 48 and r["frames"]]
    above = [r for r in runs if r["I_set"] >= 1e-2 and r["L"] == 48 and r["frames"]]
    met_low = sum(r["banded"] >= 0.8 for r in below)
    met_high = sum(r["banded"] <= 0.1 for r in above)
    mid = [r["banded"] for r in below + [r for r in runs if r["I_set"] == 1e-3 and r["L"] == 48 and r["frames"]]
           if 5e-4 <= r["I_set"] <= 1e-3]
    com_low = min(r["com_spread"] for r in below) if below else np.nan
    com_high = max(r["com_spread"] for r in above) if above else np.nan
    lines += ["", f"Target: >= 80% of frames banded below I = 1e-3, <= 10% at I >= 1e-2. Met by {met_low} of "
              f"{len(below)} runs below 1e-3 and by {met_high} of {len(above)} at or above 1e-2. The banded share "
              f"rises as I falls; at I = 5e-4 .. 1e-3 it is {min(mid):.2f} .. {max(mid):.2f} (the other frames "
              "hold 80% of the jump in more than 0.6 H: wide or several shear zones). The COM spread separates "
              f"the ends without overlap: >= {com_low:.3f} below 1e-3, <= {com_high:.3f} at or above 1e-2."]
    # Band porosity.
    b = f
    lines += ["", f"**Porosity inside and outside fast zones** (Fig. 9b: docs/figures/rbc_H96/fig9b_band_porosity.png). "
              f"Below I = {b['band_inertial_limit']:g}: inside - outside = {b['porosity_difference_below']:.4f} +- "
              f"{b['porosity_difference_below_err']:.4f} ({b['band_runs_below']} runs); above (control): "
              f"{b['porosity_difference_above']:.4f} +- {b['porosity_difference_above_err']:.4f} "
              f"({b['band_runs_above']} runs). Read the paper's way, phi_c - phi_qs = "
              f"{law.get('critical_porosity_excess', np.nan):.4f} and I_c = {ic:.3g}. band_signature = "
              f"{str(b['band_signature']).lower()}: "
              + ("the difference below the limit exceeds the control by more than two standard errors, as the "
                 "paper's mechanism (Sect. 6) needs." if b["band_signature"] else
                 "the control above the limit does not differ from the difference below it by two standard "
                 "errors, so these data do not single out a critical porosity that only bands reach; the "
                 "paper's mechanism is neither confirmed nor excluded by them.")]
    width = [r for r in runs if r["L"] == 96]
    if width:
        lines += ["", "**Cell width.** L = 96 beside L = 48 (seed 1, N = 1e-3):", "",
                  "| I (set) | L | state | mu | phi | banded share |", "|---|---|---|---|---|---|"]
        z = []
        for r in width:
            twin = [q for q in runs if q["L"] == 48 and q["N"] == r["N"] and q["I_set"] == r["I_set"] and q["seed"] == 1]
            for q in twin + [r]:
                lines.append(f"| {q['I_set']:.0e} | {q['L']:.0f} | {q['state']} | {q['mu']:.4f} +- {q['mu_err']:.4f} | "
                             f"{q['phi']:.5f} +- {q['phi_err']:.5f} | {q['banded']:.2f} |")
            if twin:
                q = twin[0]
                z.append(("mu", r["I_set"], (r["mu"] - q["mu"]) / np.hypot(r["mu_err"], q["mu_err"])))
                z.append(("phi", r["I_set"], (r["phi"] - q["phi"]) / np.hypot(r["phi_err"], q["phi_err"])))
        if z:
            worst = max(abs(v) for _, _, v in z)
            lines += ["", "L = 96 minus L = 48, in standard errors: " +
                      ", ".join(f"{k} at I = {I:.0e}: {v:+.1f}" for k, I, v in z) + ". " +
                      ("No L dependence is resolved (all within 2 standard errors, one sample each), so L = 48 "
                       "stands for the paper's L = 96 in mu and phi." if worst < 2 else
                       "An L dependence beyond 2 standard errors: the L = 48 data carry it.") +
                      (" The banded share is lower at L = 96 (a slab averages over twice the width)."
                       if any(r["banded"] < q["banded"] for r in width for q in runs
                              if q["L"] == 48 and q["I_set"] == r["I_set"] and q["seed"] == 1 and r["I_set"] < 1e-2)
                       else "")]
    else:
        lines += ["", "**Cell width.** The L = 96 runs (data/rbc_H96/sweep_width.toml): not run yet."]
    lines.append("<!-- rbc-campaign:end -->")
    return "\n".join(lines) + "\n"


def main():
    os.makedirs(FIGURES, exist_ok=True)
    runs = load_runs()
    with open(f"{ROOT}/table.md", "w") as f:
        f.write("# RBC, H = 96: every run (generated by scripts/rbc_campaign.py)\n\n" + table(runs))
    paths48 = [r["path"] for r in runs if r["L"] == 48]
    fit_all = fit(paths48, f"{ROOT}/fit.toml")
    fit_N3 = fit([r["path"] for r in runs if r["L"] == 48 and r["N"] == 1e-3], f"{ROOT}/fit_N1e-3.toml")
    law = fit_all["laws"]
    paper_law = {k: v[0] for k, v in PAPER.items()}
    figure_profiles(runs)
    figure_law(runs, law, "mu", "Eq. 5", "fig2e_friction.png", eq5, paper_law)
    figure_law(runs, law, "phi", "Eq. 8", "fig6_porosity.png", eq8, paper_law)
    figure_porosity_profiles(runs)
    figure_band_porosity(runs, law, law.get("critical_porosity_excess", PAPER["critical_porosity_excess"][0]))
    ic = fit_all["fit"].get("critical_inertial_number", PAPER_IC[0])
    figure_regime(runs, ic)
    text = section(runs, fit_all, fit_N3, ic)
    replace_section("docs/validation.md", "rbc-campaign", text)
    print(text)


if __name__ == "__main__":
    main()
