#pragma once
// The DEM result file (HDF5) of the user contract: /scene, /summary, /profiles, /series,
// /snapshots. Written whole to a temporary file and renamed, at every checkpoint and at the
// end, so a reader (h5py) always finds a complete file and never meets a writer's lock.
#include <string>

#include "dem/shear_run.hpp"

namespace gouge::io {

/// `dem_engine` names the engine that ran it ("gouge" or "lammps"; /summary/dem_engine).
void write_dem_result(const std::string& path, const std::string& scene_toml, const dem::ShearRun& run,
                      const dem::RunSummary& summary, const std::string& dem_engine = "gouge");

}  // namespace gouge::io
