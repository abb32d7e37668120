"""`gouge plot` frames its data and labels curves by the swept quantity, from figures.json (what
each figure drew: axes limits, the data's range, the legend's labels)."""
import glob
import json
import os
import subprocess

import pytest

GOUGE = os.environ.get("GOUGE_CLI", "build/coupling/gouge")
SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


def plot(tmp_path, files, *extra):
    out = tmp_path / "fig"
    subprocess.run([GOUGE, "plot", *files, *extra, "-o", str(out)], check=True, capture_output=True)
    return json.load(open(out / "figures.json"))


def check_framing(figures):
    """Limits enclose the data, with at most a factor 2 (log axes) or 25% of the span (linear)
    of empty room on each side."""
    checked = 0
    for name, axes in figures.items():
        for ax in axes:
            for lim, rng, scale in ((ax["xlim"], ax["data_x"], ax["xscale"]), (ax["ylim"], ax["data_y"], ax["yscale"])):
                if rng is None:
                    continue
                assert lim[0] <= rng[0] and lim[1] >= rng[1], (name, lim, rng)
                if scale == "log":
                    assert lim[0] >= rng[0] / 2 and lim[1] <= rng[1] * 2, (name, "log room", lim, rng)
                else:
                    span = max(rng[1] - rng[0], 1e-9)
                    assert lim[0] >= rng[0] - 0.25 * span - 0.01 and lim[1] <= rng[1] + 0.25 * span + 0.01, (name, lim, rng)
                checked += 1
    return checked


def test_a_sweep_over_I_and_N_is_labelled_by_I_and_N(tmp_path):
    files = sorted(glob.glob(os.path.join(SOURCE, "data", "rbc_H96", "runs_high", "scene*.h5")))
    report = plot(tmp_path, files, "--laws", os.path.join(SOURCE, "data", "rbc_H96", "fit.toml"))
    assert report["swept"] == "I, N"
    assert check_framing(report["figures"]) >= 6
    labels = [label for ax in report["figures"]["velocity_profiles.png"] for label in ax["labels"]]
    assert len(labels) == len(files) and all(label.startswith("I = ") and ", N = " in label for label in labels)
    assert not any("scene" in label for label in labels)
    # More than 8 curves are split into panels of at most 8.
    assert all(len(ax["labels"]) <= 8 for ax in report["figures"]["velocity_profiles.png"])
    series = report["figures"]["friction.png"][0]["labels"]
    for N in ("1e-03", "1e-04"):  # one series per normal stress
        assert sum(s.startswith(f"DEM RBC, N = {N} (") for s in series) == 1, series


def test_a_cell_width_sweep_is_plotted_against_L(tmp_path):
    files = sorted(glob.glob(os.path.join(SOURCE, "data", "system_size", "runs", "scene*.h5")))
    report = plot(tmp_path, files)
    assert report["swept"] == "L"
    for name in ("friction.png", "porosity.png", "fluctuations.png"):
        ax = report["figures"][name][0]
        assert ax["xscale"] == "linear" and ax["data_x"] == [24.0, 192.0], (name, ax)
    check_framing(report["figures"])


def test_profiles_never_reach_beyond_the_walls(tmp_path):
    files = sorted(glob.glob(os.path.join(SOURCE, "data", "rbc_H96", "runs_low", "scene1*.h5")))
    report = plot(tmp_path, files)
    for name in ("velocity_profiles.png", "porosity_profiles.png"):
        for ax in report["figures"][name]:
            assert 0 <= ax["data_y"][0] and ax["data_y"][1] <= 1, (name, ax["data_y"])
            assert ax["ylim"] == [0, 1]
