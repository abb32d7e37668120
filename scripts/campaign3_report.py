#!/usr/bin/python3
"""Campaign 3 (data/campaign3): Eq. 5 at equal N, c_N per N against the same-N RBC law, and
Fig. 4's fraction of samples that stop at H = 96 from dense samples. All from the committed
result files; a planned scene without a finished result is listed as "not run".

Usage (from the repository root, after a build):
  PYTHONPATH=build/python /usr/bin/python3 scripts/campaign3_report.py
Writes data/campaign3/report.md, docs/figures/campaign3/*.png and the text between the
campaign3 markers of docs/validation.md.

Statistics (the conventions of `gouge fit`, coupling/analysis/fitting.hpp): each run's error is
its own standard error (integrated autocorrelation time) plus, in quadrature, the pooled
sample-to-sample scatter of the replicate runs (same scene, another seed) beyond what those
errors explain; intervals are 95%, from the covariance scaled by max(1, chi2/dof)."""
import itertools
import math
import os
import sys
import tomllib

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import h5py  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from campaign3_rbc_law import law_fits, part5_text, run_gouge_fit  # noqa: E402
from campaign3_bracket import part2c_text  # noqa: E402
from campaign3_tails_start import part4c_text, start_dependence  # noqa: E402
from doc_section import replace_section  # noqa: E402
from sbc_campaign import PAPER_CN, PAPER_EQ5, fit_c_n, load, planned, scene_number  # noqa: E402

FIGURES = "docs/figures/campaign3"
PART1 = "data/campaign3/rbc_equal_N"
PART1B = "data/campaign3/rbc_equal_N_more"  # more seeds at N = 1e-5, I = 0.04 and 0.02; joins part 1
PART2 = "data/campaign3/sbc_small_N"
PART2B = "data/campaign3/sbc_high_N"
PART2_REST = "data/campaign3/sbc_small_N_rest"
PART2C = "data/campaign3/sbc_bracket"
PART2C_LOW = "data/campaign3/sbc_bracket_low_mu"  # part 2c at mu = 0.29, N = 1e-5
PART3 = "data/campaign3/yield_H96"
PART3B = "data/campaign3/yield_H96_fast"
PART4 = "data/campaign3/tails"  # its sweep file: tails_flowing.toml
PART4C = "data/campaign3/tails_start"
PART5A = "data/campaign3/rbc_law"
PART5B = "data/campaign3/rbc_law_L96"
REFERENCE_N = 1e-3
PAPER_EQ8 = (0.1858, 0.224, 0.85)
Z95 = 1.959964
SBC_EXPONENT = 0.3  # k of Eq. 6 (the scenes' laws.sbc_exponent)
rng = np.random.default_rng(20261217)


def finished(r):
    return r["state"] in ("steady", "transient", "stopped")


def load_part(directory, sweep=None):
    """Runs of a sweep with the scene each one is (by index in the sweep's plan); the sweep file
    is the directory's name with .toml unless given."""
    plan = planned_grid(sweep or f"{directory}.toml")
    runs = {scene_number(r["path"]): r for r in load(f"{directory}/scene*.h5")} if os.path.isdir(directory) else {}
    return plan, runs


def planned_grid(sweep):
    """Scenes of a [grid] sweep file in gouge sweep's order."""
    with open(sweep, "rb") as f:
        plan = tomllib.load(f)
    if "zip" in plan:
        return planned(sweep)
    grid = plan["grid"]
    keys = sorted(grid)  # gouge sweep's order: keys alphabetical, the last one fastest
    return [dict(zip(keys, values)) for values in itertools.product(*(grid[k] for k in keys))]


# ---------------------------------------------------------------- part 1: Eq. 5 at equal N
def replicate_scatter(groups, key="mu"):
    """Pooled sample-to-sample scatter of `key` beyond the runs' own errors, as gouge fit computes
    it: the pooled variance of replicates about their group mean minus the mean squared error."""
    ss = dof = err2 = 0.0
    n = 0
    for runs in groups.values():
        if len(runs) < 2:
            continue
        mu = np.array([r[key] for r in runs])
        ss += float(np.sum((mu - mu.mean()) ** 2))
        dof += len(runs) - 1
        err2 += float(np.sum([r[key + "_err"] ** 2 for r in runs]))
        n += len(runs)
    if dof == 0:
        return 0.0, 0
    return math.sqrt(max(ss / dof - err2 / n, 0.0)), int(dof)


def eq5_offsets_fit(I, mu, sigma, n_index, n_levels):
    """Weighted least squares of mu = mu_qs + delta_N + a I^b (Eq. 5 with one offset per N,
    delta = 0 at the reference N): linear in (mu_qs, a, delta) for fixed b, b by golden section.
    Returns (parameters [mu_qs, a, b, delta_1..], covariance, chi2, dof)."""
    w = 1.0 / sigma

    def design(b):
        cols = [np.ones_like(I), I ** b] + [(n_index == k).astype(float) for k in range(1, n_levels)]
        return np.column_stack(cols)

    def solve(b):
        A = design(b) * w[:, None]
        coef, *_ = np.linalg.lstsq(A, mu * w, rcond=None)
        return coef, float(np.sum((A @ coef - mu * w) ** 2))

    lo, hi = 0.05, 3.0
    g = (math.sqrt(5) - 1) / 2
    c, d = hi - g * (hi - lo), lo + g * (hi - lo)
    for _ in range(80):
        if solve(c)[1] < solve(d)[1]:
            hi, d = d, c
            c = hi - g * (hi - lo)
        else:
            lo, c = c, d
            d = lo + g * (hi - lo)
    b = 0.5 * (lo + hi)
    coef, chi2 = solve(b)
    params = np.concatenate([[coef[0], coef[1], b], coef[2:]])
    # Jacobian of the model in (mu_qs, a, b, delta...) for the covariance.
    J = np.column_stack([np.ones_like(I), I ** b, coef[1] * I ** b * np.log(I)]
                        + [(n_index == k).astype(float) for k in range(1, n_levels)]) * w[:, None]
    dof = len(mu) - len(params)
    cov = np.linalg.inv(J.T @ J) * max(1.0, chi2 / dof)
    return params, cov, chi2, dof


def eq5_at(I, params, level):
    delta = params[2 + level] if level > 0 else 0.0
    return params[0] + delta + params[1] * np.power(I, params[2])


def part1(runs, plan, key="mu"):
    """The joint fit of Eq. 5 (key mu) or Eq. 8 (key phi) with an offset per N over the steady
    part 1 runs; each run's error (r[key + "_sigma"]) with the replicate scatter added."""
    steady = [r for r in runs.values() if r["state"] == "steady"]
    Ns = sorted({p["loading.normal_stress"] for p in plan}, reverse=True)  # reference N first
    Is = sorted({p["loading.inertial_number"] for p in plan})
    groups = {}
    for r in steady:
        groups.setdefault((r["N"], r["scene"]["loading"]["inertial_number"]), []).append(r)
    scatter, scatter_dof = replicate_scatter(groups, key)
    for r in steady:
        r[key + "_sigma"] = math.hypot(r[key + "_err"], scatter)
    level = {N: k for k, N in enumerate(Ns)}
    I = np.array([r["I"] for r in steady])
    y = np.array([r[key] for r in steady])
    sigma = np.array([r[key + "_sigma"] for r in steady])
    n_index = np.array([level[r["N"]] for r in steady])
    params, cov, chi2, dof = eq5_offsets_fit(I, y, sigma, n_index, len(Ns))
    half = Z95 * np.sqrt(np.diag(cov))
    return dict(key=key, Ns=Ns, Is=Is, groups=groups, scatter=scatter, scatter_dof=scatter_dof, steady=steady,
                params=params, cov=cov, half=half, chi2=chi2, dof=dof, level=level, planned=len(plan),
                finished=sum(finished(r) for r in runs.values()))


def weighted_mean(runs, key):
    """Inverse-variance mean of `key` over runs and its standard error (runs of unequal length)."""
    w = np.array([1 / r[key + "_sigma"] ** 2 for r in runs])
    return float(np.sum(w * [r[key] for r in runs]) / np.sum(w)), float(1 / math.sqrt(np.sum(w)))


def seeds_per_group(p1):
    """How many runs stand in each (N, I) group, as text: "2 seeds" or "2-6 seeds"."""
    counts = sorted({len(g) for g in p1["groups"].values()})
    return f"{counts[0]} seeds" if len(counts) == 1 else f"{counts[0]}-{counts[-1]} seeds"


def matched_differences(p1):
    """q(N, I) - q(reference N, I) at the designed I, from the group means (model-free)."""
    key = p1["key"]
    rows = []
    for I_nominal in p1["Is"]:
        ref = p1["groups"].get((REFERENCE_N, I_nominal), [])
        if not ref:
            continue
        ref_mean, ref_se = weighted_mean(ref, key)
        for N in p1["Ns"][1:]:
            g = p1["groups"].get((N, I_nominal), [])
            if not g:
                continue
            mean, se = weighted_mean(g, key)
            rows.append((I_nominal, N, mean - ref_mean, Z95 * math.hypot(se, ref_se), len(g), len(ref)))
    return rows


def figure_law(p1, paper, equation, label, fname):
    """Data with the joint fit (left) and its residuals in units of the error (right), by N."""
    key = p1["key"]
    fig, (ax, axr) = plt.subplots(1, 2, figsize=(10.5, 4.2))
    colours = dict(zip(p1["Ns"], plt.cm.viridis(np.linspace(0, 0.85, len(p1["Ns"])))))
    grid = np.logspace(math.log10(0.015), math.log10(0.1), 100)
    for N in p1["Ns"]:
        pts = [r for r in p1["steady"] if r["N"] == N]
        ax.errorbar([r["I"] for r in pts], [r[key] for r in pts], yerr=[Z95 * r[key + "_sigma"] for r in pts],
                    fmt="o", ms=4, color=colours[N], label=f"N = {N:g} ({len(pts)} runs)")
        ax.plot(grid, eq5_at(grid, p1["params"], p1["level"][N]), "-", color=colours[N], lw=1)
        axr.plot([r["I"] * (1 + 0.03 * p1["level"][N]) for r in pts],
                 [(r[key] - eq5_at(r["I"], p1["params"], p1["level"][N])) / r[key + "_sigma"] for r in pts], "o",
                 color=colours[N], label=f"N = {N:g}")
    ax.plot(grid, paper[0] + paper[1] * grid ** paper[2], "k--", lw=1, label=f"paper's {equation}")
    ax.set_xscale("log")
    ax.set_xlabel("I")
    ax.set_ylabel(label)
    ax.set_title(f"RBC at equal N, H = 96, L = 48 (error bars 95%); lines: {equation} + offset per N", fontsize=8)
    ax.legend(fontsize=7)
    for y in (-2, 0, 2):
        axr.axhline(y, color="0.6", lw=0.8, ls="-" if y == 0 else ":")
    axr.set_xscale("log")
    axr.set_xlabel("I (points shifted slightly by N)")
    axr.set_ylabel("(data - fit) / error")
    axr.set_title(f"residuals of the joint fit, chi2/dof = {p1['chi2'] / p1['dof']:.2f}", fontsize=8)
    axr.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(f"{FIGURES}/{fname}", dpi=120)
    plt.close(fig)


# ---------------------------------------------------------------- c_N per N
def sbc_points():
    """Steady SBC runs of parts 2 and 2b at mu = 0.29 .. 0.36 (the stress ratios whose I lie in the
    part 1 RBC range), on the same dense samples as part 1."""
    pts = []
    for source, directory in (("part 2", PART2), ("part 2b", PART2B)):
        for r in load(f"{directory}/scene*.h5"):
            if r["state"] == "steady" and 0.285 <= r["mu"] <= 0.365:
                r["source"] = source
                pts.append(r)
    return pts


def rbc_refits(p1, draws=1000):
    """The joint Eq. 5 fit of part 1 redone on the RBC runs' mu drawn from their errors: the
    RBC law's own uncertainty, for every comparison of SBC runs with it."""
    steady = p1["steady"]
    I = np.array([r["I"] for r in steady])
    mu = np.array([r["mu"] for r in steady])
    sigma = np.array([r["mu_sigma"] for r in steady])
    n_index = np.array([p1["level"][r["N"]] for r in steady])
    return [eq5_offsets_fit(I, mu + sigma * rng.standard_normal(len(mu)), sigma, n_index, len(p1["Ns"]))[0]
            for _ in range(draws)]


def same_n_law(q, p1, N):
    """Eq. 5 (mu_qs, a, b) at normal stress N from the joint fit's parameters q."""
    k = p1["level"][N]
    return (q[0] + (q[2 + k] if k > 0 else 0.0), q[1], q[2])


def c_n_per_N(p1, sbc, refits):
    """c_N of Eq. 6 at each N against the same-N RBC law (Eq. 5 + the N's offset), and beside it
    the model-free ratio I_SBC / I_RBC(mu) - 1 at each stress ratio. Interval: percentiles over
    draws that refit the RBC law to the RBC runs' mu drawn from their errors (rbc_refits) and draw
    every SBC I from its error, scaled by sqrt(chi2/dof) of the c_N fit where that exceeds 1 (the
    [stats] misfit scaling); beside it the interval with the RBC law held fixed."""
    out = []
    p = p1["params"]
    for N in p1["Ns"]:
        pts = [r for r in sbc if math.isclose(r["N"], N, rel_tol=1e-9)]

        def law(q):
            return same_n_law(q, p1, N)

        def ratios(q, data):
            return [i / eq5_inverse(m, law(q)) - 1 for m, _, i, _ in data]

        data = [(r["mu"], N, r["I"], r["I_err"]) for r in pts]
        row = dict(N=N, points=len(pts), per_mu=[])
        if not pts:
            out.append(row)
            continue
        # c_N needs two runs; one still gets its model-free ratio (its I error unscaled).
        best = fit_c_n(data, law(p), SBC_EXPONENT) if len(pts) >= 2 else None
        inflate = math.sqrt(max(1.0, best[1])) if best else 1.0
        both, fixed, ratio_draws = [], [], []
        for q in refits:
            noisy = [(m, n, i + inflate * e * rng.standard_normal(), e) for m, n, i, e in data]
            if best:
                c = fit_c_n(noisy, law(q), SBC_EXPONENT)
                if c:
                    both.append(c[0])
                c = fit_c_n(noisy, law(p), SBC_EXPONENT)
                if c:
                    fixed.append(c[0])
            ratio_draws.append(ratios(q, noisy))
        ratio_draws = np.array(ratio_draws)
        best_ratios = ratios(p, data)
        for j, (m, _, i, _) in enumerate(data):
            lo, hi = np.nanpercentile(ratio_draws[:, j], [2.5, 97.5])
            row["per_mu"].append((m, i, best_ratios[j], lo, hi, pts[j]["seed"]))
        if not best:
            out.append(row)
            continue
        row.update(c=best[0], chi2=best[1], used=best[2], inflate=inflate, ci=np.percentile(both, [2.5, 97.5]),
                   ci_fixed=np.percentile(fixed, [2.5, 97.5]), draws=len(both),
                   sources=sorted({r["source"] for r in pts}))
        out.append(row)
    return out


def transient_sbc_rows(p1, refits):
    """The SBC runs of part 2 (mu = 0.29 .. 0.36) that are transient by the steady-state test,
    for orientation only (in no fit): each run's I over its last window against the same-N RBC
    law at its stress ratio, the interval from the RBC law's refits alone (a transient run's I
    has no steady error), and the run's own trend (first and second half, drift z)."""
    rows = []
    for r in load(f"{PART2}/scene*.h5"):
        if r["state"] != "transient" or not 0.285 <= r["mu"] <= 0.365:
            continue
        s = r["result"].summary
        ratios = [r["I"] / eq5_inverse(r["mu"], same_n_law(q, p1, r["N"])) - 1 for q in refits]
        best = r["I"] / eq5_inverse(r["mu"], same_n_law(p1["params"], p1, r["N"])) - 1
        rows.append(dict(N=r["N"], mu=r["mu"], seed=r["seed"], strain=r["strain"], I=r["I"], ratio=best,
                         ci=np.nanpercentile(ratios, [2.5, 97.5]), first=s.get("first_half_inertial_number", np.nan),
                         second=s.get("second_half_inertial_number", np.nan),
                         drift=s.get("drift_z_inertial_number", np.nan),
                         samples=s.get("independent_samples_inertial_number", np.nan)))
    return rows


def transient_sbc_text(rows):
    if not rows:
        return []
    out = ["", "The part 2 runs that are still transient at their end (not in the fits above; for orientation "
           "only): I over the kept window against the same-N RBC law at the run's stress ratio, the interval "
           "from the RBC law's refits alone, and the run's own trend:", "",
           "| N | mu | seed | strain | I (SBC, transient) | I_SBC / I_RBC - 1 | 95% interval (RBC law) | "
           "I first half -> second half | drift z of I | independent samples of I |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['N']:g} | {r['mu']:.2f} | {r['seed']} | {r['strain']:.1f} | {r['I']:.4g} | {r['ratio']:+.3f} | "
                   f"[{r['ci'][0]:+.3f}, {r['ci'][1]:+.3f}] | {r['first']:.4g} -> {r['second']:.4g} | "
                   f"{r['drift']:+.1f} | {r['samples']:.1f} |")
    return out


def eq5_inverse(mu, law):
    """I at which Eq. 5 (mu_qs, a, b) gives mu; NaN at or below mu_qs."""
    mu_qs, a, b = law
    return ((mu - mu_qs) / a) ** (1 / b) if mu > mu_qs and a > 0 else float("nan")


def sign_text(row):
    lo, hi = row["ci"]
    if lo > 0:
        return "positive (SBC flows faster than RBC at the same mu)"
    if hi < 0:
        return "negative (SBC flows slower than RBC at the same mu)"
    return "not decided (the interval holds 0)"


def figure_c_n(rows, transient):
    """Left: c_N per N. Right: each steady SBC run's I over the same-N RBC law's (filled), the
    part 2 runs still transient at their end hollow (not in any fit), the paper's Eq. 6 beside."""
    fig, (ax, axr) = plt.subplots(1, 2, figsize=(13.5, 4.4), gridspec_kw=dict(width_ratios=[1, 1.1]))
    done = [r for r in rows if "c" in r]
    if not done:
        ax.text(0.5, 0.5, "no N with 2 or more steady SBC runs yet", transform=ax.transAxes, ha="center")
    ax.errorbar([r["N"] for r in done], [r["c"] for r in done],
                yerr=[[r["c"] - r["ci"][0] for r in done], [r["ci"][1] - r["c"] for r in done]], fmt="o", color="C0",
                capsize=3, label="gouge: SBC against the same-N RBC law (95%)")
    ax.errorbar([r["N"] * 1.15 for r in done], [r["c"] for r in done],
                yerr=[[r["c"] - r["ci_fixed"][0] for r in done], [r["ci_fixed"][1] - r["c"] for r in done]], fmt="none",
                color="C1", capsize=2, label="the same, RBC law held fixed")
    ax.axhspan(PAPER_CN[0] - PAPER_CN[1], PAPER_CN[0] + PAPER_CN[1], color="0.85", label="paper, 0.17 ± 0.03")
    ax.axhline(0, color="0.5", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlim(3e-7, 3e-3)
    ax.set_xlabel("N")
    ax.set_ylabel("c_N (Eq. 6)")
    ax.set_title("c_N per N at equal N, H = 96", fontsize=9)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.17), ncol=2)
    colours = dict(zip(sorted({r["N"] for r in rows}, reverse=True), plt.cm.viridis(np.linspace(0, 0.85, len(rows)))))
    for N in sorted({t["N"] for t in transient}, reverse=True):
        pts = [t for t in transient if t["N"] == N]
        axr.errorbar([t["mu"] + 0.002 * (t["seed"] - 1.5) for t in pts], [t["ratio"] for t in pts],
                     yerr=[[t["ratio"] - t["ci"][0] for t in pts], [t["ci"][1] - t["ratio"] for t in pts]], fmt="o",
                     mfc="white", color=colours.get(N, "k"), capsize=2, alpha=0.8,
                     label=f"N = {N:g}, transient at its end (hollow; RBC law's interval)")
    for r in rows:
        pts = r.get("per_mu", [])
        if not pts:
            continue
        x = [m + 0.002 * (seed - 1.5) for m, _, _, _, _, seed in pts]
        y = [q for _, _, q, _, _, _ in pts]
        axr.errorbar(x, y, yerr=[[q - lo for _, _, q, lo, _, _ in pts], [hi - q for _, _, q, _, hi, _ in pts]], fmt="o",
                     color=colours[r["N"]], capsize=2, label=f"N = {r['N']:g}")
    grid = np.linspace(0.285, 0.365, 50)
    for N in sorted({r["N"] for r in rows if r.get("per_mu")} | {t["N"] for t in transient}, reverse=True):
        axr.plot(grid, PAPER_CN[0] * N ** SBC_EXPONENT / (grid - PAPER_EQ5[0]), "--", color=colours.get(N, "k"), lw=1,
                 label=f"paper's Eq. 6 at N = {N:g}")
    axr.axhline(0, color="0.5", lw=0.8)
    axr.set_xlabel("mu = tau / N (SBC)")
    axr.set_ylabel("I_SBC / I_RBC(mu, N) - 1")
    axr.set_title("SBC against the same-N RBC law, run by run (95%)", fontsize=9)
    axr.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    fig.savefig(f"{FIGURES}/c_N_per_N.png", dpi=120)
    plt.close(fig)


# ---------------------------------------------------------------- part 3: Fig. 4 at H = 96
def wilson(k, n):
    """95% Wilson score interval of a binomial fraction k / n."""
    if n == 0:
        return float("nan"), float("nan")
    p = k / n
    z2 = Z95 ** 2
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = Z95 * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n)
    return centre - half, centre + half


def stop_fractions(runs):
    by_mu = {}
    for r in runs:
        if finished(r):
            by_mu.setdefault(r["mu"], []).append(r)
    rows = []
    for mu in sorted(by_mu):
        g = by_mu[mu]
        k = sum(r["state"] == "stopped" for r in g)
        flowing = [r for r in g if r["state"] != "stopped"]
        rows.append(dict(mu=mu, n=len(g), stopped=k, ci=wilson(k, len(g)),
                         min_strain=min((r["strain"] for r in flowing), default=None),
                         I=[r["I"] for r in flowing]))
    return rows


def figure_fig4(h96, h48):
    fig, ax = plt.subplots(figsize=(5.2, 3.8))
    for rows, label, colour, shift in ((h96, "H = 96, dense samples (campaign 3)", "C0", -0.0015),
                                       (h48, "H = 48, earlier preparation (data/sbc_yield)", "C3", 0.0015)):
        x = [r["mu"] + shift for r in rows]
        y = [r["stopped"] / r["n"] for r in rows]
        ax.errorbar(x, y, yerr=[[yy - r["ci"][0] for yy, r in zip(y, rows)], [r["ci"][1] - yy for yy, r in zip(y, rows)]],
                    fmt="o-", color=colour, capsize=3, label=label + f", {rows[0]['n'] if rows else 0} seeds per mu")
    ax.set_xlabel("mu = tau / N applied (SBC, N = 1e-3, from rest)")
    ax.set_ylabel("fraction of samples that stop")
    ax.set_ylim(-0.05, 1.3)
    ax.set_yticks([0, 0.2, 0.4, 0.6, 0.8, 1.0])
    ax.set_title("Fig. 4: sample-dependent yield (95% Wilson intervals)", fontsize=9)
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(f"{FIGURES}/fig4_fraction_stopped.png", dpi=120)
    plt.close(fig)


# ---------------------------------------------------------------- the report
def run_rows(plan, runs, keys):
    rows = ["| scene | " + " | ".join(keys) + " | state | strain | I | mu | porosity | CPU s |",
            "|---|" + "---|" * (len(keys) + 6)]
    for i, p in enumerate(plan):
        head = f"| scene{i} | " + " | ".join(f"{p[k]:g}" for k in keys) + " | "
        r = runs.get(i)
        if r is None:
            rows.append(head + "not run | | | | | |")
            continue
        if not finished(r):  # its result file as of its last checkpoint
            rows.append(head + f"running (checkpointed) | {r['strain']:.2f} | {r['I']:.4g} | | | {r['cpu']:.0f} |")
            continue
        rows.append(head + f"{r['state']} | {r['strain']:.2f} | {r['I']:.4g} | {r['mu']:.4f} ± {r['mu_err']:.4f} | "
                    f"{r['phi']:.4f} | {r['cpu']:.0f} |")
    return rows


def cpu_hours(runs, done=True):
    """CPU hours in the finished runs (done) or, from their partial result files, the others."""
    return sum(r["cpu"] for r in runs.values() if finished(r) == done and np.isfinite(r["cpu"])) / 3600


def part1_text(p1, diffs):
    p, h = p1["params"], p1["half"]
    q = p1["key"]  # mu (Eq. 5) or phi (Eq. 8)
    out = [f"{len(p1['steady'])} steady runs of {p1['planned']} planned ({p1['finished']} finished), "
           f"{len(p1['groups'])} (N, I) groups of {seeds_per_group(p1)}; replicate scatter beyond the runs' own errors: "
           f"{p1['scatter']:.4f} in {q} ({p1['scatter_dof']} degrees of freedom).", "",
           f"Joint fit {q} = {q}_qs + delta_N + a I^b over all {len(p1['steady'])} runs (delta = 0 at N = "
           f"{REFERENCE_N:g}; chi2/dof = {p1['chi2'] / p1['dof']:.2f}, {p1['dof']} dof): {q}_qs = {p[0]:.4f} ± {h[0]:.4f}, "
           f"a = {p[1]:.3f} ± {h[1]:.3f}, b = {p[2]:.3f} ± {h[2]:.3f} (a and b are correlated and the I range "
           f"{min(p1['Is']):g} .. {max(p1['Is']):g} is narrow: the law is not meant beyond it).", "",
           f"| N | delta_N ({q} offset from N = 1e-3) | 95% interval | verdict |", "|---|---|---|---|"]
    for N in p1["Ns"][1:]:
        k = p1["level"][N]
        d, e = p[2 + k], h[2 + k]
        verdict = "differs from 0" if abs(d) > e else "consistent with 0"
        out.append(f"| {N:g} | {d:+.5f} | [{d - e:+.5f}, {d + e:+.5f}] | {verdict} |")
    if len(p1["Ns"]) > 2:
        second = p1["Ns"][1]
        k2 = 2 + p1["level"][second]
        for N in p1["Ns"][2:]:
            k = 2 + p1["level"][N]
            d = p[k] - p[k2]
            e = Z95 * math.sqrt(p1["cov"][k, k] + p1["cov"][k2, k2] - 2 * p1["cov"][k, k2])
            verdict = "differs from 0" if abs(d) > e else "consistent with 0"
            out.append(f"| {N:g} against {second:g} | {d:+.5f} | [{d - e:+.5f}, {d + e:+.5f}] | {verdict} |")
    out += ["", "Model-free, the same: group means at matched I (inverse-variance weighted; runs in each group beside):",
            "", f"| I | N | {q}(N) - {q}(1e-3) | 95% interval | runs (N, 1e-3) |", "|---|---|---|---|---|"]
    for I_nominal, N, d, e, n, n_ref in diffs:
        out.append(f"| {I_nominal:g} | {N:g} | {d:+.5f} | [{d - e:+.5f}, {d + e:+.5f}] | {n}, {n_ref} |")
    return out


def rbc_inertial_at(p1, refits):
    """I of the same-N RBC law at a stress ratio, best and 95% over the refits: f(mu, N)."""
    def at(mu, N):
        draws = [eq5_inverse(mu, same_n_law(q, p1, N)) for q in refits]
        law = same_n_law(p1["params"], p1, N)
        return eq5_inverse(mu, law), np.nanpercentile(draws, [2.5, 97.5]), law[0]
    return at


def start_caveat(sbc, plan4c, runs4c):
    """What part 4c says of the SBC runs behind c_N: how much of a start is left after 144 strains."""
    spread = start_dependence(plan4c, runs4c, 96)
    if spread is None:
        return []
    span, mean, n, strain = spread
    strains = [r["strain"] for r in sbc]
    return ["", f"How far these SBC runs have forgotten their start: part 4c ran one of these scenes (H = 96, mu = "
            f"0.32, N = 1e-3, at L = 96) from {n} starts; after {strain:.0f} strains their I still spans "
            f"{100 * span:.0f}% of its mean ({mean:.4f}; part 4c below). The steady SBC runs "
            f"above started at the same-N RBC runs' I and stopped when the test said steady, after "
            f"{min(strains):.0f}-{max(strains):.0f} strains: a ratio I_SBC / I_RBC - 1 within about +-{50 * span:.0f}% "
            "may be their start's, not Eq. 6's, and the signs above are decided only against the stated errors, not "
            "against this."]


def c_n_text(cn_rows, transient_rows, caveat=()):
    """The c_N section: per-N fits, the model-free ratios, the transient runs."""
    out = ["", "### c_N per N against the same-N RBC law (figure docs/figures/campaign3/c_N_per_N.png)", "",
           f"Eq. 6 as gouge fits it, I = I0(mu) (1 + c_N N^{SBC_EXPONENT} / (mu - mu_qs(N))), I0 the inverse of "
            "the same-N law above, over the steady SBC runs at mu = 0.29 .. 0.36 (I within the RBC runs' range). "
            "Interval: 95% of 1000 draws, each refitting the RBC law to the RBC runs' mu drawn from their errors and "
            "drawing each SBC I from its error (scaled by sqrt(chi2/dof) where that exceeds 1); beside it the interval "
            "with the RBC law held fixed.", "",
            "| N | SBC runs (source) | c_N | 95% interval | RBC law fixed | chi2/dof | sign |", "|---|---|---|---|---|---|---|"]
    for row in cn_rows:
        if "c" not in row:
            out.append(f"| {row['N']:g} | {row['points']} | not fitted (fewer than 2 steady SBC runs) | | | | |")
            continue
        out.append(f"| {row['N']:g} | {row['used']} ({', '.join(row['sources'])}) | {row['c']:+.3f} | "
                   f"[{row['ci'][0]:+.3f}, {row['ci'][1]:+.3f}] | [{row['ci_fixed'][0]:+.3f}, {row['ci_fixed'][1]:+.3f}] "
                   f"| {row['chi2']:.2f} | {sign_text(row)} |")
    out += ["", "Model-free, point by point: I_SBC / I_RBC(mu, N) - 1, the SBC run's I over the same-N RBC law's I at "
            "its stress ratio (> 0: SBC flows faster than RBC at equal mu and N), with the same draws' 95% interval:",
            "", "| N | mu | seed | I (SBC) | I_SBC / I_RBC - 1 | 95% interval |", "|---|---|---|---|---|---|"]
    for row in cn_rows:
        for m, i, r, lo, hi, seed in row.get("per_mu", []):
            out.append(f"| {row['N']:g} | {m:.2f} | {seed} | {i:.4g} | {r:+.3f} | [{lo:+.3f}, {hi:+.3f}] |")
    out += transient_sbc_text(transient_rows)
    out += ["", f"Paper: c_N = {PAPER_CN[0]} ± {PAPER_CN[1]}, one value for every N. The earlier SBC runs at "
            "H = 96 (data/sbc_H96, one seed each, the earlier preparation) are not used: 19 of their 20 are "
            "transient by the steady-state test."]
    return out + list(caveat)


def fig4_text(h96, h48, runs3, plan3b, runs3b):
    """Part 3 and 3b: the fraction stopped at H = 96 and the runs started flowing."""
    out = ["", "### Fig. 4 at H = 96 from dense samples (part 3; figure docs/figures/campaign3/fig4_fraction_stopped.png)",
            "", "SBC from rest, N = 1e-3; a run stops when I stays below 1e-5 for the stop window, else it runs "
            "until steady or its strain cap (36 strains, raised to 144 for the runs still flowing there; the "
            "strains each reached are below the table). Fraction stopped with its 95% Wilson interval:", "",
            "| mu | H = 96 dense: stopped / samples | 95% interval | I of the flowing runs | "
            "H = 48, earlier preparation: stopped / samples |", "|---|---|---|---|---|"]
    h48_by_mu = {r["mu"]: r for r in h48}
    for r in h96:
        other = h48_by_mu.get(r["mu"])
        flowing = ", ".join(f"{i:.3g}" for i in r["I"]) or "-"
        out.append(f"| {r['mu']:.2f} | {r['stopped']} / {r['n']} | [{r['ci'][0]:.2f}, {r['ci'][1]:.2f}] | {flowing} | "
                   + (f"{other['stopped']} / {other['n']} |" if other else "not run |"))
    flowing = [r for r in runs3.values() if finished(r) and r["state"] != "stopped"]
    if flowing:
        reasons = sorted({r["result"].summary.get("state_reason", "").split(" (")[0] for r in flowing
                          if r["state"] == "transient"})
        lo, hi = min(r["strain"] for r in flowing), max(r["strain"] for r in flowing)
        span = f"{lo:.1f} strains each" if f"{lo:.1f}" == f"{hi:.1f}" else f"{lo:.1f} to {hi:.1f} strains"
        out += ["", f"The {len(flowing)} runs that did not stop ran {span}; {sum(r['state'] == 'transient' for r in flowing)} "
                "of them are transient by the steady-state test (" + "; ".join(reasons) + ")."]
    out += ["", f"Part 3b, the same scenes started flowing (I = 1e-2) for seeds 1 and 2: "
            f"{sum(finished(r) for r in runs3b.values())} of {len(plan3b)} runs finished. Does the answer depend on the "
            "start?", "", "| mu | seed | from rest: state (I) | from I = 1e-2: state (I) |", "|---|---|---|---|"]
    rest = {(r["mu"], r["seed"]): r for r in runs3.values() if finished(r)}
    for r in sorted((r for r in runs3b.values()), key=lambda q: (q["mu"], q["seed"])):
        a = rest.get((r["mu"], r["seed"]))
        left = f"{a['state']} ({a['I']:.3g})" if a else "not run"
        right = f"{r['state']} ({r['I']:.3g})" if finished(r) else f"running (strain {r['strain']:.2f})"
        out.append(f"| {r['mu']:.2f} | {r['seed']} | {left} | {right} |")
    return out


def main():
    os.makedirs(FIGURES, exist_ok=True)
    plan1, runs1 = load_part(PART1)
    plan1b, runs1b = load_part(PART1B)
    # Part 1b's runs are more seeds of part 1's scenes: one joint fit over both.
    runs1_all = {**{("1", k): r for k, r in runs1.items()}, **{("1b", k): r for k, r in runs1b.items()}}
    plan2, runs2 = load_part(PART2)
    plan2b, runs2b = load_part(PART2B)
    plan2r, runs2r = load_part(PART2_REST)
    plan3, runs3 = load_part(PART3)
    plan3b, runs3b = load_part(PART3B)
    plan4, runs4 = load_part(PART4, "data/campaign3/tails_flowing.toml")
    plan4c, runs4c = load_part(PART4C)
    plan2c, runs2c = load_part(PART2C)
    plan2c_low, runs2c_low = load_part(PART2C_LOW)
    # One part 2c in the text: the second sweep's scenes numbered after the first's.
    plan2c_all = plan2c + plan2c_low
    runs2c_all = {**runs2c, **{len(plan2c) + k: r for k, r in runs2c_low.items()}}
    plan5a, runs5a = load_part(PART5A)
    plan5b, runs5b = load_part(PART5B)
    p1 = part1(runs1_all, plan1 + plan1b)
    diffs = matched_differences(p1)
    figure_law(p1, PAPER_EQ5, "Eq. 5", "mu (RBC, measured)", "eq5_equal_N.png")
    p8 = part1(runs1_all, plan1 + plan1b, "phi")
    figure_law(p8, PAPER_EQ8, "Eq. 8", "porosity (RBC, measured)", "eq8_equal_N.png")
    sbc = sbc_points()
    refits = rbc_refits(p1)
    cn_rows = c_n_per_N(p1, sbc, refits)
    transient_rows = transient_sbc_rows(p1, refits)
    figure_c_n(cn_rows, transient_rows)
    h96 = stop_fractions([r for r in runs3.values()])
    h48 = stop_fractions(load("data/sbc_yield/runs/scene*.h5"))
    figure_fig4(h96, h48)

    out = ["<!-- campaign3:begin (generated by scripts/campaign3_report.py; do not edit) -->",
           "## Campaign 3: Eq. 5 at equal N, c_N per N, Fig. 4 at H = 96 (data/campaign3)", "",
           "H = 96, L = 48, N = 1e-3 unless stated, calibrated walls, the dense preparation, every run on until "
           "steady by the steady-state test up to its sweep's strain cap (36 strains by default; part 4, part 2b, "
           "part 3 and 3b and part 5a's I = 0.1 up to 144, part 5's slow runs as their sweep files say). Every run and "
           "its state: "
           "data/campaign3/report.md.",
           "", "### Eq. 5 at equal N (part 1; figure docs/figures/campaign3/eq5_equal_N.png)", ""]
    out += part1_text(p1, diffs)
    out += ["", "### Eq. 8 at equal N (part 1; figure docs/figures/campaign3/eq8_equal_N.png)", "",
            "The porosity of the same runs (the layer's, walls excluded), fitted the same way:", ""]
    out += part1_text(p8, matched_differences(p8))
    out += c_n_text(cn_rows, transient_rows, start_caveat(sbc, plan4c, runs4c))
    out += [""] + part2c_text(plan2c_all, runs2c_all, list(runs2.values()) + list(runs2b.values()), rbc_inertial_at(p1, refits),
                              (PAPER_CN[0], SBC_EXPONENT), f"{FIGURES}/sbc_bracket.png")
    out += fig4_text(h96, h48, runs3, plan3b, runs3b)
    out += [""] + part4_text(plan4, runs4)
    fits5a = law_fits(runs5a.values())  # Eq. 5 and 8 over part 5a, for parts 4c and 5
    out += [""] + part4c_text(plan4c, runs4c, PART4C, runs5a, fits5a, f"{FIGURES}/tails_start")
    out += [""] + part5_text(plan5a, runs5a, plan5b, runs5b, f"{FIGURES}/rbc_law.png", fits5a)
    out += ["", "### Cost and what still runs", "",
            "| part | runs finished / planned | CPU hours, finished runs | CPU hours so far, unfinished runs |",
            "|---|---|---|---|"]
    for name, plan, runs in (("1. RBC at equal N", plan1, runs1), ("1b. more seeds at N = 1e-5, I = 0.04 and 0.02", plan1b, runs1b),
                             ("2. SBC at small N", plan2, runs2),
                             ("2, from rest", plan2r, runs2r), ("2b. SBC at the larger N", plan2b, runs2b),
                             ("2c. SBC from below and above the RBC runs' I", plan2c_all, runs2c_all),
                             ("3. Fig. 4 at H = 96", plan3, runs3), ("3b. Fig. 4 from a flowing start", plan3b, runs3b),
                             ("4. tails at H = 192 and 96, started flowing", plan4, runs4),
                             ("4c. the slow speed-up from three starts", plan4c, runs4c),
                             ("5a. the RBC law, N = 1e-3", plan5a, runs5a), ("5b. the RBC law at L = 96", plan5b, runs5b)):
        out.append(f"| {name} | {sum(finished(r) for r in runs.values())} / {len(plan)} | {cpu_hours(runs):.2f} | "
                   f"{cpu_hours(runs, done=False):.2f} |")
    out += ["", "<!-- campaign3:end -->", ""]
    replace_section("docs/validation.md", "campaign3", "\n".join(out), anchor="## Cross-validation")

    write_run_report([
        ("Part 1, RBC at equal N", plan1, runs1, ["loading.normal_stress", "loading.inertial_number", "run.seed"]),
        ("Part 1b, more seeds at N = 1e-5, I = 0.04 and 0.02", plan1b, runs1b,
         ["loading.normal_stress", "loading.inertial_number", "run.seed"]),
        ("Part 2, SBC at small N", plan2, runs2, ["loading.normal_stress", "loading.stress_ratio", "run.seed"]),
        ("Part 2, from rest", plan2r, runs2r, ["loading.normal_stress", "loading.stress_ratio", "run.seed"]),
        ("Part 2b, SBC at the larger N", plan2b, runs2b, ["loading.normal_stress", "loading.stress_ratio", "run.seed"]),
        ("Part 2c, SBC from below and above the RBC runs' I", plan2c, runs2c,
         ["loading.normal_stress", "loading.stress_ratio", "run.initial_inertial_number"]),
        ("Part 2c at mu = 0.29 (sbc_bracket_low_mu)", plan2c_low, runs2c_low,
         ["loading.normal_stress", "loading.stress_ratio", "run.initial_inertial_number"]),
        ("Part 3, Fig. 4 at H = 96 from rest", plan3, runs3, ["loading.stress_ratio", "run.seed"]),
        ("Part 3b, Fig. 4 from I = 1e-2", plan3b, runs3b, ["loading.stress_ratio", "run.seed"]),
        ("Part 4, tails, started flowing", plan4, runs4, ["layer.thickness", "loading.stress_ratio", "run.seed"]),
        ("Part 4c, the slow speed-up from three starts", plan4c, runs4c, ["run.initial_inertial_number"]),
        ("Part 5a, the RBC law at N = 1e-3", plan5a, runs5a, ["loading.inertial_number", "run.seed"]),
        ("Part 5b, the RBC law at L = 96", plan5b, runs5b, ["loading.inertial_number", "run.seed"])])


def window_means(path, windows):
    """I from the top wall's velocity (as strain_windows) and the porosity, each averaged over
    every strain window [lo, hi) of `windows`, from one read of the run's series."""
    with h5py.File(path, "r") as f:
        s = f["series"]
        strain, V, H, phi = s["strain"][:], s["top_velocity_x"][:], s["thickness"][:], s["porosity"][:]
        N = f["summary"].attrs["normal_stress"]
    inertial = V / H / np.sqrt(N / (4 / np.pi))
    means = []
    for lo, hi in windows:
        inside = (strain >= lo) & (strain < hi)
        means.append((float(np.mean(inertial[inside])), float(np.mean(phi[inside]))))
    return means


def at_cap(plan, i, r):
    """A finished run that ran to its scene's strain cap (run.max_strain)."""
    return r["strain"] >= float(plan[i].get("run.max_strain", 36)) - 0.5


def part4_drift_text(plan, done):
    """The H = 192 runs that ran to their cap: I and porosity from strains 12-24 to the last 12."""
    thick = [(i, r) for i, r in sorted(done.items()) if plan[i]["layer.thickness"] == 192 and at_cap(plan, i, r)]
    if not thick:
        return []
    parts, flat, faster = [], [], 0
    for i, r in thick:
        end = r["strain"]
        (I1, phi1), (I2, phi2) = window_means(r["path"], [(12, 24), (end - 12, end)])
        mu = plan[i]["loading.stress_ratio"]
        parts.append(f"mu = {mu:g} ({r['state']}, strain {end:.0f}): I {I1:.4g} -> {I2:.4g} ({100 * (I2 / I1 - 1):+.1f}%), "
                     f"porosity {phi1:.4f} -> {phi2:.4f}")
        faster += I2 > I1
        if abs(phi2 - phi1) < 1e-3:
            flat.append(f"{mu:g}")
    return ["", f"At H = 192 (L = 96, 19154 grains), {len(thick)} runs went to their strain cap (run.max_strain); "
            "I from the top wall's velocity and the porosity, strains 12-24 -> the last 12: " + "; ".join(parts) + ". "
            f"{faster} of {len(thick)} speed up meanwhile; "
            + (f"at mu = {', '.join(flat)} the porosity changes by less than 0.001, so there the acceleration is not "
               "a compaction. " if flat else "") + "Part 4c (below) follows the same drift at H = 96 from three starts."]


def part4_speedup_text(plan, done):
    """Where the capped transient runs speed up: the middle half's shear rate against V."""
    capped = [(i, r) for i, r in sorted(done.items()) if r["state"] == "transient" and at_cap(plan, i, r)]
    if not capped:
        return []
    parts = []
    for i, r in capped:
        end = r["strain"]
        (rate, rate_err), (V, V_err) = middle_rate_change(r["path"], (12, 24), (end - 12, end))
        parts.append(f"H = {plan[i]['layer.thickness']:g}, mu = {plan[i]['loading.stress_ratio']:g} (to strain "
                     f"{end:.0f}): middle {rate:+.1f} +- {rate_err:.1f}%, V {V:+.1f} +- {V_err:.1f}%")
    return ["", "Where the speed-up lies: the shear rate of the middle half of the layer (|y - H/2| < H/4, a line "
            "fitted to the mean velocity profile of the snapshots) against the top wall's velocity V, each changing "
            "from strains 12-24 to the last 12 (errors: the scatter of 4 blocks of 3 strains in each window, a rough "
            "guide): " + "; ".join(parts) + ". Where the middle's rate changes less than V, the rest of the speed-up "
            "is in the quarters next to the walls."]


def part4_alpha_text(H, at_H, fit, plan):
    mus = ", ".join(f"{plan[i]['loading.stress_ratio']:g}" for i in at_H)
    lo, hi = fit["tail_friction_excess_range"]
    return ["", f"H = {H}: the {fit['tails']} boundary tails (both walls, each fitted with its bulk level) of the "
            f"{len(at_H)} steady runs at mu = {mus} give alpha = {fit['tail_exponent']:.2f} +- "
            f"{fit['tail_exponent_err']:.2f} (one standard error; `gouge fit`: {fit['tail_exponent_verdict']}) over "
            f"mu - mu_qs = {lo:.3f}..{hi:.3f} (mu_qs = 0.258, Eq. 5's value, no RBC run in the set), against the "
            f"paper's 0.4-0.5; at alpha = 1/2 the amplitude is A = {fit['tail_amplitude_kk']:.2f} +- "
            f"{fit['tail_amplitude_kk_err']:.2f}. " + ("The range asked for, 0.02..0.1, is not spanned yet: the runs "
                                                     "at larger mu are not steady." if hi < 0.1 else "")]


def figure_tails(fits, transient_fits, combined_fits):
    """Decay length against mu - mu_qs, per thickness: each steady run's two tails (resolved
    filled, unresolved hollow), the fitted xi = A (mu - mu_qs)^-alpha and, dotted, alpha = 1/2
    (Kamrin-Koval's, within the paper's 0.4-0.5) with its amplitude fitted to the same tails;
    the tails of the runs transient at their strain cap as hollow squares, and, dashed, the fit
    over steady and transient runs together (a second estimate, never mixed into the first)."""
    fig, ax = plt.subplots(figsize=(9.6, 4.6))
    grid = np.geomspace(0.015, 0.12, 50)

    def bars(xi, err):  # on a log axis: a lower bar below zero drawn down to the axis' floor
        xi, err = np.asarray(xi), np.asarray(err)
        return [np.minimum(err, xi - 1.5), err]

    for (H, fit), colour in zip(sorted(fits.items()), ("C0", "C3")):
        x = np.array(fit["tail_friction"]) - 0.258
        xi, err, ok = np.array(fit["tail_length"]), np.array(fit["tail_length_err"]), np.array(fit["tail_resolved"])
        jitter = np.where(np.arange(len(x)) % 2 == 0, 0.985, 1.015)  # bottom / top wall side by side
        for mask, face, what in ((ok, colour, "resolved"), (~ok, "white", "not resolved")):
            if mask.any():
                ax.errorbar(x[mask] * jitter[mask], xi[mask], yerr=bars(xi[mask], err[mask]), fmt="o", color=colour,
                            mfc=face,
                            capsize=2, label=f"H = {H}, {what} ({mask.sum()})")
        ax.plot(grid, fit["tail_amplitude"] * grid ** -fit["tail_exponent"], "-", color=colour, lw=1,
                label=f"H = {H} fit: alpha = {fit['tail_exponent']:.2f} ± {fit['tail_exponent_err']:.2f}")
        ax.plot(grid, fit["tail_amplitude_kk"] * grid ** -0.5, ":", color=colour, lw=1,
                label=f"H = {H}, alpha = 1/2: A = {fit['tail_amplitude_kk']:.2f}")
        if H in transient_fits:
            t = transient_fits[H]
            tx = np.array(t["tail_friction"]) - 0.258
            tj = np.where(np.arange(len(tx)) % 2 == 0, 0.985, 1.015)
            ax.errorbar(tx * tj, t["tail_length"], yerr=bars(t["tail_length"], t["tail_length_err"]), fmt="s",
                        color=colour, mfc="white",
                        capsize=2, alpha=0.7, label=f"H = {H}, runs transient at their cap ({len(tx)} tails)")
            c = combined_fits[H]
            ax.plot(grid, c["tail_amplitude"] * grid ** -c["tail_exponent"], "--", color=colour, lw=1,
                    label=f"H = {H}, steady and transient: alpha = {c['tail_exponent']:.2f} ± "
                          f"{c['tail_exponent_err']:.2f}")
    ax.axvspan(0.02, 0.1, color="0.93", zorder=0, label="mu - mu_qs asked for, 0.02..0.1")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("mu - mu_qs (mu_qs = 0.258)")
    ax.set_ylabel("tail decay length xi (d)")
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
        axis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_yticks([2, 3, 5, 10, 20, 40])
    ax.set_xticks([0.02, 0.03, 0.05, 0.1])
    ax.set_title("Boundary tails of the SBC runs of part 4 (1 sigma)", fontsize=9)
    ax.set_ylim(1.5, 45)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    fig.savefig(f"{FIGURES}/tails_alpha.png", dpi=120)
    plt.close(fig)


def part4_text(plan, runs):
    """Part 4's state: runs finished and steady, the drift of the capped runs, alpha per thickness."""
    done = {i: r for i, r in runs.items() if finished(r)}
    steady = [i for i, r in done.items() if r["state"] == "steady"]
    out = ["### Part 4, tails (data/campaign3/tails; figure docs/figures/campaign3/tails_alpha.png)", "",
           f"{len(done)} of {len(plan)} runs finished, {len(steady)} steady by the steady-state test (each transient "
           "run's reason and its I over windows of 12 strains: data/campaign3/report.md)."]
    if steady:
        out += ["", "Steady: " + "; ".join(f"H = {plan[i]['layer.thickness']:g}, mu = {plan[i]['loading.stress_ratio']:g} "
                                           f"(at strain {done[i]['strain']:.1f})" for i in sorted(steady)) + "."]
    out += part4_drift_text(plan, done) + part4_speedup_text(plan, done)
    fits, transient_fits, combined_fits = {}, {}, {}
    for H in (192, 96):
        at_H = [i for i in sorted(steady) if plan[i]["layer.thickness"] == H]
        if len(at_H) < 2:
            out += ["", f"H = {H}: {len(at_H)} steady run(s): no tail scaling fitted (it needs two values of mu)."]
            continue
        fits[H] = tail_scaling([done[i]["path"] for i in at_H])
        out += part4_alpha_text(H, at_H, fits[H], plan)
        capped = [i for i, r in sorted(done.items())
                  if plan[i]["layer.thickness"] == H and r["state"] == "transient" and at_cap(plan, i, r)]
        if capped:
            transient_fits[H] = tail_scaling([done[i]["path"] for i in capped], transient=True)
            combined_fits[H] = c = tail_scaling([done[i]["path"] for i in at_H + capped], transient=True)
            lo, hi = c["tail_friction_excess_range"]
            mus = ", ".join(f"{plan[i]['loading.stress_ratio']:g} (strain {done[i]['strain']:.0f})" for i in capped)
            out += ["", f"H = {H}, a second estimate that also takes the {len(capped)} runs transient at their strain "
                    f"cap (mu = {mus}; not steady by the test, their profiles from the part of each run after its "
                    f"start-up cut): {c['tails']} tails give alpha = {c['tail_exponent']:.2f} +- "
                    f"{c['tail_exponent_err']:.2f} (`gouge fit --include-transient`: {c['tail_exponent_verdict']}) "
                    f"over mu - mu_qs = {lo:.3f}..{hi:.3f}; A at alpha = 1/2: {c['tail_amplitude_kk']:.2f} +- "
                    f"{c['tail_amplitude_kk_err']:.2f}. Not a steady-state result: these runs still speed up."]
    if fits:
        figure_tails(fits, transient_fits, combined_fits)
    if len([i for i in steady if plan[i]["layer.thickness"] == 192]) < 6:
        out += ["", "Fewer than the 6 steady values of mu at H = 192 the issue asks for: alpha above is from what "
                "is steady so far."]
    return out


def middle_rate_change(path, first, last, blocks=4):
    """Percent changes (with errors) of the middle half's shear rate and of the top wall's
    velocity between two strain windows; each window's value the mean of `blocks` consecutive
    blocks, its error their standard error."""
    with h5py.File(path, "r") as f:
        snap, s = f["snapshots"], f["series"]
        t, v, y = snap["time"][:], snap["velocity_x"][:], snap["y"][:]
        time, strain, top = s["time"][:], s["strain"][:], s["top_velocity_x"][:]
        H = float(np.mean(s["thickness"][:]))
    at = np.interp(t, time, strain)
    middle = np.abs(y - H / 2) < H / 4

    def window(lo, hi):
        rates, speeds = [], []
        edges = np.linspace(lo, hi, blocks + 1)
        for a, b in zip(edges[:-1], edges[1:]):
            inside = (at >= a) & (at < b)
            rates.append(np.polyfit(y[middle], v[inside].mean(axis=0)[middle], 1)[0])
            speeds.append(float(np.mean(top[(strain >= a) & (strain < b)])))
        return [(float(np.mean(x)), float(np.std(x, ddof=1) / np.sqrt(blocks))) for x in (rates, speeds)]

    changes = []
    for (a, ea), (b, eb) in zip(window(*first), window(*last)):
        changes.append((100 * (b / a - 1), 100 * (b / a) * math.hypot(ea / a, eb / b)))
    return changes


def tail_scaling(paths, transient=False):
    """`gouge fit` over result files: its [fit] table (the tail scaling among it); with
    `transient`, runs that ended transient are taken too (--include-transient)."""
    # Exit 1 says no law of Eq. 5 / 8 could be fitted (too few runs for them): the file is
    # still written, with the tails, which are what is read here.
    fit = run_gouge_fit(paths, ["--include-transient"] if transient else [])["fit"]
    if fit.get("tail_scaling_status") != "converged":
        raise SystemExit(f"gouge fit over {paths}: tail scaling {fit.get('tail_scaling_status')}")
    return fit


def strain_windows(runs, width=12.0):
    """The inertial number from the top wall's velocity, I = V / (H sqrt(N / rho)), averaged over
    consecutive windows of `width` strains of each finished run's series: a slow drift shows as
    a trend across the windows (rho = 4/pi, the grain density of Sect. 3)."""
    rows = []
    for i, r in sorted(runs.items()):
        if not finished(r):
            continue
        windows = [(lo, lo + width) for lo in np.arange(0.0, r["strain"] - 0.5 * width, width)]
        cells = [f"{I:.5f} ({lo:.0f}-{hi:.0f})" for (I, _), (lo, hi) in zip(window_means(r["path"], windows), windows)]
        rows.append(f"- scene{i} ({r['state']}): " + ", ".join(cells))
    return rows


def write_run_report(parts):
    """data/campaign3/report.md: every planned run of every part, its state and headline numbers."""
    report = ["# Campaign 3, every run (generated by scripts/campaign3_report.py)", ""]
    for title, plan, runs, keys in parts:
        report += [f"## {title}", ""] + run_rows(plan, runs, keys) + [""]
        why = [f"- scene{i}: {r['result'].summary.get('state_reason', '')}" for i, r in sorted(runs.items())
               if finished(r) and r["state"] == "transient"]
        if why:
            report += ["Transient runs, the steady-state test's reason (dem/run_summary.hpp):", ""] + why + [""]
        if title.startswith("Part 4") and any(finished(r) for r in runs.values()):
            report += ["I from the top wall's velocity over windows of 12 strains (the strains in brackets), "
                       "each finished run:", ""] + strain_windows(runs) + [""]
    with open("data/campaign3/report.md", "w") as f:
        f.write("\n".join(report))


if __name__ == "__main__":
    main()
