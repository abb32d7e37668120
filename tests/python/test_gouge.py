"""The Python module against the paper's formulas, the command line and h5py.

Run by ctest (tests/CMakeLists.txt) as /usr/bin/python3 -m pytest with PYTHONPATH at the built
module and GOUGE_CLI at the gouge binary."""
import os
import subprocess
import threading
import time
import tomllib

import h5py
import numpy as np
import pytest

import gouge

GOUGE = os.environ.get("GOUGE_CLI", "build/coupling/gouge")
SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
RBC = {"layer": {"thickness": 48}, "loading": {"mode": "rate", "inertial_number": 1e-2, "normal_stress": 1e-4}}


def test_laws_are_the_papers_equations():
    # Eqs. 5, 6, 8 with the paper's fits, written out here in numpy: the module's values may
    # differ only by round-off (the same operations in another order: 4 ulp).
    I = np.logspace(-5, 0, 41)
    np.testing.assert_allclose(gouge.laws.friction(I), 0.258 + 0.85 * I**0.81, rtol=1e-15)
    np.testing.assert_allclose(gouge.laws.porosity(I), 0.1858 + 0.224 * I**0.85, rtol=1e-15)
    mu = np.linspace(0.27, 0.6, 34)
    N = 1e-3
    eq6 = ((mu - 0.258) / 0.85) ** (1 / 0.81) * (1 + 0.17 * N**0.3 / (mu - 0.258))
    np.testing.assert_allclose(gouge.laws.sbc_inertial_number(mu, N), eq6, rtol=1e-14)
    np.testing.assert_allclose(gouge.laws.inertial_number(gouge.laws.friction(I)), I, rtol=1e-12)
    assert gouge.laws.inertial_number(0.25) == 0.0  # below mu_qs: no flow
    # Eqs. 11-12: I_c = phi^-1(phi_qs + 3.2e-3) = (3.2e-3 / 0.224)^(1 / 0.85).
    assert gouge.laws.critical_inertial_number() == pytest.approx((3.2e-3 / 0.224) ** (1 / 0.85), rel=1e-14)
    assert gouge.laws.critical_porosity() == pytest.approx(0.1858 + 3.2e-3, rel=1e-15)
    # g_loc = sqrt(P / rho) I(mu) / mu with rho = 4/pi (unit disks of unit mass density).
    P = 1e-4
    g = np.sqrt(P / (4 / np.pi)) * gouge.laws.inertial_number(mu) / mu
    np.testing.assert_allclose(gouge.laws.local_fluidity(mu, P), g, rtol=1e-14)
    # Barker-Gray: the paper's fit is ill-posed below I ~ 2e-3 (docs/continuum.md).
    assert gouge.laws.well_posedness(1e-3) > 0 > gouge.laws.well_posedness(1e-2)
    # Scalars in, scalars out; other laws as an object.
    assert np.ndim(gouge.laws.friction(1e-2)) == 0
    laws = gouge.Laws(mu_qs=0.3, mu_a=1.0, mu_b=1.0)
    assert gouge.laws.friction(0.1, laws) == pytest.approx(0.4, rel=1e-15)


def test_read_fit_returns_the_laws_and_their_intervals():
    path = os.path.join(SOURCE, "data", "example", "fit.toml")
    laws = gouge.read_fit(path)
    with open(path, "rb") as f:  # the value as the file writes it
        assert laws.mu_qs == pytest.approx(tomllib.load(f)["laws"]["mu_qs"], rel=1e-12)
    low, high = laws.ci95["mu_qs"]
    assert low < laws.mu_qs < high
    assert gouge.laws.friction(1e-2, laws) == pytest.approx(laws.mu_qs + laws.mu_a * 1e-2**laws.mu_b, rel=1e-14)


def scene_file(tmp_path, text):
    path = tmp_path / "scene.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("transient", [False, True])
def test_solve_is_bit_for_bit_the_command_line(tmp_path, transient):
    scene = scene_file(tmp_path, '[layer]\nthickness = 24\n[loading]\nmode = "rate"\ninertial_number = 2e-2\n'
                       "[model]\ncells = 48\n")
    out = tmp_path / "solve.h5"
    subprocess.run([GOUGE, "solve", str(scene), "-o", str(out), "--quiet"] + (["--transient"] if transient else []),
                   check=True, capture_output=True)
    from_file = gouge.read(str(out))
    in_memory = gouge.solve(str(scene), transient=transient)
    assert from_file.state == in_memory.state
    for name, values in in_memory.profiles.items():
        assert np.array_equal(values, from_file.profiles[name]), name
    for name, values in in_memory.series.items():
        assert np.array_equal(values, from_file.series[name]), name
    assert set(in_memory.series) == set(from_file.series)
    for key, value in in_memory.summary.items():
        if key not in ("cpu_seconds", "wall_seconds"):
            assert from_file.summary[key] == value, key
    assert in_memory.friction == in_memory.summary["friction"]


def test_a_dict_scene_is_the_same_scene_as_its_toml(tmp_path):
    text = '[layer]\nthickness = 48\n[loading]\nmode = "rate"\ninertial_number = 1e-2\nnormal_stress = 1e-4\n'
    a = gouge.solve(str(scene_file(tmp_path, text)))
    b = gouge.solve(RBC)
    c = gouge.solve({"layer.thickness": 48, "loading.mode": "rate", "loading.inertial_number": np.float64(1e-2),
                     "loading.normal_stress": 1e-4})
    assert np.array_equal(a.velocity_x, b.velocity_x) and np.array_equal(a.velocity_x, c.velocity_x)
    assert a.scene == b.scene == c.scene


@pytest.mark.parametrize("scene, key", [
    ({"loading": {"normal_strss": 1e-4}}, "loading.normal_strss"),
    ({"loading": {"normal_stress": -1.0}}, "loading.normal_stress"),
    ({"loading": {"normal_stress": float("nan")}}, "loading.normal_stress"),
    ({"model": {"residual_tolerance": float("inf")}}, "model.residual_tolerance"),
    ({"model": {"cells": 2}}, "model.cells"),
    ({"model": {"kind": "fast"}}, "model.kind"),
])
def test_bad_keys_raise_naming_the_key(scene, key):
    with pytest.raises(ValueError, match=key.replace(".", r"\.")):
        gouge.solve(scene)


def test_bad_types_and_models_raise():
    with pytest.raises(TypeError, match="layer.thickness"):
        gouge.solve({"layer": {"thickness": object()}})
    with pytest.raises(ValueError, match="model"):
        gouge.solve(RBC, model="fast")
    with pytest.raises(ValueError, match="loading.stress_ratio"):
        gouge.sweep({"loading": {"mode": "stress"}}, {"loading.stress_ratio": [0.3, -1.0]})


def long_transient_scene(at_least=0.15):
    # A transient solve long enough to watch from another thread on this machine: the cells are
    # doubled until one solve takes `at_least` seconds (a warm solve of 256 cells can take 20 ms,
    # a first one 0.2 s, so a fixed size is too short on some machines and too long on others).
    cells = 256
    while True:
        scene = dict(RBC, model={"cells": cells})
        start = time.perf_counter()
        gouge.solve(scene, transient=True)
        if time.perf_counter() - start >= at_least or cells >= 1 << 16:
            return scene
        cells *= 2


def test_solve_releases_the_gil():
    # While one solve runs in C++, a Python thread keeps ticking only if the GIL was released.
    scene = long_transient_scene()
    ticks = []
    done = threading.Event()

    def ticker():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(1e-3)

    thread = threading.Thread(target=ticker)
    thread.start()
    time.sleep(0.01)
    start = time.perf_counter()
    gouge.solve(scene, transient=True)
    end = time.perf_counter()
    done.set()
    thread.join()
    during = [t for t in ticks if start < t < end]
    # The solve was sized to take >= 0.15 s: >= 10 ticks of 1 ms even on a busy core (a tick may
    # take several ms when the solve holds the only free core); a held GIL gives 0-1.
    assert end - start > 0.05, f"the sized solve took only {end - start:.3f} s"
    assert len(during) >= 10, f"{len(during)} ticks during a {end - start:.3f} s solve"


def test_two_threads_solve_at_once():
    # A long transient solve runs in one thread; 20 ms into it a short steady solve starts in
    # another. With the GIL released the short one finishes while the long one still runs;
    # with it held, the second thread could not even start its call before the first ended.
    long_scene = long_transient_scene()
    spans = {}

    def work(name, scene, transient):
        t0 = time.perf_counter()
        gouge.solve(scene, transient=transient)
        spans[name] = (t0, time.perf_counter())

    long_solve = threading.Thread(target=work, args=("long", long_scene, True))
    long_solve.start()
    time.sleep(0.02)
    work("short", dict(RBC, model={"cells": 256}), False)
    long_solve.join()
    (l0, l1), (s0, s1) = spans["long"], spans["short"]
    assert l0 < s0 and s1 < l1, f"long {l1 - l0:.3f} s, short from {s0 - l0:.3f} to {s1 - l0:.3f} s"


def test_sweep_has_the_grids_shape_and_the_solves_answers():
    grid = {"loading.stress_ratio": [0.27, 0.3, 0.35], "loading.normal_stress": np.array([1e-4, 1e-3])}
    scene = {"layer": {"thickness": 48}, "loading": {"mode": "stress"}}
    out = gouge.sweep(scene, grid, threads=2)
    assert out["friction"].shape == (3, 2)
    for i, mu in enumerate(grid["loading.stress_ratio"]):
        for j, N in enumerate(grid["loading.normal_stress"]):
            one = gouge.solve(scene, set=[f"loading.stress_ratio={mu!r}", f"loading.normal_stress={N!r}"])
            assert out["inertial_number"][i, j] == one.inertial_number
            assert out["state"][i, j] == one.state
    np.testing.assert_array_equal(out["axes"]["loading.stress_ratio"], grid["loading.stress_ratio"])


def test_read_gives_what_h5py_reads():
    path = os.path.join(SOURCE, "data", "example", "rbc_I1e-2.h5")
    r = gouge.read(path)
    assert r.engine == "dem"
    with h5py.File(path, "r") as f:
        for name in ("y", "velocity_x", "shear_rate", "porosity"):
            assert np.array_equal(r.profiles[name], f["profiles"][name][()]), name
        for name in f["series"]:
            if f["series"][name].ndim == 1:
                assert np.array_equal(r.series[name], f["series"][name][()]), name
        assert r.friction == f["summary"].attrs["friction"]
    with pytest.raises(ValueError, match="result.h5: not an HDF5 file, or missing"):
        gouge.read("/nonexistent/result.h5")


def test_dem_with_lammps_reports_progress_and_can_be_stopped(tmp_path):
    scene = {"layer": {"length": 12, "thickness": 10, "preshear_strain": 0.5},
             "loading": {"mode": "rate", "inertial_number": 0.1, "normal_stress": 1e-3},
             "run": {"strain": 0.3, "sample_every": 0.01}}
    seen = []
    r = gouge.dem(scene, output=str(tmp_path / "lmp.h5"), cache_dir=str(tmp_path), engine="lammps",
                  progress=lambda strain, target, mu: seen.append(strain))
    assert r.engine == "dem" and r.state in ("steady", "transient") and r.summary["cpu_seconds"] > 0
    assert len(seen) >= 10 and seen[-1] >= 0.3
    assert (tmp_path / "lmp.lammps" / "in.lmp").exists()

    class Stop(Exception):
        pass

    def stop(strain, target, mu):
        if strain > 0.05:
            raise Stop("enough")

    with pytest.raises(Stop):
        gouge.dem(scene, output=str(tmp_path / "stopped.h5"), cache_dir=str(tmp_path), engine="lammps",
                  set=["run.strain=1000"], progress=stop)
    # LAMMPS was stopped with the run: no process is left working in its folder (OpenMPI's
    # singleton daemon follows its lmp within moments)
    import glob
    import os
    import time
    folder = str(tmp_path / "stopped.lammps")

    def working():
        found = []
        for cwd in glob.glob("/proc/[0-9]*/cwd"):
            try:
                if os.readlink(cwd) == folder:
                    found.append(open(cwd.replace("cwd", "cmdline")).read().replace("\0", " "))
            except OSError:
                pass
        return found
    for _ in range(50):
        if not working():
            break
        time.sleep(0.1)
    assert not working(), working()
    with pytest.raises(ValueError, match="--engine = lamps"):
        gouge.dem(scene, output=str(tmp_path / "x.h5"), cache_dir=str(tmp_path), engine="lamps")


def test_dem_runs_in_process_with_progress_and_can_be_stopped(tmp_path):
    scene = {"layer": {"length": 12, "thickness": 10, "preshear_strain": 0.5},
             "loading": {"mode": "rate", "inertial_number": 5e-2, "normal_stress": 1e-3},
             "run": {"strain": 0.3, "sample_every": 0.01, "checkpoint_every": 0.1, "snapshot_every": 0.1}}
    seen = []
    r = gouge.dem(scene, output=str(tmp_path / "dem.h5"), cache_dir=str(tmp_path),
                  progress=lambda strain, target, mu: seen.append((strain, target, mu)))
    assert r.engine == "dem" and r.state in ("steady", "transient")
    assert len(seen) >= 10 and all(b[0] >= a[0] for a, b in zip(seen, seen[1:]))
    assert seen[-1][1] == pytest.approx(0.3)

    class Stop(Exception):
        pass

    def stop(strain, target, mu):
        if strain > 0.05:
            raise Stop("enough")

    with pytest.raises(Stop):
        gouge.dem(scene, output=str(tmp_path / "stopped.h5"), cache_dir=str(tmp_path), progress=stop)


def test_dem_stopped_by_sigint_checkpoints_and_raises_keyboard_interrupt(tmp_path):
    # Ctrl-C during gouge.dem (here SIGINT to a child interpreter 1 s into a ~6 s run): the run
    # stops within 100 steps with a checkpoint at that step, and Python sees KeyboardInterrupt
    # naming it; the checkpoint then resumes to the end.
    scene = {"layer": {"length": 12, "thickness": 10},
             "loading": {"mode": "rate", "inertial_number": 1e-3, "normal_stress": 1e-4},
             "run": {"strain": 0.6, "checkpoint_every": 10}}
    gouge.dem(dict(scene, run={"strain": 1e-3}), output=str(tmp_path / "prep.h5"), cache_dir=str(tmp_path))
    code = ("import gouge, sys; gouge.dem(" + repr(scene) + ", output=sys.argv[1], cache_dir=sys.argv[2])")
    child = subprocess.Popen(["/usr/bin/python3", "-c", code, str(tmp_path / "run.h5"), str(tmp_path)],
                             stderr=subprocess.PIPE, text=True, env=os.environ)
    time.sleep(1.0)
    child.send_signal(2)
    _, err = child.communicate(timeout=120)
    assert child.returncode != 0
    assert "KeyboardInterrupt" in err and "checkpoint" in err, err
    assert os.path.exists(tmp_path / "run.h5.ckpt")
    r = gouge.dem(scene, output=str(tmp_path / "run.h5"), cache_dir=str(tmp_path), resume=True)
    assert r.summary["strain"] >= 0.6
