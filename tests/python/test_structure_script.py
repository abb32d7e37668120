"""scripts/structure_over_strain.py on layers whose structure is known: a triangular crystal
(psi_6 = 1, six contacts), a square lattice (psi_6 = 0), contacts along one
direction only (anisotropy 2) and larger grains at the walls, written as the H5MD trajectory and
the result file `gouge dem` writes."""
import csv
import os
import subprocess

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "structure_over_strain.py")


def triangular_layer(rows=24, columns=24, spacing=0.99):
    """Disks of radius 0.5 on a triangular lattice (overlapping by 1%), x periodic; the bottom
    and top rows are the walls (species 1 and 2)."""
    x, y, species = [], [], []
    for j in range(rows):
        for i in range(columns):
            x.append((i + 0.5 * (j % 2)) * spacing)
            y.append(j * spacing * np.sqrt(3) / 2)
            species.append(1 if j == 0 else 2 if j == rows - 1 else 0)
    return np.column_stack([x, y, np.zeros(len(x))]), np.full(len(x), 0.5), np.array(species), columns * spacing


def write_files(tmp_path, frames, radius, species, length):
    traj, result = tmp_path / "run-traj.h5", tmp_path / "run.h5"
    with h5py.File(traj, "w") as f:
        g = f.create_group("particles/all")
        g["radius"] = radius
        g["species"] = species.astype(float)
        g["position/value"] = np.array(frames)
        g["position/time"] = np.arange(len(frames), dtype=float)
        edges = np.zeros((len(frames), 3, 3))
        edges[:, 0, 0] = length
        g["box/edges/value"] = edges
    with h5py.File(result, "w") as f:
        f["series/time"] = np.arange(len(frames), dtype=float)
        f["series/strain"] = 2.0 * np.arange(len(frames), dtype=float)
    return traj, result


def run_script(tmp_path, traj, result):
    out = tmp_path / "structure.csv"
    subprocess.run(["/usr/bin/python3", SCRIPT, str(traj), str(result), "-o", str(out)], check=True,
                   capture_output=True, text=True)
    with open(out) as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def test_a_triangular_crystal_is_ordered_and_isotropic(tmp_path):
    position, radius, species, length = triangular_layer()
    rows = run_script(tmp_path, *write_files(tmp_path, [position, position], radius, species, length))
    assert len(rows) == 2 and rows[1]["strain"] == 2.0
    row = rows[0]
    # Every bond lies at a multiple of 60 degrees: |psi_6| = 1 to round-off (1e-9: sums of ~6
    # unit phasors), for the free grains next to the walls too (the walls' grains sit on the lattice).
    assert abs(row["psi6"] - 1.0) < 1e-9
    assert row["crystalline"] == 1.0
    # Free grains all lie in rows 1..22 of a periodic lattice: six overlapping neighbours each.
    assert abs(row["coordination"] - 6.0) < 1e-9
    # The fabric counts every contact with a free grain in it: 22 free rows of 24 give 528 bonds
    # along x and 23 row pairs x 48 = 1104 at +-60 degrees (the walls' own bonds along x left
    # out), so <n_x n_x> = (528 + 1104/4) / 1632, <n_y n_y> = (1104 * 3/4) / 1632 and
    # a_c = 2 * 24 / 1632 (round-off 1e-6: the CSV keeps 6 significant digits).
    assert abs(row["anisotropy"] - 48 / 1632) < 1e-6
    # One size: the walls' band and the middle have the same mean diameter.
    assert abs(row["wall_diameter"] - 1.0) < 1e-12


def rectangular_layer(rows=24, columns=24, dx=0.99, dy=0.99):
    """Disks of radius 0.5 on a rectangular lattice, x periodic; bottom and top rows the walls."""
    j, i = np.divmod(np.arange(rows * columns), columns)
    position = np.column_stack([i * dx, j * dy, np.zeros(len(i))])
    species = np.where(j == 0, 1, np.where(j == rows - 1, 2, 0))
    return position, np.full(len(i), 0.5), species, columns * dx


def test_a_square_lattice_has_no_hexatic_order(tmp_path):
    position, radius, species, length = rectangular_layer()
    row = run_script(tmp_path, *write_files(tmp_path, [position], radius, species, length))[0]
    # Four bonds at 0, 90, 180, 270 degrees (the diagonals, at 1.40 d, lie beyond 1.3 d):
    # their phasors e^{6i theta} are 1, -1, 1, -1, so psi_6 = 0 (round-off 1e-9).
    assert abs(row["psi6"]) < 1e-9 and row["crystalline"] == 0.0
    assert abs(row["coordination"] - 4.0) < 1e-9
    # Contacts with a free grain: 22 x 24 = 528 along x, 23 x 24 = 552 along y (the walls'
    # own bonds along x left out): a_c = 2 * (552 - 528) / 1080 (6 significant digits kept).
    assert abs(row["anisotropy"] - 48 / 1080) < 1e-6


def test_contacts_along_one_direction_give_full_anisotropy(tmp_path):
    # Rows 1.2 d apart: the neighbours above and below (within 1.3 d) do not touch, those
    # beside do: every contact normal along x, fabric diag(1, 0), a_c = 2.
    position, radius, species, length = rectangular_layer(dy=1.2)
    row = run_script(tmp_path, *write_files(tmp_path, [position], radius, species, length))[0]
    assert abs(row["coordination"] - 2.0) < 1e-9
    assert abs(row["anisotropy"] - 2.0) < 1e-9


def test_larger_grains_at_the_walls_show_in_the_size_ratio(tmp_path):
    position, radius, species, length = rectangular_layer(dy=1.2)
    y = position[:, 1]
    top = y[species == 2].mean()
    # Free grains within 4 d of either wall get diameter 1.1, the rest 1.0: the ratio of the
    # wall band's mean to the middle half's is 1.1 exactly (to round-off).
    radius = np.where((species == 0) & ((y < 4.0) | (top - y < 4.0)), 0.55, 0.5)
    row = run_script(tmp_path, *write_files(tmp_path, [position], radius, species, length))[0]
    assert abs(row["wall_diameter"] - 1.1) < 1e-5  # the CSV keeps 6 significant digits
