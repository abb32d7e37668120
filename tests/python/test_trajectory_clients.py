"""The field's own client reads gouge's trajectory: MDAnalysis' H5MD reader (Debian
python3-mdanalysis) on a short run's -traj.h5, against the same file read with h5py."""
import h5py
import numpy as np
from MDAnalysis.coordinates.H5MD import H5MDReader

import gouge


def test_mdanalysis_reads_the_trajectory(tmp_path):
    scene = {"layer": {"length": 12, "thickness": 10},
             "loading": {"mode": "rate", "normal_stress": 1e-3, "inertial_number": 0.05},
             "run": {"strain": 0.3, "seed": 3, "trajectory_every": 0.05}}
    result = tmp_path / "t.h5"
    gouge.dem(scene, output=str(result))
    trajectory = tmp_path / "t-traj.h5"
    with h5py.File(trajectory, "r") as f:
        positions = f["particles/all/position/value"][...]
        velocities = f["particles/all/velocity/value"][...]
        times = f["particles/all/position/time"][...]
        edges = f["particles/all/box/edges/value"][...]
    frames, grains, _ = positions.shape
    assert frames >= 6  # strain 0.3 at one frame per 0.05
    reader = H5MDReader(str(trajectory), convert_units=False)
    assert reader.n_frames == frames and reader.n_atoms == grains
    for k in (0, frames // 2, frames - 1):
        ts = reader[k]
        # MDAnalysis holds float32: equal to the file's float64 to single precision.
        np.testing.assert_allclose(ts.positions, positions[k], rtol=1e-6, atol=1e-5)
        np.testing.assert_allclose(ts.velocities, velocities[k], rtol=1e-6, atol=1e-9)
        assert ts.time == np.float32(times[k]) or abs(ts.time - times[k]) <= 1e-6 * abs(times[k])
        np.testing.assert_allclose(ts.dimensions[:3], np.diag(edges[k]), rtol=1e-6)
        assert edges[k][0, 0] == 12.0 and edges[k][2, 2] == 1.0 and 9.0 < edges[k][1, 1] < 12.0
    length = gouge.read(str(result)).scene  # the run's own scene names L
    assert "length = 12" in length
    assert np.all(positions[..., 2] == 0.0) and np.all(velocities[..., 2] == 0.0)
    assert np.all((positions[..., 0] >= 0) & (positions[..., 0] < 12.0))
    # Grains move between frames: a client sees a sheared layer, not a frozen one.
    assert np.max(np.abs(positions[-1, :, 0] - positions[0, :, 0])) > 0.01
