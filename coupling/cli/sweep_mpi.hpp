#pragma once
// `gouge sweep --mpi`: a DEM campaign spread over MPI ranks (run under mpirun, any number of
// machines sharing the output folder). Each rank takes the next unfinished scene by creating
// its claim file with O_CREAT | O_EXCL (atomic on local and NFS file systems), runs it in
// process with --resume semantics, and marks it done; a scene's claim names this launch's token,
// so the claims of a killed launch never block the next one. Rank 0 writes table.csv at the
// end. Without MPI at build time the call refuses with a message saying so.
#include "coupling/cli/sweep_command.hpp"

namespace gouge {

/// Returns the exit status (0 all scenes done, 1 some failed); throws std::invalid_argument
/// on a bad sweep file (before MPI starts, so every rank exits 2 alike).
int run_dem_sweep_mpi(const SweepOptions& options);

}  // namespace gouge
