#!/usr/bin/python3
"""Cross-validation of the continuum models against the DEM: fit the nonlocal model on one part
of the steady reference runs (`gouge fit --model ngf`), predict the others (`gouge compare`),
for each model: local (Eq. 5/6), NGF with its defaults, NGF fitted, localizing (RBC only).

Splits (data/campaign3/rbc_equal_N: 24 steady RBC runs, H = 96, L = 48, N = 1e-6..1e-3,
I = 0.02, 0.04, 0.075, two seeds each; plus the other steady runs in data/):
  fit_N1e-3      fit on N = 1e-3, predict N = 1e-4, 1e-5, 1e-6
  leave_N_out    four folds: fit on three N, predict the fourth
  rbc_to_other   fit on all 24, predict the other steady runs in data/ (rbc_H96, sbc_H96, and
                 campaign 3's SBC runs)
Runs are placed by their scenes' nominal H and I (what `--model auto` sees). Metrics per predicted run: the profile RMS of v/V (compare's), the relative error of mu (RBC)
or I (SBC). Writes data/calibration/cross_validation.csv (one row per split, run and model),
data/model_accuracy.toml (per regime and model: median errors and their run counts, what
`--model auto` reads), data/calibration/ngf_fit.toml (the fit on all 24, the one the repository
ships) and the generated section "cross-validation" of docs/validation.md.

Usage: scripts/cross_validate.py [GOUGE]   (~1-2 min; /usr/bin/python3 with h5py)"""
import csv
import glob
import os
import statistics
import subprocess
import sys
import tempfile

import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from doc_section import replace_section  # noqa: E402

GOUGE = sys.argv[1] if len(sys.argv) > 1 else "build/coupling/gouge"
MODELS = ["local", "ngf_default", "ngf_fitted", "localizing"]


def summary(path):
    with h5py.File(path) as f:
        a = dict(f["summary"].attrs)
    return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in a.items()}


def steady_runs(pattern):
    runs = []
    for p in sorted(glob.glob(pattern)):
        s = summary(p)
        if s.get("state") == "steady":
            measured_I, measured_H = float(s["inertial_number"]), float(s["thickness"])
            runs.append({"path": p, "N": float(s["normal_stress"]), "I": nominal_inertial(p, measured_I),
                         "H": nominal_thickness(p), "I_measured": measured_I, "H_measured": measured_H})
    return runs


def scene_text(path):
    with h5py.File(path) as f:
        toml = f["scene"].attrs["toml"]
    return toml.decode() if isinstance(toml, bytes) else toml


def loading_mode(path):
    text = scene_text(path).replace("'", '"')
    return "stress" if 'mode = "stress"' in text else "rate"


def scene_value(path, table, key):
    section = ""
    for line in scene_text(path).splitlines():
        line = line.strip()
        if line.startswith("["):
            section = line.strip("[] ")
        elif section == table and line.split("=")[0].strip() == key:
            return float(line.split("=")[1])
    return None


def nominal_inertial(path, measured):
    """The I a continuum scene of this run states, as `--model auto` estimates it: RBC the
    scene's loading.inertial_number; SBC Eq. 5 inverted at its stress ratio (the reference law)."""
    if loading_mode(path) == "stress":
        mu = scene_value(path, "loading", "stress_ratio")
        return ((mu - 0.258) / 0.85) ** (1 / 0.81) if mu and mu > 0.258 else measured
    value = scene_value(path, "loading", "inertial_number")
    return value if value else measured


def nominal_thickness(path):
    """The scene's layer.thickness (what a continuum scene states), not the sheared layer's."""
    section = ""
    for line in scene_text(path).splitlines():
        line = line.strip()
        if line.startswith("["):
            section = line.strip("[] ")
        elif section == "layer" and line.startswith("thickness"):
            return float(line.split("=")[1])
    raise RuntimeError(path + ": no layer.thickness in its scene")


def fit(paths, out, bootstrap=100):
    r = subprocess.run([GOUGE, "fit", *paths, "--model", "ngf", "-o", out, "--bootstrap", str(bootstrap)],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("gouge fit failed: " + r.stderr + r.stdout)
    return r.stdout.strip().splitlines()[0]  # the parameters line (the next names the temporary file)


def compare(path, model, laws, tmp):
    out = os.path.join(tmp, "cmp.h5")
    cmd = [GOUGE, "compare", path, "-o", out, "--quiet"]
    if model == "local":
        cmd += ["--model", "local"]
    elif model == "localizing":
        cmd += ["--model", "localizing"]
    else:
        cmd += ["--model", "ngf"]
    if model == "ngf_fitted":
        cmd += ["--laws", laws]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        return None
    with h5py.File(out) as f:
        a = dict(f["comparison"].attrs)
    return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in a.items()}


def predict(split, runs, laws, tmp, rows):
    for run in runs:
        mode = loading_mode(run["path"])
        for model in MODELS:
            if model == "localizing" and mode == "stress":
                continue
            c = compare(run["path"], model, laws, tmp)
            row = {"split": split, "run": run["path"], "mode": mode, "N": run["N"], "I": run["I"], "H": run["H"],
                   "I_measured": run["I_measured"], "H_measured": run["H_measured"], "model": model}
            if c is None:
                row.update(profile_rms="failed", quantity_error="failed")
            else:
                if mode == "rate":
                    err = abs(c["friction_model"] - c["friction_reference"]) / c["friction_reference"]
                else:
                    err = abs(c["inertial_model"] - c["inertial_reference"]) / c["inertial_reference"]
                row.update(profile_rms=f"{c['profile_rms']:.5f}", quantity_error=f"{err:.5f}")
            rows.append(row)


def median(values):
    v = [float(x) for x in values if x != "failed"]
    return (statistics.median(v), len(v)) if v else (float("nan"), 0)


def main():
    os.chdir(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    base = steady_runs("data/campaign3/rbc_equal_N/*.h5")
    others = (steady_runs("data/rbc_H96/runs_*/*.h5") + steady_runs("data/sbc_H96/runs/*.h5")
              + steady_runs("data/campaign3/sbc_high_N/*.h5") + steady_runs("data/campaign3/sbc_small_N/*.h5"))
    rows, fits = [], []
    with tempfile.TemporaryDirectory() as tmp:
        laws = os.path.join(tmp, "fit.toml")
        train = [r for r in base if r["N"] == 1e-3]
        fits.append(("fit_N1e-3", len(train), fit([r["path"] for r in train], laws)))
        predict("fit_N1e-3", [r for r in base if r["N"] != 1e-3], laws, tmp, rows)
        for n in sorted({r["N"] for r in base}):
            train = [r for r in base if r["N"] != n]
            fits.append((f"leave_N_out N={n:g}", len(train), fit([r["path"] for r in train], laws)))
            predict("leave_N_out", [r for r in base if r["N"] == n], laws, tmp, rows)
        # The fit the repository ships (`--model auto`'s ngf_fitted, the demo's comparison): all 24.
        os.makedirs("data/calibration", exist_ok=True)
        shipped = "data/calibration/ngf_fit.toml"
        fits.append(("rbc_to_other", len(base), fit([r["path"] for r in base], shipped, bootstrap=400)))
        predict("rbc_to_other", others, shipped, tmp, rows)
    os.makedirs("data/calibration", exist_ok=True)
    with open("data/calibration/cross_validation.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["split", "run", "mode", "N", "I", "H", "I_measured", "H_measured", "model",
                                          "profile_rms", "quantity_error"])
        w.writeheader()
        w.writerows(rows)
    with open("data/calibration/fits.txt", "w") as f:
        for name, n, text in fits:
            f.write(f"{name} ({n} runs): {text}\n")
    write_accuracy(rows)
    write_doc(rows, fits)


def regime(row):
    if row["mode"] == "stress":
        return "sbc"
    return "rbc_slow" if float(row["I"]) < 0.03 else "rbc_fast"


def write_accuracy(rows):
    """Per regime and model, over every split's predictions (a run counts once per split)."""
    lines = ["# Cross-validated accuracy of the continuum models against the DEM (scripts/cross_validate.py;",
             "# data/calibration/cross_validation.csv): per regime and model, the median over predicted runs of",
             "# the relative error of mu (RBC) or I (SBC) and of the profile RMS(v/V), and how many predictions.",
             "# `--model auto` reads it, for scenes inside an entry's thickness and I range",
             "# (spanning the runs' nominal H and I, RBC loading.inertial_number, SBC Eq. 5 at the stress",
             "# ratio, and their measured ones, at which `gouge compare` drives the continuum; ngf_fitted: the parameters of",
             "# data/calibration/ngf_fit.toml). Cost rank: local < ngf_default = ngf_fitted < localizing.",
             "# Regimes: rbc_slow (RBC, I < 0.03), rbc_fast (RBC, I >= 0.03), sbc; a scene gets the entries",
             "# of its loading whose range holds it (its I's regime first, where two do)."]
    for reg in ["rbc_slow", "rbc_fast", "sbc"]:
        for model in MODELS:
            sel = [r for r in rows if regime(r) == reg and r["model"] == model]
            if not sel:
                continue
            q, n = median(r["quantity_error"] for r in sel)
            p, _ = median(r["profile_rms"] for r in sel)
            # Both the nominal values (what a scene states) and the measured ones (what a comparison
            # with a DEM run drives the continuum at: its dilated H and measured V).
            hs = [float(r[k]) for r in sel for k in ("H", "H_measured")]
            inertial = [float(r[k]) for r in sel for k in ("I", "I_measured")]
            lines += ["", f"[{reg}.{model}]", f"quantity_error = {q:.5f}", f"profile_rms = {p:.5f}",
                      f"predictions = {n}", f"runs = {len({r['run'] for r in sel})}",
                      # exact (repr), not rounded: a range's end is a run's own value, and a
                      # comparison with that run must find itself inside
                      f"thickness = [{min(hs)!r}, {max(hs)!r}]",
                      f"inertial_number = [{min(inertial)!r}, {max(inertial)!r}]"]
    with open("data/model_accuracy.toml", "w") as f:
        f.write("\n".join(lines) + "\n")


def write_doc(rows, fits):
    out = ["<!-- cross-validation:begin (generated by scripts/cross_validate.py; do not edit) -->",
           "## Cross-validation: the continuum fitted on some DEM runs, predicting others", "",
           "NGF fitted by `gouge fit --model ngf` (A and each wall's fluidity ratio, from velocity and",
           "shear-rate profiles and mu or I) on the training runs of each split, then `gouge compare` on",
           "every held-out run with each model. Median over the held-out runs (n: how many); mu error",
           "for RBC, I error for SBC; profile RMS of v/V. Rows per run: data/calibration/cross_validation.csv.",
           "", "| split | model | n | median mu or I error | median profile RMS |", "|---|---|---|---|---|"]
    # rbc_to_other by loading: fitted on RBC only, predicting other RBC runs and SBC runs
    for split, mode, label in [("fit_N1e-3", None, "fit_N1e-3"), ("leave_N_out", None, "leave_N_out"),
                               ("rbc_to_other", "rate", "rbc_to_other, RBC"),
                               ("rbc_to_other", "stress", "rbc_to_other, SBC")]:
        for model in MODELS:
            sel = [r for r in rows if r["split"] == split and r["model"] == model and mode in (None, r["mode"])]
            if not sel:
                continue
            q, n = median(r["quantity_error"] for r in sel)
            p, _ = median(r["profile_rms"] for r in sel)
            failed = sum(1 for r in sel if r["profile_rms"] == "failed")
            note = f" ({failed} failed)" if failed else ""
            out.append(f"| {label} | {model} | {n}{note} | {q:.4f} | {p:.4f} |")
    out += ["", "The fits (parameters with their misfit-scaled 95% intervals, chi2/dof, cost):", ""]
    for name, n, text in fits:
        out.append(f"- {name}, {n} training runs: `{text}`")
    out += ["", "<!-- cross-validation:end -->", ""]
    replace_section("docs/validation.md", "cross-validation", "\n".join(out))


if __name__ == "__main__":
    main()
