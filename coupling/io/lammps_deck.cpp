#include "coupling/io/lammps_deck.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/units.hpp"
#include "coupling/io/checkpoint.hpp"

namespace gouge::io {

namespace {

constexpr std::uint64_t step_cap = 1000000000;  // LAMMPS runs at most this many steps in one go

int atom_type(const dem::Grains& g, std::size_t i) {
  if (i < g.bottom_begin()) return 1;
  return i < g.top_begin() ? 2 : 3;
}

std::string data_text(const dem::ShearRun& run) {
  const dem::System& s = run.system;
  const dem::Grains& g = s.grains;
  std::ostringstream out;
  out.precision(17);
  out << "gouge shear run (types: 1 free grains, 2 bottom wall, 3 top wall)\n\n"
      << g.size() << " atoms\n3 atom types\n\n"
      << "0 " << s.box.length << " xlo xhi\n"
      << s.bottom_y - 2.0 << " " << s.top.y + 2.0 << " ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < g.size(); ++i) {
    // atom_style sphere: id type diameter density x y z. LAMMPS' read_data gives a sphere the
    // mass density * 4/3 pi R^3 also in 2D, so the density carries gouge's disk mass.
    const double r = g.radius[i];
    const double density = g.mass[i] / (4.0 / 3.0 * units::pi * r * r * r);
    out << i + 1 << " " << atom_type(g, i) << " " << 2.0 * r << " " << density << " " << g.x[i] << " " << g.y[i]
        << " 0\n";
  }
  out << "\nVelocities\n\n";
  const double top_vx = s.loading.mode == dem::LoadingMode::rate ? s.loading.wall_velocity : s.top.vx;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const bool top = i >= g.top_begin(), bottom = g.is_wall(i) && !top;
    const double vx = top ? top_vx : (bottom ? 0.0 : g.vx[i]);
    const double vy = g.is_wall(i) ? 0.0 : g.vy[i];
    out << i + 1 << " " << vx << " " << vy << " 0 0 0 " << (g.is_wall(i) ? 0.0 : g.omega[i]) << "\n";
  }
  return out.str();
}

}  // namespace

std::string lammps_frame_path(const std::string& dir, const char* pattern, std::uint64_t step) {
  std::string name(pattern);
  name.replace(name.find('*'), 1, std::to_string(step));
  return (std::filesystem::path(dir) / name).string();
}

double top_wall_centre_x(const dem::System& s) {
  const dem::Grains& g = s.grains;
  double m = 0.0, mx = 0.0;
  for (std::size_t i = g.top_begin(); i < g.size(); ++i) {
    m += g.mass[i];
    mx += g.mass[i] * g.x[i];
  }
  return m > 0.0 ? mx / m : 0.0;
}

std::uint64_t lammps_run_steps(const dem::ShearRun& run) {
  const dem::System& s = run.system;
  const dem::RunSpec& spec = run.scene.run;
  double steps = static_cast<double>(step_cap);
  if (s.loading.mode == dem::LoadingMode::rate && s.loading.wall_velocity > 0.0)
    steps = spec.strain * run.thickness0 / (s.loading.wall_velocity * s.dt) + 2.0 * run.sample_interval;
  if (spec.max_time > 0.0) steps = std::min(steps, spec.max_time / s.dt + 2.0 * run.sample_interval);
  if (!(steps < static_cast<double>(step_cap))) return step_cap;
  return static_cast<std::uint64_t>(std::ceil(steps));
}

void write_lammps_deck(const dem::ShearRun& run, const std::string& dir, const LammpsDeckOptions& options) {
  const dem::System& s = run.system;
  const dem::Grains& g = s.grains;
  const dem::LinearSpringDashpot& law = s.law;
  if (g.top_count == 0 || g.bottom_count == 0) throw std::invalid_argument("LAMMPS deck: the sample has no walls");
  if (law.gamma_t > 0.0 && law.gamma_n <= 0.0)
    throw std::invalid_argument(
        "grains.gamma_t > 0 with grains.gamma_n = 0: LAMMPS' granular law scales the tangential dashpot by "
        "gamma_n, allowed with --engine lammps: gamma_n > 0 or gamma_t = 0");
  std::filesystem::create_directories(dir);
  const std::filesystem::path folder(dir);
  write_file_atomically((folder / LammpsFiles::data).string(), data_text(run));

  const bool stress = s.loading.mode == dem::LoadingMode::stress;
  const double length = s.box.length;
  const double n_top = static_cast<double>(g.top_count);
  const double fx_total = stress ? s.loading.shear_stress * length : 0.0;
  const double fy_total = -s.loading.normal_stress * length;
  const std::uint64_t every = run.sample_interval;
  const std::uint64_t steps = options.max_steps ? options.max_steps : lammps_run_steps(run);

  std::ostringstream in;
  in.precision(17);
  in << "# gouge shear run for LAMMPS, written by `gouge dem --engine lammps`.\n"
     << "# Rerun or edit by hand: lmp -in in.lmp   (or: mpirun -n K lmp -in in.lmp)\n"
     << "# Units: gouge's non-dimensional units (d, m, kn d; t0 = sqrt(m / kn)) as LAMMPS lj numbers.\n"
     << "units lj\ndimension 2\natom_style sphere\nboundary p m p\ncomm_modify vel yes\n"
     << "read_data " << LammpsFiles::data << "\n"
     << "group free type 1\ngroup bottom type 2\ngroup top type 3\n"
     << "neighbor " << s.list.skin << " bin\n"
     << "neigh_modify delay 0 every 1 check yes exclude type 2 2 exclude type 3 3 exclude type 2 3\n"
     << "# Eqs. 1-2: F_n = kn delta - gamma_n m_eff v_n"
     << (law.allow_attraction ? "" : " (never attractive: limit_damping)")
     << ", F_t = kt lambda + gamma_t m_eff v_t, |F_t| <= mu_g F_n\n"
     << "pair_style granular\n"
     << "pair_coeff * * hooke " << law.kn << " " << law.gamma_n << " tangential linear_history " << law.kt << " "
     << (law.gamma_n > 0.0 ? law.gamma_t / law.gamma_n : 0.0) << " " << law.mu_g << " damping mass_velocity"
     << (law.allow_attraction ? "" : " limit_damping") << "\n"
     << "timestep " << s.dt << "\n"
     << "fix integrate free nve/sphere disc\n"
     << "# The bottom wall is fixed; the top wall is one rigid body, translating only, under -N L"
     << (stress ? " and tau L" : " at x velocity V") << ".\n"
     << "fix bottom_wall bottom freeze\n"
     << "fix load top addforce " << fx_total / n_top << " " << fy_total / n_top << " 0.0\n"
     << "fix top_wall top rigid single force * " << (stress ? "on" : "off") << " on off torque * off off off\n"
     << "fix plane all enforce2d\n";
  if (options.outputs) {
    const double h0 = run.thickness0;
    in << "# Outputs every sample interval (" << every << " steps); gouge converts them into its result layout.\n"
       << "compute top_force top reduce sum fx fy\n"
       << "variable top_x equal xcm(top,x)\nvariable top_y equal xcm(top,y)\n"
       << "variable top_vx equal vcm(top,x)\nvariable top_vy equal vcm(top,y)\n"
       << "fix walls all ave/time " << every << " 1 " << every
       << " v_top_x v_top_y v_top_vx v_top_vy c_top_force[1] c_top_force[2] file " << LammpsFiles::walls
       << " format \" %.17g\"\n"
       << "dump grains all custom " << every << " " << LammpsFiles::grains << " id x y vx vy omegaz\n"
       << "dump_modify grains sort id format float %.17g\n"
       << "compute pair_force all pair/local fx fy p1 p2 cutoff radius\n"
       << "compute pair_atoms all property/local patom1 patom2 cutoff radius\n"
       << "dump contacts all local " << every << " " << LammpsFiles::contacts
       << " c_pair_atoms[1] c_pair_atoms[2] c_pair_force[1] c_pair_force[2] c_pair_force[3] c_pair_force[4]\n"
       << "dump_modify contacts format float %.17g\n"
       << "# The end: the scene's strain (run.strain = " << run.scene.run.strain << ")\n"
       << "variable strain equal (v_top_x-" << top_wall_centre_x(s) << ")/" << h0 << "\n"
       << "fix strain_reached all halt " << every << " v_strain >= " << run.scene.run.strain << " error continue\n";
    if (stress) {
      // A flow stop ends the run: mean I over a window below run.stop_inertial_number / 2
      // (gouge's own rule, applied to every frame by the converter, stops it first).
      const double t_inertial = std::sqrt(units::grain_density / s.loading.normal_stress);
      const double window_steps = run.scene.run.stop_window * t_inertial / s.dt;
      const std::uint64_t window =
          every * std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(window_steps / every)));
      in << "fix mean_top_vx all ave/time 1 " << window << " " << window << " v_top_vx\n"
         << "variable slow equal abs(f_mean_top_vx)*" << t_inertial / h0 << "<"
         << 0.5 * run.scene.run.stop_inertial_number << "\n"
         << "fix flow_stopped all halt " << window << " v_slow > 0.5 error continue\n";
    }
  }
  in << "thermo " << std::max<std::uint64_t>(every, steps / 100) << "\n"
     << "thermo_style custom step time ke\n"
     << "run " << steps << "\n";
  write_file_atomically((folder / LammpsFiles::input).string(), in.str());
}

}  // namespace gouge::io
