#pragma once
// `gouge sweep SWEEP.toml`: many scenes as a grid over scene keys.
//   scene = "base.toml"        base scene (relative to the sweep file)
//   engine = "continuum"       or "dem" (gouge's DEM engine) or "lammps" (the same DEM scenes by LAMMPS)
//   output = "sweep"           folder for results and table.csv
//   processes = 2              dem, lammps: local worker processes
//   ranks = 4                  lammps: MPI ranks of each scene's LAMMPS run (mpirun -n 4)
//   model = "ngf"              continuum: model kind (optional)
//   [grid]                     dotted scene keys -> lists of values; the grid is their product
//   "loading.stress_ratio" = [0.27, 0.30]
//   [zip]                      keys whose equal-length lists advance together (one more axis)
//   "loading.stress_ratio" = [0.28, 0.34]
//   "run.initial_inertial_number" = [0.02, 0.07]
// Continuum sweeps run in-process. DEM sweeps are campaigns: one `gouge dem --resume` process
// per scene, finished scenes (a `.done` marker) never rerun, interrupted ones resume from their
// checkpoints (a LAMMPS scene without its marker is rerun); the table is collected from the
// result files at the end. With `--mpi` (under
// mpirun) the scenes are spread over the MPI ranks instead (sweep_mpi.hpp).
#include <string>

namespace gouge {

struct SweepPlan;

struct SweepOptions {
  std::string path;
  std::string self;  ///< path of the gouge executable (for DEM workers)
  bool quiet = false;
  bool mpi = false;  ///< DEM scenes over MPI ranks instead of local processes
};

int run_sweep(const SweepOptions& options);

/// Prints a DEM campaign's one-line summary; returns the exit status (1 when scenes failed).
int report_dem_sweep(const SweepPlan& plan, int failures);

}  // namespace gouge
