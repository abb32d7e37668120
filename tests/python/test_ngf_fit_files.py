"""`gouge fit --model ngf` on synthetic DEM result files: profiles written from gouge's own
continuum (NGF with A = 1 and wall fluidity ratios 0.5 / 3) at the slab centres of a DEM run,
plus velocity noise of the size the files state (0.5% of V), the shear rate the central
differences of the noisy velocity (as the DEM's profiles are): the fit file's 95% intervals
hold the truth (one fixed draw; the intervals' coverage over 20 draws is
tests/coupling/analysis/ngf_fit_test.cpp's), and its [model] is what `gouge solve --laws` uses."""
import os
import subprocess
import tomllib

import h5py
import numpy as np

import gouge

GOUGE = os.environ.get("GOUGE_BINARY", os.path.join(os.path.dirname(gouge.__file__), "..", "coupling", "gouge"))
TRUTH = ["model.kind=ngf", "model.nonlocal_amplitude=1.0", "model.bottom.wall_fluidity_ratio=0.5",
         "model.top.wall_fluidity_ratio=3.0", "model.cells=192"]


def scene_text(H, loading):
    return f"[layer]\nlength = 48\nthickness = {H}\n[loading]\nnormal_stress = 1e-4\n{loading}\n"


def synthetic_dem_file(path, H, loading, rng, noise=0.005):
    scene = scene_text(H, loading)
    scene_path = str(path) + ".toml"
    with open(scene_path, "w") as f:
        f.write(scene)
    truth = gouge.solve(scene_path, set=TRUTH)
    V = float(truth.summary["wall_velocity"])
    y = np.arange(1.0, H, 2.0)
    v = np.interp(y, np.concatenate([[0.0], truth.y, [H]]), np.concatenate([[0.0], truth.velocity_x, [V]]))
    err = np.full_like(y, noise * V)
    v_noisy = v + err * rng.standard_normal(y.size)
    rate = np.gradient(v_noisy, y)
    rate[0] = (v_noisy[1] - v_noisy[0]) / (y[1] - y[0])
    rate[-1] = (v_noisy[-1] - v_noisy[-2]) / (y[-1] - y[-2])
    mu, inertial = float(truth.summary["friction"]), float(truth.summary["inertial_number"])
    if "rate" in loading:  # RBC measures mu; SBC applies it (the fit drives SBC at the stored mu)
        mu += 0.002 * rng.standard_normal()
    with h5py.File(path, "w") as f:
        s = f.create_group("scene")
        s.attrs["toml"] = scene
        s.attrs["engine"] = "dem"
        m = f.create_group("summary")
        m.attrs["state"] = "steady"
        for key, value in {"friction": mu, "friction_err": 0.002,
                           "inertial_number": inertial * (1 + 0.02 * rng.standard_normal()),
                           "inertial_number_err": 0.02 * inertial, "porosity": 0.19, "normal_stress": 1e-4,
                           "wall_velocity": V, "thickness": float(H)}.items():
            m.attrs[key] = value
        p = f.create_group("profiles")
        for key, values in {"y": y, "velocity_x": v_noisy, "velocity_x_err": err, "shear_rate": rate,
                            "porosity": np.full_like(y, 0.19)}.items():
            p.create_dataset(key, data=values)


def test_fit_files_recover_the_truth_and_solve_uses_them(tmp_path):
    rng = np.random.default_rng(11)
    runs = []
    for k, (H, loading) in enumerate([(48, 'mode = "rate"\ninertial_number = 5e-3'),
                                      (48, 'mode = "rate"\ninertial_number = 2e-2'),
                                      (96, 'mode = "rate"\ninertial_number = 6e-2'),
                                      (32, 'mode = "stress"\nstress_ratio = 0.30')]):
        path = tmp_path / f"run{k}.h5"
        synthetic_dem_file(path, H, loading, rng)
        runs.append(str(path))
    fit_path = tmp_path / "fit.toml"
    out = subprocess.run([GOUGE, "fit", *runs, "--model", "ngf", "-o", str(fit_path), "--bootstrap", "20"],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr + out.stdout
    with open(fit_path, "rb") as f:
        model = tomllib.load(f)["model"]
    for key, truth in [("nonlocal_amplitude", 1.0), ("wall_fluidity_ratio_bottom", 0.5),
                       ("wall_fluidity_ratio_top", 3.0)]:
        low, high = model[key + "_ci95"]
        assert low <= truth <= high, f"{key} = {model[key]} [{low}, {high}], truth {truth}"
        assert abs(model[key] / truth - 1) < 0.1, f"{key} = {model[key]}, truth {truth}"
    # `gouge solve --laws` runs NGF with the fitted walls: its profile is the truth's to the fit's accuracy.
    scene = tmp_path / "run1.h5.toml"
    fitted = gouge.solve(str(scene), set=["model.kind=ngf", "model.cells=192"], laws=str(fit_path))
    truth = gouge.solve(str(scene), set=TRUTH)
    V = float(truth.summary["wall_velocity"])
    assert np.max(np.abs(fitted.velocity_x - truth.velocity_x)) < 0.01 * V
