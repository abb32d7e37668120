#pragma once
// Free grains re-sorted in cell order, so that grains near in space are near in memory and the
// contact loop's reads of partner j hit the cache (LAMMPS' atom sort, HOOMD's space-filling-curve
// sort). Walls keep their indices. Every per-grain array, the identities and each contact's
// tangential spring move with their grains; the result is a relabelling of the same state.
#include <cstdint>

#include "dem/system.hpp"

namespace gouge::dem {

/// Sort free grains by cell (rows of cells of side `cell` from the bottom wall, x within a row)
/// and rebuild the neighbour list with every spring kept. Deterministic (stable by old index).
void sort_grains_spatially(System& s, int threads, double cell = 2.0);

/// The neighbour rebuild of a step: every s.sort_every builds, sort first (the order decays
/// slowly: grains move ~skin/2 between builds).
void rebuild_neighbours(System& s, int threads);

}  // namespace gouge::dem
