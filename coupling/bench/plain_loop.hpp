#pragma once
// The textbook DEM loop the engine is measured against: the same physics (dem/contact_law.hpp's
// Eqs. 1-2, velocity Verlet, a rigid top wall at the imposed velocity under the normal load) written
// the plain way: a Verlet list of (i, j) pairs from a cell grid, sorted, rebuilt when a grain has
// moved half the skin, a branchy scalar force loop, separate kick and drift loops. No spatial
// sort, no threads, no vector code, no measurements.
#include <cstdint>

#include "dem/system.hpp"

namespace gouge::bench {

/// Steps an RBC system (loading mode rate) `steps` times in place; returns the seconds taken.
double run_plain_loop(dem::System& system, std::uint64_t steps);

}  // namespace gouge::bench
