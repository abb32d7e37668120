#pragma once
// A gouge shear run as a LAMMPS deck: `data.lmp` (the grains of the started run, walls
// included) and `in.lmp` (the model, the walls, the loading, the outputs), both plain text that
// a user can read, edit and rerun with `lmp -in in.lmp` (or `mpirun -n K lmp -in in.lmp`).
//
// What maps to what (docs/lammps.md):
//  - units: gouge's non-dimensional units (d, m, kn d; common/units.hpp) are used as LAMMPS
//    `units lj` numbers unchanged; masses are written per grain (LAMMPS' 2D read_data takes
//    a density per sphere volume, so density = m / (4/3 pi R^3)).
//  - Eqs. 1-2: `pair_style granular` with `hooke kn gamma_n`, `damping mass_velocity` (the
//    dashpot gamma_n m_eff v_n), `tangential linear_history kt gamma_t/gamma_n mu_g`, and
//    `limit_damping` unless grains.allow_attraction (gouge's non-attractive clamp). This is
//    the gran/hooke/history law with the clamp and the R - delta/2 torque arm gouge uses.
//  - the bottom wall: its grains under `fix freeze` (a contact partner of infinite mass, as in
//    gouge); the top wall: `fix rigid single`, translation only (RBC: x force off, so it keeps
//    V; SBC: x force on), the wall's mass as contact mass, -N L (+ tau L) by `fix addforce`
//    spread over its grains; free grains `fix nve/sphere disc` (I = m R^2 / 2).
//  - outputs every sample interval: `walls.txt` (top-wall centre of mass, velocity and the
//    force on it), one `grains.STEP.dump` (id x y vx vy omegaz) and one `contacts.STEP.dump`
//    (every touching pair and its force on the first atom, normal and tangential parts) per
//    frame, so that frames can be converted, and removed, while LAMMPS runs. Atom id = gouge
//    index + 1.
#include <cstdint>
#include <string>

#include "dem/shear_run.hpp"

namespace gouge::io {

struct LammpsDeckOptions {
  bool outputs = true;          ///< write walls.txt and the dumps (false: a throughput run)
  std::uint64_t max_steps = 0;  ///< 0: enough for the scene's strain (RBC) or its time limit (SBC)
};

/// Names of the files in a deck folder.
struct LammpsFiles {
  static constexpr const char* data = "data.lmp";
  static constexpr const char* input = "in.lmp";
  static constexpr const char* walls = "walls.txt";
  static constexpr const char* grains = "grains.*.dump";      ///< * = the step
  static constexpr const char* contacts = "contacts.*.dump";  ///< * = the step
  static constexpr const char* log = "log.lammps";
};

/// The path of one frame's dump: `pattern` (LammpsFiles::grains or ::contacts) at `step`.
std::string lammps_frame_path(const std::string& dir, const char* pattern, std::uint64_t step);

/// The top wall's centre-of-mass x when the run starts (the reference of its displacement).
double top_wall_centre_x(const dem::System& s);

/// Steps LAMMPS is told to run: the scene's strain at V (RBC), its time limit, or a cap (SBC
/// ends on the strain or on a stop, through `fix halt`).
std::uint64_t lammps_run_steps(const dem::ShearRun& run);

/// Writes data.lmp and in.lmp for the run as started (start_shear) into `dir` (created).
void write_lammps_deck(const dem::ShearRun& run, const std::string& dir, const LammpsDeckOptions& options = {});

}  // namespace gouge::io
