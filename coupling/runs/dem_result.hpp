#pragma once
// The DEM result file (HDF5) of the user contract: /scene, /summary, /profiles, /series,
// /snapshots. Written whole to a temporary file and renamed, at every checkpoint and at the
// end, so a reader (h5py) always finds a complete file and never meets a writer's lock.
#include <string>

#include "coupling/analysis/localization.hpp"
#include "coupling/io/result_reader.hpp"
#include "dem/run_summary.hpp"

namespace gouge::io {

/// `dem_engine` names the engine that ran it ("gouge" or "lammps"; /summary/dem_engine).
void write_dem_result(const std::string& path, const std::string& scene_toml, const dem::ShearRun& run,
                      const dem::RunSummary& summary, const std::string& dem_engine = "gouge");

/// The band analysis of a run on its kept frames only (taken between the transient cut and the
/// end of the flowing part), slabs within the scene's run.wall_exclusion of a wall left out.
LocalizationReport run_localization(const dem::ShearRun& run, const dem::RunSummary& summary);
/// The same from a stored result: its /snapshots/time against /summary transient_time and
/// flowing_end_time (a file from before those were stored: every frame).
LocalizationReport result_localization(const ResultFile& result);

}  // namespace gouge::io
