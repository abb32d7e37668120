#pragma once
// `gouge sweep SWEEP.toml`: many scenes as a grid over scene keys.
//   scene = "base.toml"        base scene (relative to the sweep file)
//   engine = "continuum"       or "dem"
//   output = "sweep"           folder for results and table.csv
//   processes = 2              dem: local worker processes
//   model = "ngf"              continuum: model kind (optional)
//   [grid]                     dotted scene keys -> lists of values; the grid is their product
//   "loading.stress_ratio" = [0.27, 0.30]
// Continuum sweeps run in-process. DEM sweeps are campaigns: one `gouge dem --resume` process
// per scene, finished scenes (a `.done` marker) never rerun, interrupted ones resume from their
// checkpoints; the table is collected from the result files at the end.
#include <string>

namespace gouge {

struct SweepOptions {
  std::string path;
  std::string self;  ///< path of the gouge executable (for DEM workers)
  bool quiet = false;
};

int run_sweep(const SweepOptions& options);

}  // namespace gouge
