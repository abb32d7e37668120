#include "coupling/commands.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <stdexcept>

#include "common/units.hpp"
#include "coupling/bench.hpp"
#include "coupling/dem_command.hpp"
#include "coupling/version.hpp"

namespace gouge {

int run_command_line(int argc, char** argv) {
  CLI::App app{"gouge: rheology of sheared granular layers (DEM, continuum, coupling)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", version());

  DemOptions dem;
  auto* dem_cmd = app.add_subcommand("dem", "run a 2D DEM shear simulation");
  dem_cmd->add_option("scene", dem.scene_path, "scene file (TOML)")->required();
  dem_cmd->add_option("-o,--output", dem.output, "result file (HDF5)")->capture_default_str();
  dem_cmd->add_option("--set", dem.overrides, "override a scene key: key=value (repeatable)");
  dem_cmd->add_option("--threads", dem.threads, "OpenMP threads")->capture_default_str();
  dem_cmd->add_flag("--resume", dem.resume, "continue from OUTPUT.ckpt if present");
  dem_cmd->add_flag("--quiet", dem.quiet, "no progress on stderr");
  dem_cmd->add_option("--cache", dem.cache_dir, "folder of prepared samples");

  BenchOptions bench;
  auto* bench_cmd = app.add_subcommand("bench", "performance figures");
  bench_cmd->add_option("what", bench.what, "dem | continuum")->check(CLI::IsMember({"dem", "continuum"}));
  bench_cmd->add_flag("--quick", bench.quick, "fewer steps (a smoke run)");
  bench_cmd->add_flag("--no-reference", bench.skip_reference, "skip the LAMMPS / SciPy side-by-side run");

  auto* units_cmd = app.add_subcommand("units", "print the unit system and the paper's SI example (quartz)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  if (*dem_cmd) return run_dem(dem);
  if (*bench_cmd) return run_bench(bench);
  if (*units_cmd) {
    const units::SiScales si;
    std::printf("gouge units (paper Sect. 3): length d, mass m, force kn*d; time t0 = sqrt(m/kn); rho = 4/pi\n");
    std::printf("quartz example: d = %g m, E = %g Pa, rho = %g kg/m^3 -> t0 = %.4g s, velocity unit %.4g m/s, "
                "stress unit %.4g Pa\n",
                si.diameter_m, si.youngs_modulus_pa, si.density_kg_m3, si.time_s(), si.velocity_m_s(), si.stress_pa());
    return 0;
  }
  return 0;
}

}  // namespace gouge
