#!/usr/bin/python3
"""How a sheared layer's grain structure changes with strain, from a `gouge dem` trajectory
(H5MD, run.trajectory_every > 0): one row per frame.

Usage:
  /usr/bin/python3 scripts/structure_over_strain.py TRAJECTORY.h5 RESULT.h5 -o OUT.csv

Columns (free grains only, species 0; the walls' glued grains count as neighbours):
  strain           the frame's shear strain (the result's series, interpolated at the frame's time)
  coordination     contacts per free grain (pairs with overlap: |r_ij| < R_i + R_j)
  psi6             mean |psi_6| of the free grains, the hexatic order of each grain's neighbours
                   within 1.3 (R_i + R_j) (the first minimum of g(r) for these disks); 1 for a
                   triangular crystal, ~0.3-0.4 for a random dense packing
  crystalline      share of free grains with |psi_6| > 0.7
  anisotropy       a_c = 2 |<n n> - tr/2| of the contact normals' fabric tensor (Radjai's
                   second-order anisotropy; 0 isotropic)
  wall_diameter    mean diameter of the free grains within 4 d of either wall (the wall's own
                   grains excluded), over the same in the middle half |y - H/2| < H/4: > 1 when
                   the large grains gather near the walls (size segregation)
  wall_psi6        mean |psi_6| of the free grains within 4 d of either wall
  thickness        the distance between the walls' grain centres (the box edge in y)"""
import argparse
import csv
import math
import os

import h5py
import numpy as np
from scipy.spatial import cKDTree

NEIGHBOUR_FACTOR = 1.3
WALL_BAND = 4.0
CRYSTAL_PSI6 = 0.7


def frame_pairs(position, radius, length):
    """Pairs (i, j) closer than NEIGHBOUR_FACTOR (R_i + R_j), x periodic with period `length`."""
    y_span = position[:, 1].max() - position[:, 1].min() + 10.0
    shifted = np.column_stack([np.mod(position[:, 0], length), position[:, 1] - position[:, 1].min()])
    tree = cKDTree(shifted, boxsize=[length, 2.0 * y_span])
    pairs = tree.query_pairs(NEIGHBOUR_FACTOR * 2.0 * radius.max(), output_type="ndarray")
    d = shifted[pairs[:, 1]] - shifted[pairs[:, 0]]
    d[:, 0] -= length * np.round(d[:, 0] / length)
    dist = np.hypot(d[:, 0], d[:, 1])
    reach = radius[pairs[:, 0]] + radius[pairs[:, 1]]
    keep = dist < NEIGHBOUR_FACTOR * reach
    return pairs[keep], d[keep], dist[keep], reach[keep]


def frame_row(position, radius, species, length):
    pairs, d, dist, reach = frame_pairs(position, radius, length)
    n = len(radius)
    free = species == 0
    theta = np.arctan2(d[:, 1], d[:, 0])
    e6 = np.exp(6j * theta)
    psi = np.zeros(n, complex)
    count = np.zeros(n)
    np.add.at(psi, pairs[:, 0], e6)
    np.add.at(psi, pairs[:, 1], e6)  # the bond seen from j points the other way: 6 (theta + pi) = 6 theta mod 2 pi
    np.add.at(count, pairs[:, 0], 1)
    np.add.at(count, pairs[:, 1], 1)
    psi6 = np.where(count > 0, np.abs(psi) / np.maximum(count, 1), 0.0)

    touching = dist < reach
    contacts = np.zeros(n)
    np.add.at(contacts, pairs[touching, 0], 1)
    np.add.at(contacts, pairs[touching, 1], 1)
    normal = d[touching] / dist[touching, None]
    with_free = free[pairs[touching, 0]] | free[pairs[touching, 1]]  # a free grain in the contact
    fabric = np.einsum("ki,kj->ij", normal[with_free], normal[with_free]) / max(with_free.sum(), 1)
    eig = np.linalg.eigvalsh(fabric)
    anisotropy = 2.0 * (eig[1] - eig[0])

    y = position[:, 1]
    bottom, top = y[species == 1].mean(), y[species == 2].mean()
    height = top - bottom
    near_wall = free & ((y - bottom < WALL_BAND) | (top - y < WALL_BAND))
    middle = free & (np.abs(y - 0.5 * (bottom + top)) < 0.25 * height)
    return {
        "coordination": contacts[free].mean(),
        "psi6": psi6[free].mean(),
        "crystalline": (psi6[free] > CRYSTAL_PSI6).mean(),
        "anisotropy": anisotropy,
        "wall_diameter": (2 * radius[near_wall]).mean() / (2 * radius[middle]).mean(),
        "wall_psi6": psi6[near_wall].mean(),
        "thickness": height,
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("trajectory")
    parser.add_argument("result")
    parser.add_argument("-o", "--output", required=True)
    args = parser.parse_args()
    with h5py.File(args.result, "r") as res:
        series_time = res["series/time"][:]
        series_strain = res["series/strain"][:]
    with h5py.File(args.trajectory, "r", swmr=True) as traj:
        group = traj["particles/all"]
        radius = group["radius"][:]
        species = group["species"][:].astype(int)
        times = group["position/time"][:]
        edges = group["box/edges/value"]
        rows = []
        for k, t in enumerate(times):
            row = {"strain": float(np.interp(t, series_time, series_strain))}
            row.update(frame_row(group["position/value"][k][:, :2], radius, species, float(edges[k][0, 0])))
            rows.append(row)
    columns = ["strain", "coordination", "psi6", "crystalline", "anisotropy", "wall_diameter", "wall_psi6",
               "thickness"]
    with open(args.output + ".tmp", "w", newline="") as out:
        writer = csv.writer(out)
        writer.writerow(columns)
        for row in rows:
            writer.writerow([f"{row[c]:.6g}" if math.isfinite(row[c]) else "nan" for c in columns])
    os.replace(args.output + ".tmp", args.output)
    print(f"{len(rows)} frames -> {args.output}")


if __name__ == "__main__":
    main()
