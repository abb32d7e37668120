#!/usr/bin/python3
"""The reference statistics section of docs/validation.md, from committed data only.

1. `gouge fit` over the rejudged reference campaigns (data/rbc_H96, data/sbc_H96) into
   data/reference_fit.toml: every parameter with its three intervals, chi2/dof, the paper's
   procedures (Eq. 8 over RBC and SBC; phi_c - phi_qs below I = 1e-3) and the verdicts.
2. The rejudging log (data/judge_log.txt, the output of `gouge judge` on every DEM result in
   data/) as counts per campaign and the list of the reference runs that changed state.
3. The prepared porosity of the samples in data/preparation (stderr of `gouge dem`).
4. The end-to-end example's runs and fit (data/example, data/lowI), the "example" section.

Usage: /usr/bin/python3 scripts/stats_report.py [GOUGE]   (GOUGE: build/coupling/gouge)
"""
import glob
import os
import re
import subprocess
import sys
import tomllib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from doc_section import replace_section  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REFERENCE = ["data/rbc_H96", "data/sbc_H96"]
FIT = "data/reference_fit.toml"
LAW_KEYS = [("mu_qs", "Eq. 5"), ("mu_a", "Eq. 5"), ("mu_b", "Eq. 5"), ("phi_qs", "Eq. 8"), ("phi_a", "Eq. 8"),
            ("phi_b", "Eq. 8")]


def run_fit(gouge):
    runs = sorted(glob.glob("data/rbc_H96/runs_*/*.h5", root_dir=ROOT) + glob.glob("data/sbc_H96/runs/*.h5", root_dir=ROOT))
    out = subprocess.run([os.path.abspath(gouge), "fit", *runs, "-o", FIT], capture_output=True, text=True, cwd=ROOT)
    if out.returncode not in (0, 1):
        raise SystemExit(f"gouge fit failed: {out.stderr}")
    with open(f"{ROOT}/{FIT}", "rb") as f:
        return tomllib.load(f), out.stdout.strip(), len(runs)


def interval(ci):
    return f"[{ci[0]:.4g}, {ci[1]:.4g}]" if ci else "—"


def law_table(fit):
    laws, paper, info = fit["laws"], fit["paper"], fit["fit"]
    rows = ["| parameter | gouge | 95% (scaled by misfit) | 95% (stated errors) | 95% (bootstrap over scenes) | "
            "paper | verdict (width / paper's) |", "|---|---|---|---|---|---|---|"]
    for key, eq in LAW_KEYS:
        p = paper[key]
        if key not in laws:
            rows.append(f"| {key} ({eq}) | not fitted | | | | {p['paper']:g} | {p['verdict']} |")
            continue
        rows.append(f"| {key} ({eq}) | {laws[key]:.4g} | {interval(laws.get(key + '_ci95'))} | "
                    f"{interval(laws.get(key + '_ci95_stated'))} | {interval(laws.get(key + '_ci95_bootstrap'))} | "
                    f"{p['paper']:g} {interval(p.get('paper_ci95'))} | {p['verdict']} ({p.get('width_ratio', 0):.1f}x) |")
    rows.append("")
    rows.append(f"Eq. 5: {info['points_friction']} RBC runs, chi2/dof {info['chi2_dof']:.2f} (intervals x"
                f"{info['misfit_scale_friction']:.2f}), {info['bootstrap_resamples_friction']} bootstrap refits "
                f"converged. Eq. 8 (the paper's procedure: RBC and SBC runs): {info['points_porosity']} runs "
                f"({info['runs_rbc']} RBC, {info['runs_sbc']} SBC), chi2/dof {info['chi2_dof_porosity']:.2f} "
                f"(x{info['misfit_scale_porosity']:.2f}), {info['bootstrap_resamples_porosity']} bootstrap refits. "
                f"Replicate groups: {info['replicate_groups']}. I from {info['inertial_number_range'][0]:.3g} to "
                f"{info['inertial_number_range'][1]:.3g}. c_N (Eq. 6): {info['c_N_status']} "
                f"({info['points_c_N']} SBC runs).")
    return rows


def band_and_tails(fit):
    info, paper = fit["fit"], fit["paper"]
    below = info["band_runs_below"]
    lines = [f"phi_c - phi_qs (the paper's procedure, runs with I < {info['band_inertial_limit']:g}): "
             + (f"{info['porosity_difference_below']:.4f} +- {info['porosity_difference_below_err']:.4f} over "
                f"{below} runs, I_c = {info['critical_inertial_number']:.3g}" if below else "no steady run below the limit")
             + f" (paper 0.0032 +- 0.0007: {paper['critical_porosity_excess']['verdict']}). Controls: the runs above "
             f"the limit {info['porosity_difference_above']:.4f} +- {info['porosity_difference_above_err']:.4f} "
             f"({info['band_runs_above']} runs); the runs without a banded frame "
             f"{info['porosity_difference_without_bands']:.4f} +- {info['porosity_difference_without_bands_err']:.4f} "
             f"({info['band_runs_without_bands']} runs).",
             ""]
    if info.get("tail_scaling_status") == "converged":
        lo, hi = info["tail_friction_excess_range"]
        lines.append(f"Tails (bulk and decay length fitted together, no cut): {info['tails']} tails "
                     f"({info['tails_resolved']} resolved) spanning mu - mu_qs = {lo:.3g} to {hi:.3g}; "
                     f"alpha = {info['tail_exponent']:.2f} +- {info['tail_exponent_err']:.2f}: "
                     f"{info['tail_exponent_verdict']} (the paper: 0.4-0.5).")
    else:
        lines.append(f"Tails: {info['tails']} fitted, scaling {info.get('tail_scaling_status')}.")
    return lines


def judge_tables():
    with open(f"{ROOT}/data/judge_log.txt") as f:
        log = [line.strip() for line in f if line.startswith("judge ")]
    pattern = re.compile(r"judge (\S+): (\w+)( \(unchanged\)| -> (\w+))?(: (.*))?$")
    by_campaign, changed = {}, []
    for line in log:
        m = pattern.match(line)
        if not m:
            continue
        path, old, new, reason = m.group(1), m.group(2), m.group(4) or m.group(2), m.group(6) or ""
        campaign = "/".join(path.split("/")[:2])
        c = by_campaign.setdefault(campaign, {"runs": 0, "changed": 0, "steady": 0})
        c["runs"] += 1
        c["changed"] += old != new
        c["steady"] += new == "steady"
        if old != new and any(path.startswith(r) for r in REFERENCE):
            changed.append((path, old, new, reason))
    rows = ["| campaign | results | changed state | steady now |", "|---|---|---|---|"]
    rows += [f"| {k} | {v['runs']} | {v['changed']} | {v['steady']} |" for k, v in sorted(by_campaign.items())]
    rows += ["", "Reference runs that changed state:", "", "| run | was | now | why |", "|---|---|---|---|"]
    rows += [f"| {p.removeprefix('data/')} | {o} | {n} | {r} |" for p, o, n, r in changed]
    return rows, sum(v["runs"] for v in by_campaign.values()), sum(v["changed"] for v in by_campaign.values())


def preparation_table():
    rows = ["| sample | grains | prepared porosity | - phi_qs (0.1865) | wall time of the command |", "|---|---|---|---|---|"]
    logs = sorted(glob.glob(f"{ROOT}/data/preparation/*.log"),
                  key=lambda p: [int(x) if x.isdigit() else x for x in re.split(r"(\d+)", p)])
    for path in logs:
        text = open(path).read()
        m = re.search(r"prepared sample: H = ([\d.]+), porosity ([\d.]+)", text) or \
            re.search(r"H = ([\d.]+), seed \d+\) ended at porosity ([\d.]+)", text)  # refused by the old band
        g = re.search(r"grains=(\d+)", open(path.replace(".log", ".out")).read()) if os.path.exists(
            path.replace(".log", ".out")) else None
        t = re.search(r"^([\d.]+) s$", text, re.M)  # /usr/bin/time: preparation + 0.01 strain of shear
        name = os.path.basename(path).removesuffix(".log")
        if not m:
            rows.append(f"| {name} | not run | | | |")
            continue
        phi = float(m.group(2))
        refused = "ended at porosity" in text
        rows.append(f"| {name} (H = {float(m.group(1)):.1f}){' (refused by the band of the time)' if refused else ''} | {g.group(1) if g else '?'} | {phi:.4f} | "
                    f"{phi - 0.1865:+.4f} | {t.group(1) + ' s' if t else '?'} |")
    return rows, len(logs)


def example_section():
    """The end-to-end example's six runs (scripts/example.sh) and its fit, from the committed files."""
    import h5py
    paths = sorted(glob.glob("data/lowI/rbc_I*.h5", root_dir=ROOT) + glob.glob("data/example/rbc_I*.h5", root_dir=ROOT),
                   key=lambda p: h5py.File(f"{ROOT}/{p}")["summary"].attrs["inertial_number"])
    rows = ["| run | state | I | mu | phi | banded frames | phi inside | phi outside | difference |",
            "|---|---|---|---|---|---|---|---|---|"]
    for p in paths:
        a = h5py.File(f"{ROOT}/{p}")["summary"].attrs
        text = lambda k: a[k].decode() if isinstance(a[k], bytes) else str(a[k])  # noqa: E731
        rows.append(f"| {p.removeprefix('data/')} | {text('state')} | {a['inertial_number']:.3g} | "
                    f"{a['friction']:.4f} +- {a['friction_err']:.4f} | {a['porosity']:.4f} +- {a['porosity_err']:.4f} | "
                    f"{100 * a['banded_fraction']:.0f}% of {int(a['band_frames'])} | {a['porosity_inside_band']:.4f} | "
                    f"{a['porosity_outside_band']:.4f} | {a['porosity_inside_band'] - a['porosity_outside_band']:.4f} |")
    with open(f"{ROOT}/data/example/fit.toml", "rb") as f:
        fit = tomllib.load(f)
    laws, info = fit["laws"], fit["fit"]
    out = ["<!-- example:begin (generated by scripts/stats_report.py from data/example, data/lowI; do not edit) -->",
           "## The end-to-end example (scripts/example.sh: data/example, data/lowI)",
           "",
           "RBC, L = 48, H = 24, N = 1e-4, walls of spacing 1.5, the dense preparation, 10 strains (6 at I < 1e-2) "
           "and on until steady. Banded frames and porosity inside / outside the fast zones over the kept "
           "snapshots (docs/physics.md):", ""] + rows + [""]
    out.append(f"`gouge fit` over these {info['runs']} runs (data/example/fit.toml): mu_qs = {laws['mu_qs']:.4f} "
               f"{interval(laws['mu_qs_ci95'])}, a = {laws['mu_a']:.3f} {interval(laws['mu_a_ci95'])}, b = "
               f"{laws['mu_b']:.3f} {interval(laws['mu_b_ci95'])} (chi2/dof {info['chi2_dof']:.2f}); phi_qs = "
               f"{laws['phi_qs']:.4f} {interval(laws['phi_qs_ci95'])} (chi2/dof {info['chi2_dof_porosity']:.2f}; the "
               f"rough walls loosen a 24 d layer). Against the paper: "
               + ", ".join(f"{k} {fit['paper'][k]['verdict']}" for k in ("mu_qs", "mu_a", "mu_b", "phi_qs")) + ". "
               f"phi_c - phi_qs: {info['band_runs_below']} runs below I = {info['band_inertial_limit']:g}; the "
               f"inside-outside difference is {info['porosity_difference_above']:.4f} +- "
               f"{info['porosity_difference_above_err']:.4f} over the {info['band_runs_above']} runs above it and "
               f"{info['porosity_difference_without_bands']:.4f} +- {info['porosity_difference_without_bands_err']:.4f} "
               f"over the {info['band_runs_without_bands']} runs without a banded frame: in a layer this thin the "
               "fast zones are looser with or without bands. Figures: docs/figures/.")
    out += ["<!-- example:end -->", ""]
    return "\n".join(out)


def main():
    gouge = sys.argv[1] if len(sys.argv) > 1 else f"{ROOT}/build/coupling/gouge"
    fit, summary, files = run_fit(gouge)
    judge_rows, judged, changed = judge_tables()
    prep_rows, samples = preparation_table()
    out = ["<!-- stats:begin (generated by scripts/stats_report.py from data/; do not edit) -->",
           "## Reference statistics after rejudging (data/judge_log.txt, data/reference_fit.toml)", "",
           f"`gouge judge` on every DEM result in data/ ({judged} results): {changed} changed state. A run is steady "
           "only when no headline quantity drifts (|z| <= 3, first against second half) and each holds >= 20 "
           "independent samples (docs/physics.md).", ""]
    out += judge_rows
    out += ["", f"`gouge fit` over the {files} result files of {' and '.join(REFERENCE)} after rejudging (only the "
            f"steady ones enter: {fit['fit']['runs']}):", "", "```", summary, "```", ""]
    out += law_table(fit)
    out += [""] + band_and_tails(fit)
    out += ["", "What this says: the runs the earlier fits stood on were mostly not steady by this test (too "
            "few independent samples, or porosity still relaxing); the few steady ones left do not decide the "
            "paper's laws, and the intervals say so. The runs that decide them are the campaign of "
            "`run.until_steady` runs on dense samples.", ""]
    out += [f"### Prepared samples (data/preparation, {samples} samples, `gouge dem` with the default preparation)",
            "", "Pre-shear at I = 1e-2 over 2 strains, then the slow pre-shear down to I = 1e-3 over 0.5 strain "
            "(layer.preshear_slow_*), static relaxation; porosity with min(6, H/4) d excluded at each wall, against "
            "phi_qs = 0.1865 (gouge's Eq. 8 fit of the H = 96 RBC runs before rejudging, data/rbc_H96/fit.toml). "
            "The band a sample must reach is one-sided (docs/physics.md): no looser than phi_qs + 0.006 (L >= 48, "
            "H >= 24), no denser than phi_qs - 0.01.", ""]
    out += prep_rows
    out += ["<!-- stats:end -->", ""]
    replace_section(f"{ROOT}/docs/validation.md", "stats", "\n".join(out), anchor="## Wall calibration (data/walls)")
    replace_section(f"{ROOT}/docs/validation.md", "example", example_section(), anchor="## Superseded campaigns")


if __name__ == "__main__":
    main()
