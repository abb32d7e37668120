#pragma once
// LAMMPS as a second DEM engine: a started gouge run (the prepared sample, settled under N,
// with its start velocities) is written as a LAMMPS deck (io/lammps_deck.hpp), run by the
// `lmp` binary (under `mpirun -n K` for K > 1 ranks), and LAMMPS' own outputs are turned back
// into the run: every output frame becomes the run's state and goes through dem::take_sample,
// the function gouge's engine samples with, so series, slab profiles, snapshots, the
// steady-state rule and the SBC stop rule are the same for both engines.
#include <cstdint>
#include <functional>
#include <string>
#include <unordered_map>
#include <vector>

#include "coupling/io/lammps_output.hpp"
#include "dem/shear_run.hpp"

namespace gouge {

struct LammpsOptions {
  std::string folder;       ///< the deck and LAMMPS' outputs
  int ranks = 1;            ///< > 1: under mpirun -n ranks
  bool keep_dumps = false;  ///< keep every frame's dump files after conversion
  /// Called while LAMMPS runs, at each converted frame, with the strain so far.
  std::function<void(double)> on_progress;
};

struct LammpsOutcome {
  int exit_status = 0;       ///< of lmp (or mpirun); 0 ok
  std::string command;       ///< as run, in `folder`
  double cpu_seconds = 0.0;  ///< LAMMPS' processes (all ranks), user + system
  double wall_seconds = 0.0;
  double convert_seconds = 0.0;
  std::size_t frames = 0;  ///< output frames converted
};

/// The LAMMPS binary (GOUGE_LAMMPS, default lmp) and MPI launcher (GOUGE_MPIRUN, default
/// mpirun); `lammps_available` is false when the binary cannot be run.
std::string lammps_binary();
bool lammps_available();

/// Runs the deck in `folder` (lmp, or mpirun -n ranks lmp; output to folder/lammps.out) and
/// waits, calling `poll(folder)` every 0.2 s. Throws std::runtime_error when LAMMPS is
/// missing; the outcome's exit_status says how LAMMPS ended (frames and convert time unset).
LammpsOutcome launch_lammps(const std::string& folder, int ranks,
                            const std::function<void(const std::string&)>& poll = {});

/// Writes the deck for `run` (as returned by start_shear) into options.folder, runs LAMMPS,
/// converts its outputs into `run` as they come (its series, blocks, snapshots, state, clock;
/// the CPU time is LAMMPS'). Throws std::runtime_error when LAMMPS cannot be started; a LAMMPS run
/// that fails is converted as far as it got and reported in the outcome.
LammpsOutcome run_lammps_shear(dem::ShearRun& run, const LammpsOptions& options, dem::RunObserver& observer);

/// Turns LAMMPS' outputs in a deck's folder into the run it was written for, frame by frame,
/// while LAMMPS runs or after: a frame is complete once the next one has begun (or LAMMPS has
/// ended). Each frame's dumps are removed once converted unless `keep_dumps`. Stops at the
/// first frame where the run ends (as gouge's engine does). Throws dem::BlowUp when a grain
/// leaves the layer, std::runtime_error on malformed files.
class LammpsConverter {
 public:
  LammpsConverter(dem::ShearRun& run, std::string folder, dem::RunObserver& observer, bool keep_dumps = false);
  /// Converts every complete frame (with `finished`, also the last); false once the run ended.
  bool convert_ready(bool finished);
  std::size_t frames() const { return frames_; }

 private:
  void read_walls();
  dem::ShearRun& run_;
  std::string folder_;
  dem::RunObserver& observer_;
  bool keep_dumps_;
  double x0_, external_fx_, external_fy_;
  std::uint64_t next_step_;
  std::size_t frames_ = 0;
  io::ColumnTail walls_file_;
  std::unordered_map<std::uint64_t, std::vector<double>> walls_;
  dem::ContactRecord record_;
};

}  // namespace gouge
